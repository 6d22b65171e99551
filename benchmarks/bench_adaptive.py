"""Adaptive point selection against uniform sampling (issue 5), side by side in one run.

Prints, per task: the evaluations per axis each method needs before the pick is within
1 mm of the continuous optimum on every axis in 95% of 1,000 seeds; the issue's figure
(a budget of 30, the best scheme within 1 mm in at least 95% of 1,000 seeds on Table 1
and on the two-peak and edge tasks) with where each scheme fails; and the wall time
per solve. Every method is scored on the continuous-limit value function
(:mod:`apbi_lite.adaptive`); "uniform, paper" is APBI on uniform samples as the paper
runs it (the default reading's sampled objective), for reference.
"""

from __future__ import annotations

import time

import numpy as np

from apbi_lite import solve, study
from apbi_lite import adaptive as A

from benchmarks.timing import best_of

SEEDS = 1000
BUDGETS = (5, 10, 15, 20, 25, 30, 40, 50, 60, 80, 100, 150, 200, 300)
PAPER_COUNTS = (20, 30, 40, 54, 60, 80, 100, 150, 200, 250, 300, 400, 500, 600, 800, 1000)
HARD = ("paper", "two-peak", "edge")  # the tasks the figure is stated for


def _n(value, largest) -> str:
    return f"{value}" if value is not None else f">{largest}"


def main() -> None:
    started = time.perf_counter()
    print(f"Evaluations per axis until every axis is within 1 mm of the continuous optimum in 95% of {SEEDS} seeds")
    print("(uniform, limit: every n from 1 to 1000; schemes: budgets " + ", ".join(map(str, BUDGETS)) +
          "; uniform, paper: " + ", ".join(map(str, PAPER_COUNTS[:4])) + ", ... 1000 samples)")
    head = f"{'task':<9} {'optimum (mm)':<22} {'uniform, paper':>14} {'uniform, limit':>14}" + \
        "".join(f"{s:>8}" for s in A.SCHEMES)
    print(head)
    at_30: dict[str, dict[str, A.Run]] = {}
    for name, make in A.TASKS.items():
        task = make()
        paper = A.evaluations_to(study(task, PAPER_COUNTS, SEEDS))
        uniform = A.uniform_evaluations_to(task, SEEDS, n_max=1000)
        needed = {}
        for scheme in A.SCHEMES:
            needed[scheme] = A.evaluations_to(A.study_adaptive(task, BUDGETS, SEEDS, scheme))
        at_30[name] = {s: A.run(task, s, 30, SEEDS) for s in A.SCHEMES}
        optimum = next(iter(at_30[name].values())).optimum
        print(f"{name:<9} {' '.join(f'{v:6.2f}' for v in optimum):<22} {_n(paper, 1000):>14} {_n(uniform, 1000):>14}"
              + "".join(f"{_n(needed[s], BUDGETS[-1]):>8}" for s in A.SCHEMES), flush=True)

    print(f"\nThe figure: a budget of 30 evaluations per axis, {SEEDS} seeds, share within 1 mm on every axis "
          "(per axis in brackets)")
    print(f"{'task':<9}" + "".join(f"{s:>26}" for s in A.SCHEMES))
    for name, runs in at_30.items():
        cells = []
        for s in A.SCHEMES:
            err = np.abs(runs[s].errors)
            per_axis = "/".join(f"{100 * np.mean(err[:, a] <= 1 + 1e-9):.0f}" for a in range(err.shape[1]))
            cells.append(f"{100 * A.within_every_axis(runs[s].errors):5.1f}% ({per_axis})")
        print(f"{name:<9}" + "".join(f"{c:>26}" for c in cells))
    best = {name: max(A.SCHEMES, key=lambda s: A.within_every_axis(at_30[name][s].errors)) for name in at_30}
    scores = {name: A.within_every_axis(at_30[name][A.DEFAULT_SCHEME].errors) for name in HARD}
    holds = all(v >= 0.95 for v in scores.values())
    print(f"\nbest scheme at 30 per task: " + ", ".join(f"{n} {s}" for n, s in best.items()))
    print(f"figure ({A.DEFAULT_SCHEME}, the default scheme, >= 95% on " + ", ".join(HARD) + "): "
          + ", ".join(f"{100 * v:.1f}%" for v in scores.values()) + (" -> HOLDS" if holds else " -> DOES NOT HOLD"))

    print("\nWhere each scheme fails at a budget of 30 (an axis below 95% within 1 mm):")
    for s in A.SCHEMES:
        fails = []
        for name, runs in at_30.items():
            err = np.abs(runs[s].errors)
            axes = [runs[s].task.axes[a] for a in range(err.shape[1]) if np.mean(err[:, a] <= 1 + 1e-9) < 0.95]
            if axes:
                fails.append(f"{name} ({', '.join(axes)})")
        print(f"  {s:<7} {'; '.join(fails) or 'nowhere on these tasks'}")
        print(f"          assumes: {A.SCHEME_INFO[s].assumes}")

    task = A.paper_task()
    print("\nWall time per solve, Table 1 (best of 20, one seed):")
    rows = [("uniform, 30 samples (core solve)", lambda: solve(task, n_samples=30, seed=0)),
            ("uniform, 300 samples (core solve)", lambda: solve(task, n_samples=300, seed=0)),
            ("closed form (core solve)", lambda: solve(task, method="closed-form"))]
    rows += [(f"{s}, budget 30 (solve_adaptive)", lambda s=s: A.solve_adaptive(task, s, 30, 0)) for s in A.SCHEMES]
    for label, fn in rows:
        print(f"  {label:<36} {best_of(fn, 20) * 1e3:7.2f} ms")
    print(f"Vectorised over {SEEDS} seeds x 3 axes, budget 30 (best of 3):")
    for s in A.SCHEMES:
        print(f"  {s:<36} {best_of(lambda s=s: A.run(task, s, 30, SEEDS), 3) * 1e3:7.1f} ms")
    print(f"\n(benchmark ran in {time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
