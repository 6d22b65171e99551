"""One axis's search problem: the continuous-limit objective every method maximises
(counted, in log space) and the observers' belief on the axis, plus the truncated
draws the schemes place their points with.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr, ndtri

from ..algorithm import SensorGaussians
from ..exact import Mixture, axis_objectives
from ..readings import DEFAULT, Reading
from ..task import Task

_LOG_SQRT_2PI = 0.5 * math.log(2.0 * math.pi)


class CountedObjective:
    """One axis's continuous-limit value function, counting its evaluations.

    ``objective(u)`` takes points of shape (..., k) (leading dimensions, e.g. seeds, are
    independent searches) and returns log V at each; every call adds k to ``count``
    (evaluations per search) and u.size to ``total``. Under the ``max`` observations
    reading V is the best of the observers' mixtures, as in Algorithms 1-2.
    """

    def __init__(self, mixtures: Sequence[Mixture]):
        self.mixtures = list(mixtures)
        self.lo = float(self.mixtures[0].lo)
        self.hi = float(self.mixtures[0].hi)
        self._terms = []
        for mix in self.mixtures:
            keep = mix.weights > 0
            self._terms.append((np.log(mix.weights[keep]) - np.log(mix.sds[keep]) - _LOG_SQRT_2PI,
                                mix.means[keep], mix.sds[keep]))
        self.count = 0
        self.total = 0

    def __call__(self, u) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        self.count += u.shape[-1] if u.ndim else 1
        self.total += u.size
        return self.log_value(u)

    def log_value(self, u) -> np.ndarray:
        """log V without counting (for drawing the curve and for checks)."""
        u = np.asarray(u, dtype=float)
        best = np.full(u.shape, -np.inf)
        for log_w, m, s in self._terms:
            if log_w.size == 0:
                continue
            # log_w - 0.5 z^2, z = (u - m) / s, then the log-sum-exp, in one array
            # rewritten in place (the searches' largest arrays pass through here)
            z = np.subtract(u[..., None], m)
            z /= s
            terms = np.multiply(z, 0.5)
            terms *= z
            np.subtract(log_w, terms, out=terms)
            top = terms.max(axis=-1)
            with np.errstate(invalid="ignore"):
                terms -= top[..., None]
                np.exp(terms, out=terms)
                lse = top + np.log(terms.sum(axis=-1))
            best = np.maximum(best, np.where(np.isfinite(top), lse, -np.inf))
        return best

    def value(self, u) -> np.ndarray:
        """V itself (uncounted)."""
        return np.exp(self.log_value(u))

    def peaks(self, step: float = 0.001) -> tuple[np.ndarray, np.ndarray]:
        """The local maxima of V on a grid of ``step`` mm over the interval (uncounted):
        their positions (mm) and heights relative to the tallest, in position order."""
        u = np.arange(self.lo, self.hi + step / 2, step)
        v = self.log_value(u)
        i = np.flatnonzero((v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])) + 1
        return u[i], np.exp(v[i] - v.max())

    def mode(self) -> float:
        """The closed-form optimum of this axis (what every method is measured against)."""
        modes = [mix.mode() for mix in self.mixtures]
        return float(modes[int(np.argmax([self.log_value(m) for m in modes]))])


@dataclass(frozen=True)
class AxisProblem:
    """One horizon to search: its counted objective, its interval, and the observers'
    Gaussians on it (the belief of Definition 4, used only by schemes that say so)."""

    objective: CountedObjective
    belief_means: np.ndarray  # (observers,)
    belief_sds: np.ndarray  # (observers,)

    @property
    def lo(self) -> float:
        return self.objective.lo

    @property
    def hi(self) -> float:
        return self.objective.hi


def axis_problems(task: Task, reading: Reading = DEFAULT) -> list[AxisProblem]:
    """Per axis, the continuous-limit objective (fresh counters) and the belief."""
    g = SensorGaussians.of(task, reading)
    return [AxisProblem(CountedObjective(mixtures), g.obs_mean[:, a], g.obs_sd[:, a])
            for a, mixtures in enumerate(axis_objectives(task, reading, density=None))]


def truncated_normal(u: np.ndarray, mean, sd, lo: float, hi: float) -> np.ndarray:
    """Inverse-CDF draw from N(mean, sd^2) restricted to [lo, hi] (u uniform in [0, 1)).

    Intervals wholly above the mean are reflected into the lower tail, where ``ndtr``
    keeps its relative precision, so even a peak far outside the interval draws inside.
    """
    mean, sd = np.broadcast_arrays(np.asarray(mean, float), np.asarray(sd, float))
    a, b = (lo - mean) / sd, (hi - mean) / sd
    flip = a > 0
    a2, b2 = np.where(flip, -b, a), np.where(flip, -a, b)
    fa, fb = ndtr(a2), ndtr(b2)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = ndtri(fa + u * (fb - fa))
    z = np.where(flip, -z, z)
    x = mean + sd * z
    x = np.where(np.isfinite(x), x, np.where(flip, hi, lo))
    return np.clip(x, lo, hi)


def draw_mixture(u_pick: np.ndarray, u_draw: np.ndarray, weights: np.ndarray, means: np.ndarray,
                 sds: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Draw from sum_j w_j N(m_j, s_j^2) truncated component-wise to [lo, hi].

    ``weights``, ``means``, ``sds``: (..., J), normalised weights; ``u_pick``,
    ``u_draw``: (..., k). Returns (..., k).
    """
    shape = u_pick.shape[:-1] + (np.shape(weights)[-1],)
    weights, means, sds = (np.broadcast_to(np.asarray(v, float), shape) for v in (weights, means, sds))
    cum = np.cumsum(weights, axis=-1)
    cum = cum / cum[..., -1:]
    j = (u_pick[..., :, None] >= cum[..., None, :]).sum(axis=-1)
    j = np.minimum(j, weights.shape[-1] - 1)
    m = np.take_along_axis(means, j, axis=-1)
    s = np.take_along_axis(sds, j, axis=-1)
    return truncated_normal(u_draw, m, s, lo, hi)


def mixture_log_density(x: np.ndarray, weights: np.ndarray, means: np.ndarray, sds: np.ndarray,
                        lo: float, hi: float) -> np.ndarray:
    """log of the density ``draw_mixture`` samples from, at x (..., k): the log-sum-exp of
    log w_j - log s_j - log mass_j - log sqrt(2 pi) - z^2 / 2, in one array rewritten in place."""
    mass = ndtr((hi - means) / sds) - ndtr((lo - means) / sds)
    with np.errstate(divide="ignore"):
        constant = np.log(weights) - np.log(sds) - np.log(np.maximum(mass, 1e-300)) - _LOG_SQRT_2PI
    z = np.subtract(x[..., :, None], means[..., None, :])
    z /= sds[..., None, :]
    terms = np.multiply(0.5, z)
    terms *= z
    log_terms = np.subtract(constant[..., None, :], terms, out=terms)
    top = log_terms.max(axis=-1)
    log_terms -= top[..., None]
    return top + np.log(np.exp(log_terms, out=log_terms).sum(axis=-1))
