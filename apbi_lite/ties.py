"""Comparisons that do not hang on rounding, for the solvers' choices (notebooks 01 and 08).

A sum of products is rounded differently in its last bits by different machines, BLAS
kernels and numpy releases. Where two candidates are equal in exact arithmetic (Tiger's
horizon-2 vectors at -1.95, the corridor's mirror-image beliefs), an exact comparison lets
those bits choose; Perseus's random order and its backups then follow the choice, and the
solution changes (the corridor's default run: 53 or 54 discrete alpha-vectors). Here two
values closer than :data:`TIE_TOLERANCE` are a tie: the first candidate wins
(:func:`first_best`) and a value within it of its target has reached it (:func:`reaches`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

#: Two values closer than this, relative to their size (at least 1), are a tie: far above
#: the last bits' noise (1e-16 relative), far below any difference the solvers mean.
TIE_TOLERANCE = 1e-9


def _slack(values: np.ndarray) -> np.ndarray:
    return TIE_TOLERANCE * np.maximum(1.0, np.abs(values))


def first_best(scores: ArrayLike, axis: int = -1) -> np.ndarray:
    """The index of the best score along ``axis``, ties within :data:`TIE_TOLERANCE` going
    to the first: ``argmax`` made independent of rounding in the last bits."""
    s = np.asarray(scores, dtype=float)
    if s.ndim == 1:  # the same comparison in Python floats: the solvers' loops call this for short rows
        best_one = float(s.max())
        return np.argmax(s >= best_one - TIE_TOLERANCE * max(1.0, abs(best_one)))  # type: ignore[return-value]
    best = s.max(axis=axis, keepdims=True)
    return np.argmax(s >= best - _slack(best), axis=axis)


def reaches(values: ArrayLike, targets: ArrayLike) -> np.ndarray:
    """Whether each value is at least its target, within :data:`TIE_TOLERANCE`."""
    v, t = np.asarray(values, dtype=float), np.asarray(targets, dtype=float)
    return v >= t - _slack(t)
