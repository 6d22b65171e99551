"""What notebooks 02-03 compute to show the model: one axis's belief, reward and value
curves (Definitions 4-6, Algorithms 2-3), the growth of the summed backup with n
(Definition 5, Algorithm 4), and the agreement of the literal trace with the vectorised
values. The model itself is in :mod:`apbi_lite.algorithm` and :mod:`apbi_lite.exact`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..algorithm import SensorGaussians, combine, next_axis_terms
from ..errors import InputError
from ..exact import closed_form, next_axis_backup, sample_density
from ..literal import LiteralTrace
from ..readings import DEFAULT, Reading
from ..sampling import check_sample_count, sample_bounds, uniform_samples
from ..task import Task, task_from_dict


def axis_index(task: Task, axis: str) -> int:
    if axis not in task.axes:
        raise InputError("axis", f"unknown axis {axis!r}; the task has {', '.join(task.axes)}")
    return task.axes.index(axis)


#: Grid step (mm) of the curves; the marked argmax is exact to this step.
CURVE_STEP_MM = 0.01


@dataclass(frozen=True)
class AxisCurves:
    """One axis's functions on a grid of its sampling interval, for n uniform samples.

    ``alpha_next`` is Algorithm 4's backup per observer as n uniform samples of the next
    axis give it on average (the reading's sum, mean or max; 0 on the last axis), so
    ``values`` is V_o(u) = b_o(u) (R(u) + gamma alpha'_o) (Algorithms 2-3) and ``value``
    their combination over observers (Definition 6's sum, or the max)."""

    axis: str
    n: int  # the next axis's sample count the backup is taken for
    u: np.ndarray  # (m,) mm
    reward: np.ndarray  # (m,) R(u), the main sensor's Gaussian
    beliefs: np.ndarray  # (observers, m) b_o(u) = Z_o(u)
    alpha_next: np.ndarray  # (observers,)
    values: np.ndarray  # (observers, m) V_o(u)
    value: np.ndarray  # (m,) V(u)
    no_backup: np.ndarray  # (m,) V(u) with gamma = 0: the reward term alone

    @property
    def argmax(self) -> float:
        """Where V is largest (mm), to ``CURVE_STEP_MM``."""
        return float(self.u[np.argmax(self.value)])

    @property
    def argmax_no_backup(self) -> float:
        """Where the reward term alone is largest (mm)."""
        return float(self.u[np.argmax(self.no_backup)])

    @property
    def backup_share(self) -> float:
        """The share of V at its argmax that comes from gamma alpha' (0 to 1): how little
        the reward still counts there."""
        k = int(np.argmax(self.value))
        return float(1.0 - self.no_backup[k] / self.value[k]) if self.value[k] > 0 else 0.0


def axis_curves(task: Task, axis: str, reading: Reading = DEFAULT, n: int = 150,
                step: float = CURVE_STEP_MM) -> AxisCurves:
    """Reward, beliefs and value of ``axis`` on a grid over its sampling interval, with the
    backup that n uniform samples of the next axis give (their density times the
    integral of R Z under the summed backup: :func:`apbi_lite.exact.next_axis_backup`)."""
    a = axis_index(task, axis)
    n = check_sample_count(n, "n")
    g = SensorGaussians.of(task, reading)
    bounds = sample_bounds(task, reading)
    lo, hi = bounds[a]
    u = lo + step * np.arange(int(np.floor((hi - lo) / step + 1e-9)) + 1)
    density = sample_density(task, n, reading)[a + 1] if a + 1 < len(task.axes) else None
    alpha_next = next_axis_backup(g, a, bounds, reading, density)
    reward, beliefs = g.reward(a, u), g.belief(a, u)
    if reading.reward_term == "per-sample":  # Definition 6's inner sum: n times the reward
        reward = n * reward
    values = beliefs * (reward + task.gamma * alpha_next[:, None])
    return AxisCurves(axis, n, u, reward, beliefs, alpha_next, values, combine(values, reading),
                      combine(beliefs * reward, reading))


def sensor_window(task: Task, axis: str, margin: float = 15.0) -> tuple[float, float]:
    """The part of an axis's range around its sensor intervals (what the figures show)."""
    ends = np.array([task.main[axis]] + [o[axis] for o in task.observers], dtype=float)
    lo, hi = task.ranges[axis]
    return max(lo, float(ends.min()) - margin), min(hi, float(ends.max()) + margin)


def with_axis_sensors(task: Task, axis: str, main: tuple[float, float],
                      observers: Sequence[tuple[float, float]], gamma: float) -> Task:
    """``task`` with one axis's main and observer intervals and gamma replaced (validated
    like a task file: a zero-width interval raises :class:`InputError`)."""
    d = task.to_dict()
    d["main"][axis] = [float(main[0]), float(main[1])]
    if len(observers) != len(d["observers"]):
        raise InputError("observers", f"expected {len(d['observers'])} intervals, got {len(observers)}")
    for o, interval in enumerate(observers):
        d["observers"][o][axis] = [float(interval[0]), float(interval[1])]
    d["gamma"] = float(gamma)
    return task_from_dict(d)


@dataclass(frozen=True)
class BackupRow:
    """The backup of one axis at one sample count n (Definition 5, Algorithm 4)."""

    n: int
    summed: np.ndarray  # (observers,) alpha'_o summed over n next-axis samples, averaged over seeds
    expected: np.ndarray  # (observers,) n / width * integral of R Z: what the sum tends to
    mean: np.ndarray  # (observers,) the same samples averaged instead of summed (over seeds too)
    backup_share: float  # share of V at its argmax that is gamma alpha' (the summed backup)
    optimum: np.ndarray  # (axes,) mm: the argmax of the objective at this sample density


def backup_growth(task: Task, counts: Sequence[int], seeds: Sequence[int] = range(200), axis: str = "x",
                  reading: Reading = DEFAULT) -> list[BackupRow]:
    """How Algorithm 4's summed backup of ``axis`` grows with n (on each seed's first n
    uniform samples, averaged over the seeds), against its mean, and what that does to
    the objective's optimum (:func:`apbi_lite.exact.closed_form` at the density of
    n samples)."""
    a = axis_index(task, axis)
    if a + 1 >= len(task.axes):
        raise InputError("axis", f"{axis} is the last horizon: it has no backup")
    summed = reading.with_(backup="sum")
    g = SensorGaussians.of(task, reading)
    bounds = sample_bounds(task, reading)
    draws = uniform_samples(task, max(counts), list(seeds), reading)[a + 1]  # (seeds, n)
    rows = []
    for n in counts:
        nxt = draws[:, :n]
        beliefs = g.belief(a + 1, nxt)  # (seeds, observers, n)
        terms = np.broadcast_to(next_axis_terms(g.reward(a + 1, nxt)[:, None, :], beliefs, reading), beliefs.shape)
        density = sample_density(task, n, reading)
        expected = next_axis_backup(g, a, bounds, summed, density[a + 1])
        rows.append(BackupRow(n, terms.sum(axis=-1).mean(axis=0), expected, terms.mean(axis=-1).mean(axis=0),
                              axis_curves(task, axis, summed, n).backup_share, closed_form(task, summed, density)))
    return rows


def trace_agreement(task: Task, trace: LiteralTrace, per_observer: Sequence[np.ndarray]) -> float:
    """The largest relative difference between the V that each PBViteration call of a
    :class:`~apbi_lite.literal.LiteralTrace` recorded and the vectorised one for the same axis
    and observer (``per_observer``: :func:`apbi_lite.algorithm.observer_values`)."""
    largest = 0.0
    for row in trace.rows:
        literal = np.asarray(row["V"], dtype=float)
        fast = np.asarray(per_observer[task.axes.index(row["axis"])][row["o"]], dtype=float)
        largest = max(largest, float(np.max(np.abs(literal - fast) / np.maximum(np.abs(literal), 1e-300))))
    return largest
