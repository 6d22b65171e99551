"""Notebook 01, the POMDP primer: the Tiger problem and Bayes' belief update (``model``),
exact value iteration (``value_iteration``), PBVI and Perseus (``point_based``), with their
tables (``tables``) and figures (``plots``)."""
