"""Notebook 01, the POMDP primer: the Tiger problem, the Bayes belief update, exact value
iteration and PBVI (``pomdp``), with their tables (``tables``) and figures (``plots``)."""
