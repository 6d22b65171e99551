"""The sample-count study behind Table 2, over many seeds instead of one.

Table 2 reports one seed's pick per sample count. For each count and each of many
seeds, :func:`uniform_study` runs APBI on that seed's first n samples (draws are nested,
so a seed's samples grow as n grows, as in a convergence study), and measures the pick's
error against the continuous optimum (:func:`apbi_lite.exact.closed_form`).

With the summed backup (the default reading) the objective itself moves with n; the
``target`` of each row is the optimum of the objective at that sample density, and its
distance from the continuous optimum (``drift_mm``) is the part of the error that more
samples of the same objective would not remove.

The rest are statistics of a :class:`~apbi_lite.results.Study` that notebooks 04-05
quote: how its seeds compare with Table 2's one seed, and how often a sample lands near
the optimum at all.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ..algorithm import AtSamples, Picks, SensorGaussians, apbi, combine, observer_values
from ..exact import closed_form, next_axis_backup, sample_density
from ..paper import TABLE2, TABLE2_SAMPLES
from ..readings import DEFAULT, Reading
from ..results import CountStats, Study, share_within
from ..sampling import SEED_BLOCK, check_counts, sample_bounds, seed_list, uniform_samples
from ..task import Task, paper_task


def uniform_study(task: Task | None = None, samples: Iterable[int] = TABLE2_SAMPLES,
                  seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT) -> Study:
    """Run APBI for every sample count and seed (``seeds``: a count K for 0..K-1, or a list)."""
    task = task or paper_task()
    counts = check_counts(samples)
    seed_values = seed_list(seeds)
    optimum = closed_form(task, reading)
    sensors = SensorGaussians.of(task, reading)
    picks: dict[int, list[np.ndarray]] = {n: [] for n in counts}
    for start in range(0, len(seed_values), SEED_BLOCK):
        block = uniform_samples(task, counts[-1], seed_values[start:start + SEED_BLOCK], reading)
        at_samples = AtSamples.of(sensors, block)  # nested draws: each count's are a prefix
        for n in counts:
            picks[n].append(apbi(task, [u[:, :n] for u in block], reading, sensors, at_samples.first(n)).policy)
    rows = []
    for n in counts:
        p = np.concatenate(picks[n])
        target = closed_form(task, reading, sample_density(task, n, reading))
        rows.append(CountStats(n, None, p, p - optimum, target, float(np.linalg.norm(target - optimum))))
    return Study(task, reading, seed_values, optimum, rows)


def _paper_rows(result: Study) -> list[int]:
    missing = [r.evaluations for r in result.rows if r.evaluations not in TABLE2]
    if missing:
        raise ValueError(f"Table 2 has no row for {missing[0]} samples")
    return [r.evaluations for r in result.rows]


def matching_rows(result: Study) -> np.ndarray:
    """Per seed, how many of Table 2's rows its picks match exactly (all three axes)."""
    counts = _paper_rows(result)
    picks = np.stack([r.picks for r in result.rows], axis=1)  # (seeds, rows, axes)
    paper = np.array([TABLE2[n] for n in counts], dtype=float)
    return np.all(picks == paper, axis=2).sum(axis=1)


def best_matching_seed(result: Study) -> tuple[int, int]:
    """The seed (its value, not its index) whose picks match most of Table 2's rows, and
    how many; the first such seed if several match as many."""
    matches = matching_rows(result)
    i = int(np.argmax(matches))
    return int(result.seeds[i]), int(matches[i])


def table2_share(result: Study, n: int) -> float:
    """The share of seeds whose pick at n samples is exactly Table 2's row (NaN if Table
    2 has no row for n)."""
    if n not in TABLE2:
        return float("nan")
    return float(np.mean(np.all(result.row(n).picks == np.array(TABLE2[n], dtype=float), axis=1)))


def unchanged_share(result: Study, counts: Sequence[int] = (54, 60, 80, 100)) -> float:
    """The share of seeds whose pick is the same at every one of ``counts``: Table 2's
    own sign of convergence, an output that holds still (the paper's (39, 41, 40) from
    54 to 100 samples), whatever that output is."""
    first = result.row(counts[0]).picks
    return float(np.mean(np.all([np.all(result.row(n).picks == first, axis=1) for n in counts[1:]], axis=0)))


def near_sample_share(task: Task | None = None, n: int = 54, mm: float = 1.0, seeds: int = 1000,
                      reading: Reading = DEFAULT, axis: str = "y") -> float:
    """The share of seeds whose first n samples put at least one within ``mm`` of the
    dense limit on ``axis``: a sample near the optimum exists, whether or not it is picked."""
    task = task or paper_task()
    a = task.axes.index(axis)
    u = uniform_samples(task, n, np.arange(seeds), reading)[a]
    nearest = np.min(np.abs(u - closed_form(task, reading)[a]), axis=1)
    return float(share_within(nearest[:, None], mm))


def value_curves(task: Task, samples: Sequence[np.ndarray], reading: Reading = DEFAULT,
                 grids: Sequence[np.ndarray] | None = None) -> list[np.ndarray]:
    """Per axis, APBI's value V(u) (Algorithm 2, combined over observers) on a grid of u,
    with the backup taken from the actual next-axis samples, so that the curve passes
    through the values APBI computed at its samples."""
    grids = [np.linspace(0, 150, 1501)] * len(samples) if grids is None else grids
    out = []
    for a, grid in enumerate(grids):
        swapped = list(samples)
        swapped[a] = np.asarray(grid, dtype=float)
        out.append(combine(observer_values(task, swapped, reading)[a], reading))
    return out


@dataclass(frozen=True)
class SampleRun:
    """One seed's n samples and what APBI made of them, ready to draw: per axis the
    samples, the picks, and the value curve through them on ``grid``."""

    task: Task
    n: int
    seed: int
    samples: list[np.ndarray]
    picks: Picks
    grid: np.ndarray
    curves: list[np.ndarray]
    optimum: np.ndarray  # the dense limit (closed form)


def sample_run(task: Task | None = None, n: int = 54, seed: int = 0, reading: Reading = DEFAULT,
               window: tuple[float, float] = (30.0, 50.0), points: int = 1201) -> SampleRun:
    """APBI on seed ``seed``'s first n samples, with the value curves on ``window`` (mm)."""
    task = task or paper_task()
    samples = uniform_samples(task, n, seed, reading)
    grid = np.linspace(window[0], window[1], points)
    return SampleRun(task, n, seed, samples, apbi(task, samples, reading), grid,
                     value_curves(task, samples, reading, [grid] * len(task.axes)), closed_form(task, reading))


def quantile_interval(values: np.ndarray, q: float, level: float = 0.95) -> tuple[float, float]:
    """A distribution-free interval for the ``q`` quantile of the population ``values``
    were drawn from: the order statistics whose ranks bracket it with probability at
    least ``level`` (the count of values below the quantile is Binomial(n, q))."""
    from scipy.stats import binom  # scipy is heavy: imported where it is used

    x = np.sort(np.asarray(values, dtype=float))
    n = x.size
    lo = int(binom.ppf((1 - level) / 2, n, q))
    hi = int(binom.ppf((1 + level) / 2, n, q))
    return float(x[max(lo - 1, 0)]), float(x[min(hi, n - 1)])


def noise_free_errors(task: Task | None = None, counts: Sequence[int] = (20, 54, 100, 300),
                      seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT) -> dict[int, np.ndarray]:
    """Per count n, each seed's error (mm, Euclidean, against the continuous optimum) when
    every summed backup is replaced by its noise-free expectation, n / width x the
    integral of R Z over the next axis (:func:`apbi_lite.exact.next_axis_backup`), on the
    same nested samples as :func:`uniform_study`. Beside the study's own errors this
    shows how much of the error the backup's sampling noise causes."""
    task = task or paper_task()
    counts = check_counts(counts)
    seed_values = seed_list(seeds)
    optimum = closed_form(task, reading)
    g = SensorGaussians.of(task, reading)
    bounds = sample_bounds(task, reading)
    errors: dict[int, list[np.ndarray]] = {n: [] for n in counts}
    for start in range(0, len(seed_values), SEED_BLOCK):
        block = uniform_samples(task, counts[-1], seed_values[start:start + SEED_BLOCK], reading)
        at = AtSamples.of(g, block)  # nested draws: each count's are a prefix
        for n in counts:
            density = sample_density(task, n, reading)
            first = at.first(n)
            picks = []
            for a, u in enumerate(block):
                rho_next = density[a + 1] if a + 1 < len(block) else None
                alpha = next_axis_backup(g, a, bounds, reading, rho_next)  # (observers,)
                v = combine(first.beliefs[a] * (first.rewards[a] + task.gamma * alpha[:, None]), reading)
                picks.append(np.take_along_axis(u[:, :n], v.argmax(axis=-1)[:, None], axis=-1)[:, 0])
            errors[n].append(np.linalg.norm(np.stack(picks, axis=-1) - optimum, axis=-1))
    return {n: np.concatenate(e) for n, e in errors.items()}
