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
there the reward term vanishes against the backup on every axis that has a next one, so
the main sensor's reading on such an axis has no weight on it (:func:`main_sensor_response`).
The riemann backup (an integral) and the per-sample reward term (n R) keep the two terms
in proportion as n grows; :func:`fusion` is the Bayesian answer to hold APBI's against.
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
from .task import Task, task_from_dict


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

    Returns the backup alpha'_{a,o} that samples of density ``density`` (per mm) on the
    next axis tend to; with the summed backup and ``density=None`` it returns the backup
    per unit density (the coefficient c_o that multiplies rho). Under
    ``next_value="shared"`` every observer gets the same value, that of the observers'
    mixture as Z.
    """
    observers = len(g.obs_mean)
    if a + 1 >= len(bounds):
        return np.zeros(observers)
    lo, hi = bounds[a + 1]
    scale, m, s = gaussian.product(g.main_mean[a + 1], g.main_sd[a + 1], g.obs_mean[:, a + 1], g.obs_sd[:, a + 1])
    if reading.next_value == "shared":
        mixture = Mixture(scale / observers, m, s, lo, hi)  # R times the observers' mixture
        if reading.backup == "max":
            return np.full(observers, float(mixture(mixture.mode())))
        integral = np.full(observers, float(np.sum(scale * gaussian.mass(m, s, lo, hi))) / observers)
    elif reading.backup == "max":
        return scale * gaussian.pdf(np.clip(m, lo, hi), m, s)
    else:
        integral = scale * gaussian.mass(m, s, lo, hi)
    if reading.backup == "mean":
        return integral / (hi - lo)
    if reading.backup == "riemann":
        return integral
    return integral if density is None else density * integral


def _term_weights(reward: np.ndarray, backup_: np.ndarray, reading: Reading, n_axis: float | None,
                  width_next: float) -> tuple[np.ndarray, np.ndarray]:
    """The weights of the reward term b R and the backup term b alpha' of one axis.

    At a finite density the reward counts once, or n_axis times (``reward_term=
    "per-sample"``). In the limit (``n_axis=None``: n samples per axis, n -> infinity)
    each term grows like a power of n (the per-sample reward and the summed backup like
    n, the others not at all) and only the fastest-growing terms keep a weight. The
    summed backup then stays per unit density (its coefficient c_o); beside it the
    per-sample reward, n R = rho width_next R, counts width_next times.
    """
    per_sample = reading.reward_term == "per-sample"
    if n_axis is not None:
        return reward * (n_axis if per_sample else 1.0), backup_
    summed = reading.backup == "sum"
    grows = {"reward": 1 if per_sample else 0, "backup": (1 if summed else 0) if np.any(backup_ > 0) else -1}
    top = max(grows.values())
    reward_scale = width_next if per_sample and summed else 1.0
    return (reward * reward_scale if grows["reward"] == top else np.zeros_like(reward),
            backup_ if grows["backup"] == top else np.zeros_like(backup_))


def axis_objectives(task: Task, reading: Reading = DEFAULT,
                    density: float | Sequence[float] | np.ndarray | None = None) -> list[list[Mixture]]:
    """Per axis, the objective as mixtures: one for the observers' sum, or one per
    observer for the max reading (the axis's pick maximises the best of them).

    ``density`` is samples per mm on each axis (one number, or one per axis); ``None``
    is the limit of dense samples (the same n on every axis, n -> infinity).
    """
    g = SensorGaussians.of(task, reading)
    bounds = sample_bounds(task, reading)
    widths = bounds[:, 1] - bounds[:, 0]
    n_axes = len(task.axes)
    densities = [None] * n_axes if density is None else list(np.broadcast_to(np.asarray(density, float), (n_axes,)))
    out = []
    for a in range(n_axes):
        rho_next = densities[a + 1] if a + 1 < n_axes else None
        alpha = next_axis_backup(g, a, bounds, reading, rho_next)
        scale, m, s = gaussian.product(g.obs_mean[:, a], g.obs_sd[:, a], g.main_mean[a], g.main_sd[a])
        n_axis = None if densities[a] is None else densities[a] * widths[a]
        width_next = widths[a + 1] if a + 1 < n_axes else 1.0
        reward_weight, backup_weight = _term_weights(scale, task.gamma * alpha, reading, n_axis, width_next)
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


def fusion(task: Task, reading: Reading = DEFAULT) -> tuple[np.ndarray, np.ndarray]:
    """The Bayesian answer APBI can be held against: per axis, the product of all the
    sensors' Gaussians (the main sensor's and every observer's, under the reading's sigma
    rule), i.e. the posterior of a position each sensor measured independently.
    Returns its mean (the precision-weighted mean of the midpoints) and sd, mm."""
    main, obs = task.main_array(), task.observer_array()
    intervals = np.concatenate([main[None], obs])  # (sensors, axes, 2)
    means, sds = gaussian.from_interval(intervals[..., 0], intervals[..., 1], reading.sigma_divisor)
    return gaussian.fuse(means, sds, axis=0)


def main_sensor_response(task: Task, reading: Reading = DEFAULT, shift: float = 1.0,
                         density: float | None = None) -> np.ndarray:
    """Per axis, how far (mm) that axis's continuous optimum moves when the main sensor's
    interval on the same axis moves by ``shift`` mm, everything else kept: the weight of
    the demonstrator's own reading on the answer (1 would be a full follow, 0 none)."""
    base = closed_form(task, reading, density)
    out = []
    for a, axis in enumerate(task.axes):
        moved = task.to_dict()
        moved["main"][axis] = [v + shift for v in moved["main"][axis]]
        out.append((closed_form(task_from_dict(moved), reading, density)[a] - base[a]) / shift)
    return np.array(out)
