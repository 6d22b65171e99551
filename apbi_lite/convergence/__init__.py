"""Notebooks 04-05, where the picks converge: the sample-count study over seeds
(``study``), the table of readings and its sweeps (``survey``), their text tables
(``tables``) and figures (``plots``)."""
