"""Text tables of notebook 06: the comparison at fixed budgets, the schemes on every
task, and the evaluations each method needs (:mod:`apbi_lite.adaptive.comparison`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ..results import Study, share_within
from .comparison import EVALUATION_METHODS
from .runs import Run


def format_compare(studies: Mapping[str, Study], budgets: Sequence[int] = (10, 20, 30, 50, 100),
                   title: str = "Table 1") -> str:
    """:func:`compare`'s studies as text: per method and listed budget, the median and
    95th percentile of the distance to the optimum (mm) and the shares of seeds within 1
    and 2 mm on every axis."""
    seeds = len(next(iter(studies.values())).seeds)
    lines = [f"{title}, {seeds} seeds: distance to the optimum (mm) and share of seeds within 1 / 2 mm on every axis",
             f"{'method':<8} {'budget':>6} {'median':>8} {'p95':>8} {'1 mm':>7} {'2 mm':>7}"]
    for name, result in studies.items():
        for row in result.rows:
            if row.evaluations in budgets:
                lines.append(f"{name:<8} {row.evaluations:>6} {row.median_error_mm:>8.3f} {row.p95_error_mm:>8.3f} "
                             f"{row.within(1):>7.1%} {row.within(2):>7.1%}")
    return "\n".join(lines)


def format_runs_at(runs: Mapping[str, Mapping[str, Run]], mm: float = 1.0) -> str:
    """:func:`runs_at` as text: per task and scheme, the share of seeds within ``mm`` on
    every axis and, in brackets, per axis (%)."""
    schemes = list(next(iter(runs.values())))
    lines = [f"{'task':<9}" + "".join(f"{s:>24}" for s in schemes)]
    for name, by_scheme in runs.items():
        cells = []
        for result in by_scheme.values():
            per_axis = "/".join(f"{100 * v:.0f}" for v in share_within(result.errors, mm, per_axis=True))
            cells.append(f"{share_within(result.errors, mm):.1%} ({per_axis})")
        lines.append(f"{name:<9}" + "".join(f"{c:>24}" for c in cells))
    return "\n".join(lines)


def format_evaluations(table: Mapping[str, Mapping[str, int | None]]) -> str:
    """task -> :func:`evaluations_needed` as text; "> N" where a method never holds up to N."""
    lines = [f"{'task':<9}" + "".join(f"{m:>16}" for m in EVALUATION_METHODS)]
    for name, needed in table.items():
        lines.append(f"{name:<9}" + "".join(f"{needed[m] if needed[m] is not None else f'> {largest}':>16}"
                                            for m, largest in EVALUATION_METHODS.items()))
    return "\n".join(lines)
