"""Adaptive point selection against the non-adaptive baselines, side by side in one run.

Prints, per task: the evaluations per axis each method needs before the pick is within
1 mm of the continuous optimum on every axis in 95% of 1,000 seeds, on a fine grid of
budgets, with a bootstrap interval over seeds (:func:`apbi_lite.adaptive.evaluations_needed`;
notebook 06 prints the record of this table, :data:`apbi_lite.adaptive.RECORDED_EVALUATIONS`,
and this says whether it still matches, printing the record to paste if not); the target
figure (a budget of 30, the best scheme within 1 mm in at least 95% of 1,000 seeds on
Table 1 and on the two-peak and edge tasks) with where each scheme fails; and the wall
time per solve. Every method is scored on the continuous-limit value function
(:mod:`apbi_lite.adaptive`); "uniform, paper" is APBI on uniform samples as the paper runs
it (the default reading's sampled objective), for reference.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial

from apbi_lite import adaptive as A
from apbi_lite import paper_task, share_within, solve
from apbi_lite.exact import closed_form
from benchmarks.timing import best_of

SEEDS = 1000
HARD = ("paper", "two-peak", "edge")  # the tasks the target figure is stated for


def main() -> None:
    started = time.perf_counter()
    print(f"Evaluations per axis from which every axis is within 1 mm of the continuous optimum in 95% of {SEEDS} "
          f"seeds [bootstrap 95% interval, {A.RESAMPLES} resamples of the seeds]")
    print(f"(uniform, limit: every n from 1 to {A.UNIFORM_N_MAX}; uniform, paper: every 10th n to "
          f"{A.PAPER_COUNTS[-1]}; designs and schemes: every budget to 50, every 5th to 150, every 25th to "
          f"{A.BUDGETS[-1]})", flush=True)
    table = {}
    for name, make in A.TASKS.items():
        task = make()
        table[name] = A.evaluations_needed(task, SEEDS)
        print(f"{name}: optimum " + " ".join(f"{v:6.2f}" for v in closed_form(task)) + " mm", flush=True)
    print(A.format_evaluations(table))
    if SEEDS == A.RECORDED_SEEDS:
        same = table == A.RECORDED_EVALUATIONS
        print("the same as the record notebook 06 prints (adaptive.RECORDED_EVALUATIONS):",
              "yes" if same else "NO: update the record to")
        if not same:
            print("{\n" + "".join(f"    {name!r}: {{\n" + "".join(f"        {m!r}: {t!r},\n" for m, t in row.items())
                                  + "    },\n" for name, row in table.items()) + "}")

    at_30 = A.runs_at(30, SEEDS)
    print(f"\nThe figure: a budget of 30 evaluations per axis, {SEEDS} seeds, share within 1 mm on every axis")
    print(A.format_runs_at(at_30))
    best = {name: max(A.SCHEMES, key=lambda s: share_within(at_30[name][s].errors, 1.0)) for name in at_30}
    scores = {name: share_within(at_30[name][A.DEFAULT_SCHEME].errors, 1.0) for name in HARD}
    holds = all(v >= 0.95 for v in scores.values())
    print("\nbest scheme at 30 per task: " + ", ".join(f"{n} {s}" for n, s in best.items()))
    print(f"figure ({A.DEFAULT_SCHEME}, the default scheme, >= 95% on " + ", ".join(HARD) + "): "
          + ", ".join(f"{100 * v:.1f}%" for v in scores.values()) + (" -> HOLDS" if holds else " -> DOES NOT HOLD"))

    print("\nWhere each scheme fails at a budget of 30 (an axis below 95% within 1 mm):")
    for s, fails in A.failures(at_30).items():
        print(f"  {s:<7} {'; '.join(fails) or 'nowhere on these tasks'}")
        print(f"          assumes: {A.SCHEME_INFO[s].assumes}")

    task = paper_task()
    print("\nWall time per solve, Table 1 (best of 20, one seed):")
    rows: list[tuple[str, Callable[[], object]]] = [
        ("uniform, 30 samples (core solve)", partial(solve, task, n_samples=30, seed=0)),
        ("uniform, 300 samples (core solve)", partial(solve, task, n_samples=300, seed=0)),
        ("closed form (core solve)", partial(solve, task, method="closed-form"))]
    rows += [(f"{s}, budget 30 (solve_adaptive)", partial(A.solve_adaptive, task, s, 30, 0)) for s in A.SCHEMES]
    for label, fn in rows:
        print(f"  {label:<36} {best_of(fn, 20) * 1e3:7.2f} ms")
    print(f"Vectorised over {SEEDS} seeds x 3 axes, budget 30 (best of 3):")
    for s in A.SCHEMES:
        print(f"  {s:<36} {best_of(partial(A.run, task, s, 30, SEEDS), 3) * 1e3:7.1f} ms")
    for d in A.DESIGNS:
        print(f"  {d + ' (design)':<36} {best_of(partial(A.study_design, task, [30], SEEDS, d), 3) * 1e3:7.1f} ms")
    print(f"\n(benchmark ran in {time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
