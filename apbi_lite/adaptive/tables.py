"""Text tables of notebook 06: the comparison at fixed budgets, the schemes on every
task, and the evaluations each method needs (:mod:`apbi_lite.adaptive.comparison`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..results import Study, seeds_share, share_within
from .comparison import EVALUATION_METHODS, Threshold
from .runs import Run


def format_compare(studies: Mapping[str, Study], budgets: Sequence[int] = (10, 20, 30, 50, 100),
                   title: str = "Table 1") -> str:
    """:func:`compare`'s studies as text: per method and listed budget, the median and
    95th percentile of the distance to the optimum (mm) and the shares of seeds within 1
    and 2 mm on every axis."""
    seeds = len(next(iter(studies.values())).seeds)
    lines = [f"{title}, {seeds} seeds: distance to the optimum (mm) and share of seeds within 1 mm on every axis "
             "[95% Wilson interval]",
             f"{'method':<10} {'budget':>6} {'median':>8} {'p95':>8}  {'within 1 mm':<21}"]
    for name, result in studies.items():
        for row in result.rows:
            if row.evaluations in budgets:
                lines.append(f"{name:<10} {row.evaluations:>6} {row.median_error_mm:>8.3f} {row.p95_error_mm:>8.3f}  "
                             f"{share_text(row.errors, 1.0)}")
    return "\n".join(lines)


def share_text(errors: np.ndarray, mm: float = 1.0, per_axis: bool = False) -> str:
    """The share of seeds within ``mm`` (on every axis, or per axis) with its 95% Wilson
    interval: "97.1% [96.0, 97.9]"."""
    shares = np.atleast_1d(share_within(errors, mm, per_axis))
    return " / ".join(seeds_share(float(s), len(errors)) for s in shares)


def format_runs_at(runs: Mapping[str, Mapping[str, Run]], mm: float = 1.0) -> str:
    """:func:`runs_at` as text: per task, one line per scheme with the share of seeds
    within ``mm`` on every axis [95% Wilson interval] and the share per axis (%)."""
    lines = [f"{'task':<9} {'scheme':<7} {'within ' + format(mm, 'g') + ' mm on every axis':<24} per axis (%)"]
    for name, by_scheme in runs.items():
        for s, result in by_scheme.items():
            per_axis = "/".join(f"{100 * v:.0f}" for v in share_within(result.errors, mm, per_axis=True))
            lines.append(f"{name:<9} {s:<7} {share_text(result.errors, mm):<24} {per_axis}")
    return "\n".join(lines)


def format_ablation(runs_by_budget: Mapping[int, Mapping[str, Mapping[str, Run]]], mm: float = 1.0,
                    ablation: str = "prior", full: str = "belief") -> str:
    """budget -> :func:`runs_at`'s runs as text: per task and budget, the share of seeds
    within ``mm`` on every axis [95% Wilson interval] for the ablation (``prior``, no
    adaptive stage) beside the full scheme (``belief``), and the difference."""
    lines = [f"{'task':<9} {'budget':>6}  {ablation + ' (no adaptive stage)':<26}{full + ' (with it)':<26}"
             "adaptive stage adds"]
    tasks = list(next(iter(runs_by_budget.values())))
    for name in tasks:
        for budget, runs in runs_by_budget.items():
            a, b = runs[name][ablation].errors, runs[name][full].errors
            added = 100 * (share_within(b, mm) - share_within(a, mm))
            lines.append(f"{name:<9} {budget:>6}  {share_text(a, mm):<26}{share_text(b, mm):<26}{added:+.1f} points")
    return "\n".join(lines)


def format_evaluations(table: Mapping[str, Mapping[str, Threshold]]) -> str:
    """task -> :func:`evaluations_needed` as text, one line per method and one column per
    task: the evaluations per axis [bootstrap 95% interval]; "> N" where the grid's
    largest budget N is not enough."""
    lines = [f"{'method':<15}" + "".join(f"{name:<25}" for name in table).rstrip()]
    for m in EVALUATION_METHODS:
        lines.append(f"{m:<15}" + "".join(f"{needed[m].text():<25}" for needed in table.values()).rstrip())
    return "\n".join(lines)
