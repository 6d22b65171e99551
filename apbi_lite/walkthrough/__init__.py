"""Notebooks 02-03, the model walked through: one axis's belief, reward and value curves
and the backup's growth (``curves``), Table 1, the product of Gaussians and the trace of
Algorithms 1-4 as text (``tables``), and the figures and explorer (``plots``)."""
