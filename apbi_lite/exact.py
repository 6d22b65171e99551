"""Exact references for APBI's pick: a dense grid, and the closed-form continuous optimum.

The dense grid is the paper's "fine discretization" (section 5.2: "we put 1 sample
every 1mm"): the grid is the sample set and APBI runs on it.

The closed form needs no samples. Every term of the value function is a Gaussian or a
product of two, and a product of Gaussians is a scaled Gaussian
(:func:`apbi_lite.gaussian.product`), so per axis the objective is a Gaussian mixture
sum_k w_k N(u; m_k, s_k^2), and the backup, a sum over samples of R T Z, tends to the
sample density times the mass of the product Gaussian over the sampling interval.
The mixture's modes are fixed points of

    u <- sum_k w_k N(u; m_k, s_k^2) m_k / s_k^2  /  sum_k w_k N(u; m_k, s_k^2) / s_k^2

(Carreira-Perpinan, 2000); started from every component mean (and the interval's ends
as candidates), the best one found is the global maximum on the interval.

With the summed backup (the default reading) the objective depends on the sample
density rho: V(u) = sum_o b_o(u) (R(u) + gamma rho c_o). ``density=None`` is the limit
rho -> infinity, the point the sampled algorithm converges to as its samples grow dense:
there the reward term vanishes against the backup on every axis that has a next one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import gaussian
from .algorithm import Picks, SensorGaussians, apbi
from .errors import InputError
from .readings import DEFAULT, Reading
from .sampling import sample_bounds
from .task import Task


def grid_samples(task: Task, step: float = 1.0, reading: Reading = DEFAULT) -> list[np.ndarray]:
    """Per axis, the points lo, lo + step, ... <= hi of its sampling interval."""
    if not np.isfinite(step) or step <= 0:
        raise InputError("step", f"must be a positive number of mm, got {step}")
    grids = []
    for lo, hi in sample_bounds(task, reading):
        count = int(np.floor((hi - lo) / step + 1e-9)) + 1
        if count > 10_000_000:
            raise InputError("step", f"{step:g} mm gives {count} grid points on [{lo:g}, {hi:g}]; use a larger step")
        grids.append(lo + step * np.arange(count))
    return grids


def dense_grid(task: Task, step: float = 1.0, reading: Reading = DEFAULT) -> tuple[list[np.ndarray], Picks]:
    """APBI on a grid of the given step (mm): the grid and what APBI picks on it."""
    grids = grid_samples(task, step, reading)
    return grids, apbi(task, grids, reading)


@dataclass(frozen=True)
class Mixture:
    """A weighted sum of Gaussians on [lo, hi]: one axis's objective in closed form."""

    weights: np.ndarray
    means: np.ndarray
    sds: np.ndarray
    lo: float
    hi: float

    def __call__(self, u) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        return (self.weights * gaussian.pdf(u[..., None], self.means, self.sds)).sum(axis=-1)

    def mode(self, tol: float = 1e-12, max_iter: int = 20_000) -> float:
        """The global maximum on [lo, hi]: fixed-point iteration from every component mean."""
        keep = self.weights > 0
        w, m, s = self.weights[keep], self.means[keep], self.sds[keep]
        if w.size == 0:
            return self.lo
        precision = 1.0 / np.square(s)
        x = np.clip(m, self.lo, self.hi)
        for _ in range(max_iter):
            p = w * gaussian.pdf(x[:, None], m, s) * precision
            den = p.sum(axis=1)
            new = np.clip(np.divide((p * m).sum(axis=1), den, out=x.copy(), where=den > 0), self.lo, self.hi)
            if np.max(np.abs(new - x)) < tol:
                x = new
                break
            x = new
        candidates = np.concatenate([x, [self.lo, self.hi]])
        return float(candidates[np.argmax(self(candidates))])


def next_axis_backup(g: SensorGaussians, a: int, bounds: np.ndarray, reading: Reading,
                     density: float | None) -> np.ndarray:
    """The continuous counterpart of Algorithm 4 for axis a, per observer: (observers,).

    Returns the backup alpha'_{a,o}; with the summed backup and ``density=None`` it
    returns the backup per unit density (the coefficient c_o that multiplies rho).
    """
    if a + 1 >= len(bounds):
        return np.zeros(len(g.obs_mean))
    lo, hi = bounds[a + 1]
    scale, m, s = gaussian.product(g.main_mean[a + 1], g.main_sd[a + 1], g.obs_mean[:, a + 1], g.obs_sd[:, a + 1])
    if reading.backup == "max":
        return scale * gaussian.pdf(np.clip(m, lo, hi), m, s)
    integral = scale * gaussian.mass(m, s, lo, hi)
    if reading.backup == "mean":
        return integral / (hi - lo)
    return integral if density is None else density * integral


def axis_objectives(task: Task, reading: Reading = DEFAULT,
                    density: float | Sequence[float] | np.ndarray | None = None) -> list[list[Mixture]]:
    """Per axis, the objective as mixtures: one for the observers' sum, or one per
    observer for the max reading (the axis's pick maximises the best of them).

    ``density`` is samples per mm on each axis (one number, or one per axis); ``None``
    is the limit of dense samples.
    """
    g = SensorGaussians.of(task, reading)
    bounds = sample_bounds(task, reading)
    n_axes = len(task.axes)
    densities = [None] * n_axes if density is None else list(np.broadcast_to(np.asarray(density, float), (n_axes,)))
    out = []
    for a in range(n_axes):
        rho_next = densities[a + 1] if a + 1 < n_axes else None
        alpha = next_axis_backup(g, a, bounds, reading, rho_next)
        scale, m, s = gaussian.product(g.obs_mean[:, a], g.obs_sd[:, a], g.main_mean[a], g.main_sd[a])
        backup_weight = task.gamma * alpha
        limit = reading.backup == "sum" and rho_next is None and np.any(backup_weight > 0)
        reward_weight = np.zeros_like(scale) if limit else scale
        # component k of observer o: b_o R (a product Gaussian) and gamma alpha'_o b_o
        weights = np.stack([reward_weight, backup_weight], axis=1)
        means = np.stack([m, g.obs_mean[:, a]], axis=1)
        sds = np.stack([s, g.obs_sd[:, a]], axis=1)
        lo, hi = bounds[a]
        if reading.observations == "sum":
            out.append([Mixture(weights.ravel(), means.ravel(), sds.ravel(), lo, hi)])
        else:
            out.append([Mixture(weights[o], means[o], sds[o], lo, hi) for o in range(len(weights))])
    return out


def closed_form(task: Task, reading: Reading = DEFAULT,
                density: float | Sequence[float] | np.ndarray | None = None) -> np.ndarray:
    """The continuous optimum per axis (mm): where APBI's pick converges as samples grow
    dense (``density=None``), or the optimum of the objective at a finite density.

    Where two modes are equally high (the max reading of Table 1's z: observers 1 and 2
    mirror each other about the main sensor), the first is returned; sampled runs then
    split between them. :func:`apbi_lite.convergence.survey.optimum_ties` finds such ties."""
    picks = []
    for mixtures in axis_objectives(task, reading, density):
        modes = [mix.mode() for mix in mixtures]
        best = int(np.argmax([mix(x) for mix, x in zip(mixtures, modes)]))
        picks.append(modes[best])
    return np.array(picks)


def sample_density(task: Task, n: int, reading: Reading = DEFAULT) -> np.ndarray:
    """Samples per mm on each axis when n samples are drawn uniformly (Definition 2)."""
    bounds = sample_bounds(task, reading)
    return n / (bounds[:, 1] - bounds[:, 0])
