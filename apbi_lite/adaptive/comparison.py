"""How the methods compare: every method at the same budgets, every scheme on every
task, where each fails, and the evaluations each needs for 1 mm in 95% of seeds on a
fine grid of budgets, with a bootstrap interval over seeds (and the record notebook 06
prints, recomputed by a test).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from ..convergence.study import uniform_study
from ..exact import closed_form
from ..readings import DEFAULT, Reading
from ..results import WITHIN_TOLERANCE, Study, share_within
from ..sampling import seed_list, uniform_samples
from ..task import Task
from .designs import DESIGNS, design_picks, distinct_points, unit_design
from .objective import axis_problems
from .runs import DEFAULT_BUDGET, Run, run, study_adaptive, study_design, study_uniform_limit, uniform_limit_picks
from .schemes import SCHEMES
from .tasks import TASKS


def first_budget_holding(budgets: Sequence[int], shares: Sequence[float], share: float = 0.95) -> int | None:
    """The smallest of ``budgets`` (ascending) from which the share stays at or above
    ``share`` for every larger budget listed; None if the largest misses it."""
    first = float(first_budgets_holding(budgets, np.asarray(shares, dtype=float), share))
    return int(first) if np.isfinite(first) else None


def compare(task: Task | None = None, budgets: Iterable[int] = (10, 20, 30, 50, 100), seeds: int | Iterable[int] = 1000,
            reading: Reading = DEFAULT, schemes: Sequence[str] = SCHEMES, designs: Sequence[str] = DESIGNS,
            progress: bool = False) -> dict[str, Study]:
    """Uniform sampling and each design (on the same limit objective) and each scheme at
    the same budgets: method name -> :class:`Study`, rows per budget. ``progress`` prints
    one line per method as it finishes, with its wall time, to the terminal
    (``sys.__stderr__``), never into a notebook's outputs."""
    budgets = sorted(set(budgets))
    n_seeds = len(seed_list(seeds))
    runs: list[tuple[str, Callable[[], Study]]] = [("uniform", partial(study_uniform_limit, task, budgets, seeds,
                                                                        reading))]
    runs += [(d, partial(study_design, task, budgets, seeds, d, reading)) for d in designs]
    runs += [(s, partial(study_adaptive, task, budgets, seeds, s, reading)) for s in schemes]
    out = {}
    for name, make in runs:
        start = time.perf_counter()
        out[name] = make()
        if progress:
            print(f"{name}: {len(budgets)} budgets x {n_seeds} seeds in {time.perf_counter() - start:.1f} s",
                  file=sys.__stderr__, flush=True)
    return out


def runs_at(budget: int = DEFAULT_BUDGET, seeds: int | Iterable[int] = 1000,
            tasks: Mapping[str, Callable[[], Task]] | None = None, schemes: Sequence[str] = SCHEMES,
            reading: Reading = DEFAULT) -> dict[str, dict[str, Run]]:
    """Every scheme on every task (default :data:`TASKS`) at one budget: task -> scheme -> :class:`Run`."""
    tasks = TASKS if tasks is None else tasks
    return {name: {s: run(make(), s, budget, seeds, reading) for s in schemes} for name, make in tasks.items()}


def failures(runs: Mapping[str, Mapping[str, Run]], mm: float = 1.0, share: float = 0.95) -> dict[str, list[str]]:
    """Where each scheme fails in :func:`runs_at`'s runs: scheme -> ["task (axes)", ...]
    for every task with an axis on which fewer than ``share`` of seeds are within ``mm``."""
    out: dict[str, list[str]] = {}
    for name, by_scheme in runs.items():
        for s, result in by_scheme.items():
            axes = [a for a, v in zip(result.task.axes, share_within(result.errors, mm, per_axis=True))
                    if v < share - 1e-12]
            out.setdefault(s, [])
            if axes:
                out[s].append(f"{name} ({', '.join(axes)})")
    return out


#: The fine grid of budgets (evaluations per axis) at which the designs and schemes are
#: tried when counting evaluations to 1 mm: every budget to 50, every 5th to 150, every
#: 25th to 400 (far enough past 300 to see whether a share that reaches 95% stays there).
BUDGETS = tuple(range(1, 51)) + tuple(range(55, 151, 5)) + tuple(range(175, 401, 25))


#: The sample counts at which APBI as the paper runs it (its sampled objective) is tried.
PAPER_COUNTS = tuple(range(10, 1001, 10))


#: Uniform sampling on the limit objective is tried at every n from 1 to this.
UNIFORM_N_MAX = 1000


#: The columns of :func:`evaluations_needed`, in order, and the largest count each tries.
EVALUATION_METHODS = {"uniform, paper": PAPER_COUNTS[-1], "uniform, limit": UNIFORM_N_MAX,
                      **{d: BUDGETS[-1] for d in DESIGNS}, **{s: BUDGETS[-1] for s in SCHEMES}}


#: Bootstrap resamples of the seeds for each threshold's interval, and the seed they are drawn with.
RESAMPLES = 1000
RESAMPLE_SEED = 0


@dataclass(frozen=True)
class Threshold:
    """Evaluations per axis from which a share of seeds holds, with a bootstrap interval.

    ``evaluations``: the first budget of the grid from which the share stays at or above
    the target on every larger budget of the grid; ``low``/``high``: the 2.5% and 97.5%
    points of the same threshold over seed sets resampled with replacement. None means
    "not by the grid's largest budget" (``largest``)."""

    evaluations: int | None
    low: int | None
    high: int | None
    largest: int

    def text(self) -> str:
        """"20 [15, 25]"; "> 400" where the grid's largest budget is not enough."""
        def one(v: int | None) -> str:
            return str(v) if v is not None else f"> {self.largest}"
        return f"{one(self.evaluations)} [{one(self.low)}, {one(self.high)}]"


def first_budgets_holding(budgets: Sequence[int], shares: np.ndarray, share: float = 0.95) -> np.ndarray:
    """:func:`first_budget_holding` for many rows of ``shares`` (..., budgets) at once:
    the budget per row, as floats, inf where the largest budget misses."""
    ok = np.asarray(shares) >= share - 1e-12
    holds_on = np.flip(np.logical_and.accumulate(np.flip(ok, -1), axis=-1), -1)  # ok here and at every larger
    first = np.argmax(holds_on, axis=-1)
    found = holds_on.any(axis=-1)
    return np.where(found, np.asarray(budgets, dtype=float)[first], np.inf)


def threshold(budgets: Sequence[int], success: np.ndarray, share: float = 0.95, resamples: int = RESAMPLES,
              seed: int = RESAMPLE_SEED) -> Threshold:
    """The :class:`Threshold` of a (seeds, budgets) success matrix (True: that seed's
    pick at that budget is close enough). The bootstrap draws ``resamples`` seed sets of
    the same size with replacement (``numpy.random.default_rng(seed)``), as multinomial
    counts per seed, and recomputes the threshold on each."""
    success = np.asarray(success, dtype=float)
    n = success.shape[0]
    counts = np.random.default_rng(seed).multinomial(n, np.full(n, 1.0 / n), size=resamples)
    boot = first_budgets_holding(budgets, counts @ success / n, share)
    low, high = (float(v) for v in np.quantile(boot, [0.025, 0.975], method="inverted_cdf"))
    point = float(first_budgets_holding(budgets, success.mean(axis=0), share))

    def whole(v: float) -> int | None:
        return int(v) if np.isfinite(v) else None
    return Threshold(whole(point), whole(low), whole(high), int(budgets[-1]))


def successes(task: Task, method: str, counts: Sequence[int], seeds: int | Iterable[int] = 1000,
              reading: Reading = DEFAULT, mm: float = 1.0) -> np.ndarray:
    """(seeds, counts) booleans: whether each seed's pick is within ``mm`` of the
    continuous optimum on every axis at each count, for ``method``: "uniform, paper"
    (APBI's sampled objective), "uniform, limit", a design or a scheme (the limit
    objective)."""
    seeds_ = seed_list(seeds)
    optimum = closed_form(task, reading)
    if method == "uniform, paper":
        study = uniform_study(task, counts, seeds_, reading)
        errors = np.stack([row.errors for row in study.rows], axis=1)
    elif method == "uniform, limit":
        errors = uniform_limit_picks(task, max(counts), seeds_, reading)[:, np.asarray(counts) - 1] - optimum
    elif method in DESIGNS:
        picks = design_picks(task, method, counts, seeds_, reading)
        errors = np.stack([picks[n] for n in counts], axis=1) - optimum
    else:
        errors = np.stack([run(task, method, n, seeds_, reading).picks for n in counts], axis=1) - optimum
    return np.all(np.abs(errors) <= mm + WITHIN_TOLERANCE, axis=-1)


def distinct_at(task: Task, method: str, n: int, seeds: int | Iterable[int] = 1000,
                reading: Reading = DEFAULT) -> float:
    """The distinct points ``method`` evaluates per axis with n evaluations, averaged
    over seeds and axes: the paper's uniform draws repeat once rounded to whole mm
    (both "uniform" methods draw them); a design's continuous points do not; a scheme's
    repeat where it evaluates a point again, as refinement does once its window, shrinking
    to 2/k of itself each round, has collapsed onto the peak below floating-point spacing."""
    seeds_ = seed_list(seeds)
    if method.startswith("uniform"):
        points = np.stack(uniform_samples(task, n, seeds_, reading))
    elif method in DESIGNS:
        bounds = np.array([[p.lo, p.hi] for p in axis_problems(task, reading)])
        unit = np.moveaxis(unit_design(method, n, seeds_, len(task.axes)), 1, 0)
        points = bounds[:, :1, None] + unit * (bounds[:, 1:, None] - bounds[:, :1, None])
    else:
        points = np.stack([t.points for t in run(task, method, n, seeds_, reading).traces])
    return float(distinct_points(points).mean())


def method_counts(method: str) -> tuple[int, ...]:
    """The grid :func:`evaluations_needed` tries ``method`` on."""
    if method == "uniform, paper":
        return PAPER_COUNTS
    if method == "uniform, limit":
        return tuple(range(1, UNIFORM_N_MAX + 1))
    return BUDGETS


def evaluations_needed(task: Task, seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT,
                       mm: float = 1.0, share: float = 0.95,
                       methods: Iterable[str] = EVALUATION_METHODS) -> dict[str, Threshold]:
    """Per method of ``methods`` (:data:`EVALUATION_METHODS`), the evaluations per axis from which
    ``share`` of seeds are within ``mm`` of the continuous optimum on every axis, with a
    bootstrap interval over the seeds (:func:`threshold`): "uniform, paper" is APBI as
    the paper runs it (:data:`PAPER_COUNTS`), "uniform, limit" the paper's samples on the
    limit objective (every n to :data:`UNIFORM_N_MAX`), then each design and scheme (at
    :data:`BUDGETS`). About a minute per task for 1,000 seeds."""
    return {m: threshold(method_counts(m), successes(task, m, method_counts(m), seeds, reading, mm), share)
            for m in methods}


#: :func:`evaluations_needed` on each of :data:`TASKS` for seeds 0..999, as recorded from
#: ``python -m benchmarks adaptive``. Recomputing takes minutes, too long for notebook 06,
#: which prints this record; ``tests/adaptive/test_adaptive.py`` recomputes it and fails if
#: the package no longer gives these numbers.
RECORDED_EVALUATIONS: dict[str, dict[str, Threshold]] = {
    "paper": {
        "uniform, paper": Threshold(evaluations=380, low=370, high=410, largest=1000),
        "uniform, limit": Threshold(evaluations=306, low=292, high=318, largest=1000),
        "stratified": Threshold(evaluations=125, low=125, high=135, largest=400),
        "lattice": Threshold(evaluations=85, low=80, high=85, largest=400),
        "sobol": Threshold(evaluations=140, low=130, high=175, largest=400),
        "belief": Threshold(evaluations=19, low=17, high=20, largest=400),
        "prior": Threshold(evaluations=16, low=15, high=17, largest=400),
        "refine": Threshold(evaluations=375, low=375, high=None, largest=400),
        "cem": Threshold(evaluations=44, low=44, high=50, largest=400),
    },
    "two-peak": {
        "uniform, paper": Threshold(evaluations=380, low=330, high=420, largest=1000),
        "uniform, limit": Threshold(evaluations=451, low=412, high=504, largest=1000),
        "stratified": Threshold(evaluations=120, low=115, high=120, largest=400),
        "lattice": Threshold(evaluations=75, low=75, high=75, largest=400),
        "sobol": Threshold(evaluations=130, low=130, high=130, largest=400),
        "belief": Threshold(evaluations=23, low=23, high=25, largest=400),
        "prior": Threshold(evaluations=12, low=12, high=13, largest=400),
        "refine": Threshold(evaluations=275, low=275, high=275, largest=400),
        "cem": Threshold(evaluations=275, low=275, high=275, largest=400),
    },
    "edge": {
        "uniform, paper": Threshold(evaluations=None, low=None, high=None, largest=1000),
        "uniform, limit": Threshold(evaluations=289, low=270, high=307, largest=1000),
        "stratified": Threshold(evaluations=135, low=130, high=140, largest=400),
        "lattice": Threshold(evaluations=85, low=80, high=85, largest=400),
        "sobol": Threshold(evaluations=125, low=125, high=130, largest=400),
        "belief": Threshold(evaluations=15, low=13, high=15, largest=400),
        "prior": Threshold(evaluations=11, low=10, high=11, largest=400),
        "refine": Threshold(evaluations=22, low=21, high=22, largest=400),
        "cem": Threshold(evaluations=110, low=95, high=110, largest=400),
    },
    "apart": {
        "uniform, paper": Threshold(evaluations=None, low=None, high=None, largest=1000),
        "uniform, limit": Threshold(evaluations=309, low=296, high=323, largest=1000),
        "stratified": Threshold(evaluations=120, low=120, high=120, largest=400),
        "lattice": Threshold(evaluations=75, low=75, high=75, largest=400),
        "sobol": Threshold(evaluations=125, low=120, high=125, largest=400),
        "belief": Threshold(evaluations=None, low=None, high=None, largest=400),
        "prior": Threshold(evaluations=None, low=None, high=None, largest=400),
        "refine": Threshold(evaluations=22, low=22, high=22, largest=400),
        "cem": Threshold(evaluations=42, low=40, high=43, largest=400),
    },
}


#: The seeds :data:`RECORDED_EVALUATIONS` was computed over.
RECORDED_SEEDS = 1000
