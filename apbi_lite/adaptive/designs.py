"""The non-adaptive baselines: designs that fix all n points of an axis before evaluating
any, each a better use of n points than independent uniform draws.

``stratified``
    The axis's interval cut into n equal strata, one uniform point in each (Latin
    hypercube sampling in one dimension).
``lattice``
    n evenly spaced points, the whole comb shifted by one uniform amount modulo the
    interval (a randomly shifted rank-1 lattice; in one dimension the spacing is all
    there is to choose).
``sobol``
    The first n points of a scrambled Sobol' sequence (``scipy.stats.qmc.Sobol``, Owen
    scrambling), one dimension per axis, seeded by the seed.

**Scored like the schemes.** Each design's points are evaluated with the same
continuous-limit objective as the adaptive schemes (:mod:`apbi_lite.adaptive`), not run
through APBI's sampled objective: the question is where to put n evaluations of one
function, and the sampled objective would change the function with the points. The
points are continuous, like the schemes' (the reading's whole-mm ``rounding`` applies
to the paper's uniform draws only), so n points are n distinct points; uniform draws
rounded to whole mm repeat (:func:`distinct_points`).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable

import numpy as np

from ..errors import InputError
from ..readings import Reading
from ..sampling import seeded
from ..task import Task
from .objective import axis_problems

#: The designs, by name (``study(..., method=NAME)``).
DESIGNS = ("stratified", "lattice", "sobol")


def check_design(design) -> str:
    if design not in DESIGNS:
        raise InputError("method", f"unknown design {design!r}; choose from {', '.join(DESIGNS)}")
    return design


def unit_design(design: str, n: int, seeds: Iterable[int], n_axes: int) -> np.ndarray:
    """The design's n points in [0, 1) per seed and axis: (seeds, axes, n); seed s's rows
    come from ``numpy.random.default_rng(s)`` (``stratified``, ``lattice``) or from a
    Sobol' engine seeded with s (``sobol``) alone, so a seed's points do not depend on
    the seeds beside it."""
    design = check_design(design)
    if design == "sobol":
        from scipy.stats import qmc  # scipy.stats is slow to import: only when used

        with warnings.catch_warnings():  # n need not be a power of 2 here: the prefix is still the sequence's
            warnings.simplefilter("ignore", UserWarning)
            return np.stack([qmc.Sobol(d=n_axes, scramble=True, seed=int(s)).random(n).T for s in seeds])
    if design == "stratified":
        return np.stack([(np.arange(n) + rng.random((n_axes, n))) / n for rng in seeded(seeds)])
    return np.stack([(np.arange(n) / n + rng.random((n_axes, 1))) % 1.0 for rng in seeded(seeds)])


def design_picks(task: Task, design: str, counts: Iterable[int], seeds: Iterable[int],
                 reading: Reading) -> dict[int, np.ndarray]:
    """For each n of ``counts``, the best of the design's n points on each axis, scored
    with the limit objective: n -> (seeds, axes) mm. Each axis's counted objective sees
    exactly n points per seed for each n. A Sobol' design's n points are the first n of
    its sequence, so it is drawn once, at the largest n."""
    design, counts, seeds = check_design(design), sorted(set(counts)), list(seeds)
    problems = axis_problems(task, reading)
    longest = unit_design(design, counts[-1], seeds, len(problems)) if design == "sobol" else None
    out = {}
    for n in counts:
        unit = longest[..., :n] if longest is not None else unit_design(design, n, seeds, len(problems))
        picks = []
        for a, problem in enumerate(problems):
            x = problem.lo + unit[:, a] * (problem.hi - problem.lo)
            before = problem.objective.count
            log_v = problem.objective(x)
            if problem.objective.count - before != n:  # a design that over- or underspends is a bug
                raise AssertionError(f"design {design} spent {problem.objective.count - before} evaluations, not {n}")
            picks.append(np.take_along_axis(x, np.argmax(log_v, axis=-1)[:, None], axis=-1)[:, 0])
        out[n] = np.stack(picks, axis=-1)
    return out


def distinct_points(points: np.ndarray) -> np.ndarray:
    """How many distinct values each row of ``points`` (..., n) holds: (...,)."""
    ordered = np.sort(np.asarray(points, dtype=float), axis=-1)
    return 1 + (np.diff(ordered, axis=-1) > 0).sum(axis=-1)
