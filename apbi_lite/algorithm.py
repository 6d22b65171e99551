"""APBI, vectorised: Algorithms 1-4 as array operations over samples, observers and seeds.

For axis (horizon) a, observer o and sample u, with the main sensor's Gaussian as the
reward R_a, observer o's Gaussian as both belief b_{a,o} and observation function
Z_{a,o} (Definitions 4-6), and T = 1 (section 4.2):

    alpha'_{a,o} = reduce over next-axis samples u' of R_{a+1}(u') Z_{a+1,o}(u')   (Algorithm 4)
    alpha_a(u)   = R_a(u) + gamma alpha'_{a,o}                                     (Algorithm 3)
    V_{a,o}(u)   = b_{a,o}(u) alpha_a(u)                                           (Algorithm 2)

(a + 1 is "the next axis" throughout: the horizon h - 1 that Algorithm 4 reads). The
reading's ``next_value="shared"`` replaces Z_{a+1,o} by the observers' mixture, one
alpha'_a for all; ``reward_term="per-sample"`` multiplies R_a(u) by n_a (Definition 6's
inner sum); ``horizon_reset="no"`` keeps the first observer only (Algorithm 1 as printed).

and the axis's pick is the sample that maximises V over observers combined by the
reading (a sum, Definition 6; or a max, Algorithms 1-2). The last axis has no next
horizon: its backup is 0 (Algorithm 1 counts h down to 1, and the backup reads h-1).
The reduction over samples is the reading's ``backup``. :mod:`apbi_lite.literal` is the
line-by-line transcription this must agree with.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import gaussian
from .readings import DEFAULT, Reading
from .sampling import sample_bounds
from .task import Task


@dataclass(frozen=True)
class SensorGaussians:
    """The Gaussians of a task under a reading: main (axes,) and observers (observers, axes)."""

    main_mean: np.ndarray
    main_sd: np.ndarray
    obs_mean: np.ndarray
    obs_sd: np.ndarray

    @classmethod
    def of(cls, task: Task, reading: Reading = DEFAULT) -> SensorGaussians:
        """The Gaussians under ``reading``; with ``horizon_reset="no"`` only the first
        observer's (Algorithm 1 as printed runs no other)."""
        main, obs = task.main_array(), task.observer_array()
        if reading.horizon_reset == "no":
            obs = obs[:1]
        mm, ms = gaussian.from_interval(main[:, 0], main[:, 1], reading.sigma_divisor)
        om, os_ = gaussian.from_interval(obs[..., 0], obs[..., 1], reading.sigma_divisor)
        return cls(mm, ms, om, os_)

    def reward(self, a: int, u: np.ndarray) -> np.ndarray:
        """R_a(u): the main sensor's Gaussian on axis a, same shape as ``u``."""
        return gaussian.pdf(u, self.main_mean[a], self.main_sd[a])

    def belief(self, a: int, u: np.ndarray) -> np.ndarray:
        """b_{a,o}(u) = Z_{a,o}(u) for every observer: shape ``u.shape[:-1] + (observers, n)``."""
        u = np.asarray(u)[..., None, :]
        return gaussian.pdf(u, self.obs_mean[:, a, None], self.obs_sd[:, a, None])


def backup(terms: np.ndarray, reading: Reading = DEFAULT, width: float = 1.0) -> np.ndarray:
    """Algorithm 4's reduction of R T Z over the next horizon's samples (the array's last
    dimension); ``width`` (mm) is the next axis's sampling interval, whose n-th part is
    the riemann backup's sample spacing."""
    if reading.backup == "sum":
        return terms.sum(axis=-1)
    if reading.backup == "mean":
        return terms.mean(axis=-1)
    if reading.backup == "riemann":
        return terms.sum(axis=-1) * (width / terms.shape[-1])
    return terms.max(axis=-1)


def next_axis_terms(reward: np.ndarray, beliefs: np.ndarray, reading: Reading = DEFAULT) -> np.ndarray:
    """R T Z on the next axis's samples, T = 1: per observer (..., observers, n), or, under
    ``next_value="shared"``, with Z the observers' mixture (..., 1, n)."""
    if reading.next_value == "shared":
        return reward * beliefs.mean(axis=-2, keepdims=True)
    return reward * beliefs


@dataclass(frozen=True)
class AtSamples:
    """Each axis's Gaussians evaluated at its samples, once: R_a (..., 1, n_a) and b_{a,o}
    (..., observers, n_a). They serve the axis's own V and the previous axis's backup; the
    first n samples' are a prefix (:meth:`first`), so that a study of nested draws
    (:func:`apbi_lite.convergence.study.uniform_study`) evaluates them once for every count."""

    rewards: list[np.ndarray]
    beliefs: list[np.ndarray]

    @classmethod
    def of(cls, sensors: SensorGaussians, samples: Sequence[np.ndarray]) -> AtSamples:
        return cls([sensors.reward(a, u)[..., None, :] for a, u in enumerate(samples)],
                   [sensors.belief(a, u) for a, u in enumerate(samples)])

    def first(self, n: int) -> AtSamples:
        """The same for each axis's first ``n`` samples."""
        return AtSamples([r[..., :n] for r in self.rewards], [b[..., :n] for b in self.beliefs])


def observer_values(task: Task, samples: Sequence[np.ndarray], reading: Reading = DEFAULT,
                    sensors: SensorGaussians | None = None, at_samples: AtSamples | None = None) -> list[np.ndarray]:
    """V_{a,o}(u) for every axis: a list of (..., observers, n_a) arrays.

    ``samples`` holds one (..., n_a) array per axis (leading dimensions, e.g. seeds,
    broadcast through); ``at_samples``, the Gaussians already evaluated there, if given.
    """
    g = sensors or SensorGaussians.of(task, reading)
    widths = np.diff(sample_bounds(task, reading), axis=1)[:, 0]
    at = at_samples or AtSamples.of(g, samples)
    rewards, beliefs = at.rewards, at.beliefs
    out = []
    for a, (r, b) in enumerate(zip(rewards, beliefs)):
        if a + 1 < len(samples):
            terms = next_axis_terms(rewards[a + 1], beliefs[a + 1], reading)
            alpha_next = np.broadcast_to(backup(terms, reading, widths[a + 1]), b.shape[:-1])
        else:
            alpha_next = np.zeros(b.shape[:-1])
        if reading.reward_term == "per-sample":
            r = r.shape[-1] * r
        out.append(b * (r + task.gamma * alpha_next[..., None]))
    return out


def combine(v: np.ndarray, reading: Reading = DEFAULT) -> np.ndarray:
    """Combine V over observers (axis -2): Definition 6's sum or Algorithm 2's best."""
    return v.sum(axis=-2) if reading.observations == "sum" else v.max(axis=-2)


@dataclass(frozen=True)
class Picks:
    """What APBI chose on given samples: per axis, the combined values and the pick."""

    values: list[np.ndarray]  # per axis, (..., n_a): V over the samples
    index: np.ndarray  # (..., axes): argmax sample index per axis
    policy: np.ndarray  # (..., axes): the picked samples, mm


def apbi(task: Task, samples: Sequence[np.ndarray], reading: Reading = DEFAULT,
         sensors: SensorGaussians | None = None, at_samples: AtSamples | None = None) -> Picks:
    """Run APBI on the given samples (one (..., n_a) array per axis) and pick per axis
    (``at_samples``: the Gaussians already evaluated there, see :class:`AtSamples`)."""
    values = [combine(v, reading) for v in observer_values(task, samples, reading, sensors, at_samples)]
    index = np.stack([v.argmax(axis=-1) for v in values], axis=-1)
    policy = np.stack([np.take_along_axis(np.asarray(u, dtype=float), i[..., None], axis=-1)[..., 0]
                       for u, i in zip(samples, np.moveaxis(index, -1, 0))], axis=-1)
    return Picks(values, index, policy)
