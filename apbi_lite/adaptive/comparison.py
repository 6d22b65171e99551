"""How the schemes compare: every method at the same budgets, every scheme on every
task, where each fails, and the evaluations each needs for 1 mm in 95% of seeds (with
the record notebook 06 prints, recomputed by a test).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from functools import partial

from ..convergence.study import uniform_study
from ..exact import closed_form
from ..readings import DEFAULT, Reading
from ..results import Study, share_within
from ..sampling import seed_list
from ..task import Task
from .runs import DEFAULT_BUDGET, Run, run, study_adaptive, study_uniform_limit, uniform_limit_picks
from .schemes import SCHEMES
from .tasks import TASKS


def first_budget_holding(budgets: Sequence[int], shares: Sequence[float], share: float = 0.95) -> int | None:
    """The smallest of ``budgets`` (ascending) from which the share stays at or above
    ``share`` for every larger budget listed; None if the largest misses it."""
    ok = [s >= share - 1e-12 for s in shares]
    if not ok or not ok[-1]:
        return None
    i = len(ok) - 1
    while i > 0 and ok[i - 1]:
        i -= 1
    return int(budgets[i])


def evaluations_to(study: Study, mm: float = 1.0, share: float = 0.95) -> int | None:
    """From a study's rows: the evaluations (budget or sample count) from which at least
    ``share`` of seeds are within ``mm`` on every axis (None: not by its largest row)."""
    return first_budget_holding([r.evaluations for r in study.rows], [r.within(mm) for r in study.rows], share)


def uniform_evaluations_to(task: Task, seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT,
                           mm: float = 1.0, share: float = 0.95, n_max: int = 1000) -> int | None:
    """Uniform sampling on the limit objective, every n from 1 to ``n_max``: the exact
    sample count from which ``share`` of seeds are within ``mm`` on every axis."""
    picks = uniform_limit_picks(task, n_max, seeds, reading)
    shares = share_within(picks - closed_form(task, reading), mm)
    return first_budget_holding(list(range(1, n_max + 1)), list(shares), share)


def compare(task: Task | None = None, budgets: Iterable[int] = (10, 20, 30, 50, 100), seeds: int | Iterable[int] = 1000,
            reading: Reading = DEFAULT, schemes: Sequence[str] = SCHEMES, progress: bool = False) -> dict[str, Study]:
    """Uniform sampling (on the same limit objective) and each scheme at the same
    budgets: method name -> :class:`Study`, rows per budget. ``progress`` prints one
    line per method as it finishes, with its wall time."""
    budgets = sorted(set(budgets))
    n_seeds = len(seed_list(seeds))
    uniform = partial(study_uniform_limit, task, budgets, seeds, reading)
    runs: list[tuple[str, Callable[[], Study]]] = [("uniform", uniform)]
    runs += [(s, partial(study_adaptive, task, budgets, seeds, s, reading)) for s in schemes]
    out = {}
    for name, make in runs:
        start = time.perf_counter()
        out[name] = make()
        if progress:
            print(f"{name}: {len(budgets)} budgets x {n_seeds} seeds in {time.perf_counter() - start:.1f} s",
                  flush=True)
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


#: The budgets at which the schemes are tried when counting evaluations to 1 mm.
BUDGETS = (5, 10, 15, 20, 25, 30, 40, 50, 60, 80, 100, 150, 200, 300)


#: The sample counts at which APBI as the paper runs it (its sampled objective) is tried.
PAPER_COUNTS = (20, 30, 40, 54, 60, 80, 100, 150, 200, 250, 300, 400, 500, 600, 800, 1000)


#: Uniform sampling on the limit objective is tried at every n from 1 to this.
UNIFORM_N_MAX = 1000


#: The columns of :func:`evaluations_needed`, in order, and the largest count each tries.
EVALUATION_METHODS = {"uniform, paper": PAPER_COUNTS[-1], "uniform, limit": UNIFORM_N_MAX,
                      **{s: BUDGETS[-1] for s in SCHEMES}}


def evaluations_needed(task: Task, seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT,
                       mm: float = 1.0, share: float = 0.95) -> dict[str, int | None]:
    """Per method, the evaluations per axis from which ``share`` of seeds are within
    ``mm`` of the continuous optimum on every axis (None: not by the largest tried):
    "uniform, paper" is APBI as the paper runs it (:func:`apbi_lite.convergence.study.uniform_study`, at
    :data:`PAPER_COUNTS`), "uniform, limit" the paper's samples on the limit objective
    (every n to :data:`UNIFORM_N_MAX`), then each scheme (at :data:`BUDGETS`). About
    9 s per task for 1,000 seeds."""
    out = {"uniform, paper": evaluations_to(uniform_study(task, PAPER_COUNTS, seeds, reading), mm, share),
           "uniform, limit": uniform_evaluations_to(task, seeds, reading, mm, share, UNIFORM_N_MAX)}
    for scheme in SCHEMES:
        out[scheme] = evaluations_to(study_adaptive(task, BUDGETS, seeds, scheme, reading), mm, share)
    return out


#: :func:`evaluations_needed` on each of :data:`TASKS` for seeds 0..999, as recorded from
#: ``python -m benchmarks adaptive``. Recomputing takes about 35 s, too long for notebook
#: 06, which prints this record; ``tests/adaptive/test_adaptive.py`` recomputes it and fails if the
#: package no longer gives these numbers.
RECORDED_EVALUATIONS: dict[str, dict[str, int | None]] = {
    "paper": {"uniform, paper": 400, "uniform, limit": 306, "belief": 20, "refine": 300, "cem": 50},
    "two-peak": {"uniform, paper": 400, "uniform, limit": 451, "belief": 25, "refine": 300, "cem": 300},
    "edge": {"uniform, paper": None, "uniform, limit": 289, "belief": 15, "refine": 25, "cem": 100},
    "apart": {"uniform, paper": None, "uniform, limit": 309, "belief": None, "refine": 25, "cem": 50},
}


#: The seeds :data:`RECORDED_EVALUATIONS` was computed over.
RECORDED_SEEDS = 1000
