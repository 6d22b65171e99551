"""Running the schemes over seeds: a :class:`Run` per scheme and budget, one seed's
:class:`~apbi_lite.results.Solution`, the study over budgets, and the non-adaptive
baselines (uniform sampling and the designs of :mod:`apbi_lite.adaptive.designs`) scored
on the same continuous-limit objective.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ..exact import closed_form
from ..readings import DEFAULT, Reading
from ..results import CountStats, Solution, Study
from ..sampling import SEED_BLOCK, check_counts, check_sample_count, check_seed, seed_list, seeded, uniform_samples
from ..task import Task, paper_task
from .designs import check_design, design_picks
from .objective import axis_problems
from .schemes import DEFAULT_SCHEME, SCHEME_INFO, SearchTrace, check_scheme

#: Evaluations per horizon when no budget is given (the target: within 1 mm on every axis in 95% of seeds).
DEFAULT_BUDGET = 30
#: Random numbers drawn per evaluation (a scheme may use fewer).
UNIFORMS_PER_EVALUATION = 2


def seed_uniforms(seeds: Iterable[int], n_axes: int, budget: int) -> np.ndarray:
    """Every random number the searches use: (seeds, axes, budget, 2), seed s's rows
    from ``default_rng(s)`` alone."""
    return np.stack([rng.random((n_axes, budget, UNIFORMS_PER_EVALUATION)) for rng in seeded(seeds)])


@dataclass
class Run:
    """A scheme on a task over seeds: per axis the trace, and per axis the evaluations
    the counted objective saw per seed (each equals ``budget``)."""

    task: Task
    reading: Reading
    scheme: str
    budget: int
    seeds: np.ndarray
    traces: list[SearchTrace]
    evaluations: list[int]
    optimum: np.ndarray  # the continuous optimum (axes,)

    @property
    def picks(self) -> np.ndarray:
        """(seeds, axes) mm: the best point each seed evaluated on each axis."""
        return np.stack([t.best() for t in self.traces], axis=-1)

    @property
    def errors(self) -> np.ndarray:
        return self.picks - self.optimum


def run(task: Task | None = None, scheme: str = DEFAULT_SCHEME, budget: int = DEFAULT_BUDGET,
        seeds: int | Iterable[int] = 1, reading: Reading = DEFAULT) -> Run:
    """Run ``scheme`` with ``budget`` evaluations per axis for every seed (vectorised
    over seeds; a seed's result is the same whichever seeds run beside it)."""
    task = task or paper_task()
    scheme, budget, seeds_ = check_scheme(scheme), check_sample_count(budget, "budget"), seed_list(seeds)
    problems = axis_problems(task, reading)
    search = SCHEME_INFO[scheme].search
    parts: list[list[SearchTrace]] = [[] for _ in problems]
    evaluations = [0] * len(problems)
    for start in range(0, len(seeds_), SEED_BLOCK):
        uniforms = seed_uniforms(seeds_[start:start + SEED_BLOCK], len(problems), budget)
        for a, problem in enumerate(problems):
            before = problem.objective.count
            parts[a].append(search(problem, budget, uniforms[:, a]))
            evaluations[a] = problem.objective.count - before
            if evaluations[a] != budget:  # a scheme that over- or underspends is a bug, not bad input
                raise AssertionError(f"scheme {scheme} spent {evaluations[a]} evaluations on axis {task.axes[a]}, "
                                     f"budget {budget}")
    traces = [SearchTrace(np.concatenate([t.points for t in p]), np.concatenate([t.log_values for t in p]), p[0].rounds)
              for p in parts]
    optimum = np.array([p.objective.mode() for p in problems])
    return Run(task, reading, scheme, budget, seeds_, traces, evaluations, optimum)


def solve_adaptive(task: Task | None = None, scheme: str = DEFAULT_SCHEME, budget: int = DEFAULT_BUDGET,
                   seed: int = 0, reading: Reading = DEFAULT) -> Solution:
    """What ``solve(task, method="adaptive", scheme=..., budget=..., seed=...)`` returns:
    one seed's policy; ``samples``/``values`` per axis hold the evaluated points (in the
    order evaluated) and V at each."""
    task = task or paper_task()
    seed = check_seed(seed)
    result = run(task, scheme, budget, [seed], reading)
    return Solution(
        task, dict(zip(task.axes, map(float, result.picks[0]))), "adaptive", reading, budget=result.budget,
        seed=seed, scheme=scheme,
        samples={a: t.points[0].copy() for a, t in zip(task.axes, result.traces)},
        values={a: np.exp(t.log_values[0]) for a, t in zip(task.axes, result.traces)},
    )


def _study(task: Task, reading: Reading, seeds_: np.ndarray, optimum: np.ndarray,
           picks: dict[int, np.ndarray], method: str, scheme: str | None = None) -> Study:
    budget = method == "adaptive"
    rows = [CountStats(None if budget else n, n if budget else None, p, p - optimum, optimum.copy(), 0.0)
            for n, p in sorted(picks.items())]
    return Study(task, reading, seeds_, optimum, rows, method=method, scheme=scheme)


def study_adaptive(task: Task | None = None, budgets: Iterable[int] = (DEFAULT_BUDGET,),
                   seeds: int | Iterable[int] = 1000, scheme: str = DEFAULT_SCHEME,
                   reading: Reading = DEFAULT) -> Study:
    """The study over seeds for an adaptive scheme: one row per budget with the uniform
    study's statistics, against the continuous optimum. The objective is the continuous limit at every budget, so each
    row's ``target`` is that optimum and its ``drift_mm`` is 0."""
    task = task or paper_task()
    scheme = check_scheme(scheme)
    counts = check_counts(budgets, "budget")
    seeds_ = seed_list(seeds)
    optimum = closed_form(task, reading)
    return _study(task, reading, seeds_, optimum, {b: run(task, scheme, b, seeds_, reading).picks for b in counts},
                  "adaptive", scheme)


def uniform_limit_picks(task: Task, n_max: int, seeds: int | Iterable[int], reading: Reading = DEFAULT) -> np.ndarray:
    """Uniform sampling as the paper draws it (:func:`apbi_lite.sampling.uniform_samples`:
    the reading's rounding and shared set, nested in n) but scored with the
    continuous-limit value function like the adaptive schemes: (seeds, n_max, axes), the
    pick of each seed's first n samples at [:, n - 1]."""
    n_max, seeds_ = check_sample_count(n_max), seed_list(seeds)
    problems = axis_problems(task, reading)
    blocks = []
    for start in range(0, len(seeds_), SEED_BLOCK):
        samples = uniform_samples(task, n_max, seeds_[start:start + SEED_BLOCK], reading)
        per_axis = []
        for problem, u in zip(problems, samples):
            v = problem.objective.log_value(u)
            previous = np.concatenate([np.full(v.shape[:-1] + (1,), -np.inf),
                                       np.maximum.accumulate(v, axis=-1)[..., :-1]], axis=-1)
            improves = v > previous
            improves[..., 0] = True
            # the running argmax: the last sample that beat every earlier one (ties keep the first)
            index = np.maximum.accumulate(np.where(improves, np.arange(v.shape[-1]), 0), axis=-1)
            per_axis.append(np.take_along_axis(np.asarray(u, float), index, axis=-1))
        blocks.append(np.stack(per_axis, axis=-1))
    return np.concatenate(blocks)


def study_uniform_limit(task: Task | None = None, samples: Iterable[int] = (DEFAULT_BUDGET,),
                        seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT) -> Study:
    """The uniform baseline on the adaptive schemes' objective, as a :class:`Study`."""
    task = task or paper_task()
    counts = check_counts(samples)
    seeds_ = seed_list(seeds)
    picks = uniform_limit_picks(task, counts[-1], seeds_, reading)
    return _study(task, reading, seeds_, closed_form(task, reading), {n: picks[:, n - 1] for n in counts},
                  "uniform (scored on the limit objective)")




def study_design(task: Task | None = None, samples: Iterable[int] = (DEFAULT_BUDGET,),
                 seeds: int | Iterable[int] = 1000, design: str = "stratified", reading: Reading = DEFAULT) -> Study:
    """A non-adaptive design (:data:`~apbi_lite.adaptive.designs.DESIGNS`) with n points per
    axis, scored on the limit objective like the schemes, as a :class:`Study` (one row
    per n, against the continuous optimum): ``study(task, samples, seeds, method=design)``."""
    task = task or paper_task()
    design = check_design(design)
    counts = check_counts(samples)
    seeds_ = seed_list(seeds)
    picks = design_picks(task, design, counts, seeds_, reading)
    return _study(task, reading, seeds_, closed_form(task, reading), picks, design)
