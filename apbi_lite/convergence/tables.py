"""Text tables for notebooks 04-05: the readings table and its sweeps
(:mod:`apbi_lite.convergence.survey`), and Table 2 against a study over seeds
(:mod:`apbi_lite.convergence.study`). Each takes computed results and only formats them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..exact import sample_density
from ..paper import REPORTED_OPTIMUM, TABLE2
from ..readings import DEFAULT, Reading
from ..results import Study, seeds_share
from .study import _paper_rows, quantile_interval, table2_share
from .survey import DensityRow, GammaRow, ReadingRow, flip_margin, round_half_up, whole_mm_optimum


def _cells(values, fmt: str, ties=None) -> str:
    """Fixed-width cells, each followed by ``~`` where ``ties`` marks a tie, else a space."""
    ties = np.zeros(len(values), dtype=bool) if ties is None else ties
    return "".join(f"{v:{fmt}}{'~' if t else ' '}" for v, t in zip(values, ties))


def format_readings_table(rows: Sequence[ReadingRow], axes: Sequence[str] = ("x", "y", "z"),
                          default: Reading = DEFAULT, samples: int = 300) -> str:
    """The rows as fixed-width text: ``*`` marks the default reading, ``~`` a tie (the
    value shown is the lower, or the first observer's). The margins from the rounding
    flip are left to :func:`format_reproducing`, for the readings where they matter."""
    k = len(axes)
    head = (f"  {'sigma':<16} {'obs':<4} {'backup':<6} {'round':<5} | {'continuous optimum':<{8 * k}}| "
            f"{'half up':<{4 * k}} {'=paper':<6}| "
            f"{'converges':<{4 * k}}| {'1 mm grid':<{4 * k}}| {samples} samples")
    sub = (f"  {'':<16} {'':<4} {'':<6} {'':<5} | " + "".join(f"{a:>7} " for a in axes) + "| "
           + "".join(f"{a:>3} " for a in axes) + f" {'':<6}| "
           + "".join(f"{a:>3} " for a in axes) + "| " + "".join(f"{a:>3} " for a in axes) + "| =paper")
    lines = [head, sub]
    for r in rows:
        rd = r.reading
        share = "" if r.share_at_n is None else f"{seeds_share(r.share_at_n, r.seeds):>17}"
        lines.append(
            f"{'*' if rd == default else ' '} {rd.sigma:<16} {rd.observations:<4} {rd.backup:<6} {rd.rounding:<5} | "
            + _cells(r.optimum, ">7.3f", r.optimum_tie) + "| " + _cells(r.half_up, ">3.0f", r.optimum_tie)
            + f" {'yes' if r.reproduces else 'no':<6}| "
            + _cells(r.converges_to, ">3.0f", r.tie) + "| " + _cells(r.grid_1mm, ">3.0f") + f"| {share}".rstrip())
    return "\n".join(lines)


def format_density_sweep(rows: Sequence[DensityRow], axes: Sequence[str] = ("x", "y", "z"), axis: str = "y") -> str:
    """The sweep as text, with the distance of ``axis`` from its rounding flip."""
    i = list(axes).index(axis)
    lines = [f"{'samples/mm':>10} {'~samples':>9}  " + "".join(f"{a:>8}" for a in axes)
             + f"  {axis + ' - flip':>9}  {'half up':<{5 * len(axes)}}  best whole mm"]
    for r in rows:
        rho = "limit" if r.density is None else f"{r.density:g}"
        n = "inf" if r.samples is None else f"{r.samples:.0f}"
        lines.append(f"{rho:>10} {n:>9}  " + "".join(f"{v:>8.3f}" for v in r.optimum)
                     + f"  {flip_margin(r.optimum[i]):>+9.3f}  "
                     + "".join(f"{v:>4.0f} " for v in round_half_up(r.optimum))
                     + "  " + "".join(f"{v:>4.0f} " for v in r.whole_mm).rstrip())
    return "\n".join(lines)


def format_gamma_sweep(rows: Sequence[GammaRow], axes: Sequence[str] = ("x", "y", "z")) -> str:
    cols = lambda v, fmt: "".join(f"{x:{fmt}}" for x in v)  # noqa: E731
    lines = [f"{'gamma':>5}  {'limit (dense samples)':<{8 * len(axes)}}  "
             f"{'1 sample per mm':<{8 * len(axes)}}  1 mm grid",
             f"{'':>5}  " + cols(axes, ">8") + "  " + cols(axes, ">8") + "  " + cols(axes, ">4")]
    for r in rows:
        lines.append(f"{r.gamma:>5.2f}  " + cols(r.limit, ">8.3f") + "  " + cols(r.at_1_per_mm, ">8.3f") + "  "
                     + cols(r.grid_1mm, ">4.0f"))
    return "\n".join(lines)


def format_horizon_orders(rows: Sequence[tuple[tuple[str, ...], np.ndarray]], axes: Sequence[str] = ("x", "y", "z"),
                          reported: Sequence[float] = REPORTED_OPTIMUM) -> str:
    """:func:`horizon_orders` as text, each row with its rounding and whether it is the paper's."""
    width = 5 * len(axes) - 1
    lines = [f"{'order':<{width}}" + "".join(f"{a:>8}" for a in axes) + "   half up      =paper"]
    for order, optimum in rows:
        half = round_half_up(optimum)
        lines.append(f"{' -> '.join(order):<{width}}" + "".join(f"{v:>8.3f}" for v in optimum) + "   "
                     + "".join(f"{v:>4.0f}" for v in half) + f"   {'yes' if np.array_equal(half, reported) else 'no'}")
    return "\n".join(lines)


def format_variations_table(rows: Sequence[ReadingRow], default: Reading = DEFAULT,
                            axes: Sequence[str] = ("x", "y", "z"), samples: int = 300) -> str:
    """Rows of readings that each change one option of ``default``: the option changed,
    then the columns of :func:`format_readings_table`."""
    k = len(axes)
    lines = [f"  {'changed from the default':<28}| {'continuous optimum':<{8 * k}}| {'half up':<{4 * k}} "
             f"{'=paper':<6}| {'converges':<{4 * k}}| {'1 mm grid':<{4 * k}}| {samples} samples =paper",
             f"  {'':<28}| " + "".join(f"{a:>7} " for a in axes) + "| " + "".join(f"{a:>3} " for a in axes)
             + f" {'':<6}| " + "".join(f"{a:>3} " for a in axes) + "| " + "".join(f"{a:>3} " for a in axes) + "|"]
    for r in rows:
        changed = [f"{name}={value}" for name, value in r.reading.to_dict().items() if getattr(default, name) != value]
        share = "" if r.share_at_n is None else seeds_share(r.share_at_n, r.seeds)
        lines.append(f"{'*' if r.reading == default else ' '} {', '.join(changed) or '(none)':<28}| "
                     + _cells(r.optimum, ">7.3f", r.optimum_tie) + "| " + _cells(r.half_up, ">3.0f", r.optimum_tie)
                     + f" {'yes' if r.reproduces else 'no':<6}| " + _cells(r.converges_to, ">3.0f", r.tie) + "| "
                     + _cells(r.grid_1mm, ">3.0f") + f"| {share}".rstrip())
    return "\n".join(lines)


def format_reproducing(rows: Sequence[ReadingRow], samples: int = 300) -> str:
    """The readings whose optimum rounds half up to the reported one, each with its
    margins on x and y and where its picks converge; then how many readings' 1 mm grid
    gives the reported y, and the largest share of seeds whose ``samples``-sample pick
    (as :func:`readings_table` ran it) is the reported optimum."""
    lines = [f"Readings whose optimum rounds half up to ({', '.join(f'{v:g}' for v in rows[0].reported)}):"]
    for r in rows:
        if r.reproduces:
            rd = r.reading
            lines.append(f"  {rd.sigma:<16} {rd.observations}/{rd.backup}/{rd.rounding:<4}  x {r.margin[0]:+.3f}  "
                         f"y {r.margin[1]:+.3f} mm from the flip;  converges to {r.converges_to.astype(int)}")
    y = rows[0].reported[1]
    lines.append(f"readings whose 1 mm grid gives y = {y:g}: {sum(r.grid_1mm[1] == y for r in rows)} of {len(rows)}")
    shared = [r for r in rows if r.share_at_n is not None]
    if shared:
        best = max(shared, key=lambda r: r.share_at_n or 0.0)
        lines.append(f"largest share of seeds whose {samples}-sample pick is "
                     f"({', '.join(f'{v:g}' for v in rows[0].reported)}): "
                     f"{seeds_share(best.share_at_n or 0.0, best.seeds)} of {best.seeds} seeds")
    return "\n".join(lines)


def table2_for_seed(result: Study, seed: int) -> str:
    """Table 2 in the paper's format (section 5.2): one seed's picks next to the paper's."""
    counts = _paper_rows(result)
    where = np.flatnonzero(result.seeds == seed)
    if where.size == 0:
        raise ValueError(f"seed {seed} is not in this study")
    i, axes = int(where[0]), result.task.axes
    lines = [f"{'# of':>7}  {f'Output, seed {seed} (mm)':<{5 * len(axes) + 2}}  {'Paper (mm)':<{5 * len(axes)}}  same",
             f"{'Samples':>7}  " + "".join(f"{a:>5}" for a in axes) + "    " + "".join(f"{a:>5}" for a in axes)]
    for row, n in zip(result.rows, counts):
        pick, paper = row.picks[i], np.array(TABLE2[n], dtype=float)
        lines.append(f"{n:>7}  " + "".join(f"{v:>5.0f}" for v in pick) + "    "
                     + "".join(f"{v:>5.0f}" for v in paper) + f"  {'yes' if np.array_equal(pick, paper) else ''}")
    return "\n".join(lines)


def key_figures(result: Study, counts: Sequence[int] = (54, 300), settle_mm: float = 2.0) -> str:
    """The study's headline numbers at a few counts: error against the continuous optimum
    over seeds, shares within 1 and 2 mm, the paper's sense of settled (within
    ``settle_mm`` of the seed's own pick at the largest count), and the share of seeds
    whose pick is exactly Table 2's row."""
    last = result.rows[-1].evaluations
    lines = [f"{len(result.seeds)} seeds; optimum (closed form) "
             + ", ".join(f"{a} {v:.3f}" for a, v in zip(result.task.axes, result.optimum)) + " mm",
             "shares with their 95% Wilson intervals (%)",
             f"{'samples':>7} {'median':>7} {'p95':>6} {'<=1 mm':>19} {'<=2 mm':>19} "
             f"{f'settled vs {last}':>19} {'= Table 2':>17}"]
    seeds = len(result.seeds)
    for n in counts:
        row = result.row(n)
        lines.append(f"{n:>7} {row.median_error_mm:>7.2f} {row.p95_error_mm:>6.2f} {row.within_text(1):>19} "
                     f"{row.within_text(2):>19} {seeds_share(result.settled_share(n, settle_mm), seeds):>19} "
                     f"{seeds_share(table2_share(result, n), seeds) if n in TABLE2 else '-':>17}")
    return "\n".join(lines)


def drift_table(result: Study) -> str:
    """Per sample count, the objective's own optimum (the study's ``target``), its best
    whole mm (where 1 mm-rounded samples aim) and its distance from the dense limit."""
    task, reading, axes = result.task, result.reading, result.task.axes
    lines = [f"{'samples':>7} {'per mm':>7}  " + "".join(f"{a:>8}" for a in axes) + "  "
             + "".join(f"{a:>4}" for a in axes) + f"  {'drift (mm)':>10}"]
    for row in result.rows:
        rho = sample_density(task, row.evaluations, reading)
        whole, _ = whole_mm_optimum(task, reading, rho)
        lines.append(f"{row.evaluations:>7} {rho[0]:>7.2f}  " + "".join(f"{v:>8.3f}" for v in row.target) + "  "
                     + "".join(f"{v:>4.0f}" for v in whole) + f"  {row.drift_mm:>10.3f}")
    lines.append(f"{'limit':>7} {'inf':>7}  " + "".join(f"{v:>8.3f}" for v in result.optimum) + "  "
                 + "".join(f"{v:>4.0f}" for v in whole_mm_optimum(task, reading)[0]) + f"  {0.0:>10.3f}")
    return "\n".join(lines)


def top_picks(result: Study, n: int, k: int = 3) -> str:
    """The ``k`` most common picks at n samples with their shares of seeds, then, per
    axis, the share of seeds on each of its two most common values."""
    picks = result.row(n).picks
    values, counts = np.unique(picks, axis=0, return_counts=True)
    order = np.argsort(-counts, kind="stable")[:k]
    share = lambda c: seeds_share(c / len(picks), len(picks))  # noqa: E731
    lines = [f"{n} samples, {len(picks)} seeds; most common picks: "
             + ", ".join("(" + ", ".join(f"{v:g}" for v in values[i]) + f") {share(counts[i])}" for i in order)]
    for a, name in enumerate(result.task.axes):
        v, c = np.unique(picks[:, a], return_counts=True)
        top = np.argsort(-c, kind="stable")[:2]
        lines.append(f"  {name}: " + ", ".join(f"{v[i]:g} mm {share(c[i])}" for i in top))
    return "\n".join(lines)


def spread_table(result: Study, counts: Sequence[int] | None = None) -> str:
    """Per count (default: every row), the distance to the continuous optimum over seeds
    (5th percentile, median, 95th percentile, largest), the shares within 1 and 2 mm on
    every axis, and the median pick per axis, all in mm."""
    axes = result.task.axes
    lines = [f"{'samples':>7} {'p5':>6} {'median':>7} {'p95':>6} {'max':>6} {'<=1 mm (95% CI)':>19} "
             f"{'<=2 mm (95% CI)':>19}   median pick " + " ".join(f"{a:>3}" for a in axes)]
    for row in result.rows if counts is None else [result.row(n) for n in counts]:
        d = row.distance
        lines.append(f"{row.evaluations:>7} {np.percentile(d, 5):>6.2f} {np.median(d):>7.2f} "
                     f"{np.percentile(d, 95):>6.2f} {d.max():>6.2f} {row.within_text(1):>19} "
                     f"{row.within_text(2):>19}   {'':>11} "
                     + " ".join(f"{v:>3g}" for v in np.median(row.picks, axis=0)))
    return "\n".join(lines)


def format_main_sweep(shifts: Sequence[float], optima: np.ndarray, source: str,
                      axes: Sequence[str] = ("x", "y", "z")) -> str:
    """:func:`survey.main_sensor_sweep` as a table: one row per shift of ``source``'s main sensor."""
    lines = [f"main {source} moved (mm)" + "".join(f"{a + ' (mm)':>10}" for a in axes)]
    lines += [f"{s:>+17.2f}" + "".join(f"{v:>10.3f}" for v in row) for s, row in zip(shifts, optima)]
    return "\n".join(lines)


def quantile_text(values: np.ndarray, q: float, digits: int = 2) -> str:
    """The ``q`` quantile of ``values`` with its 95% distribution-free interval: '2.86 [2.77, 2.95]'."""
    lo, hi = quantile_interval(values, q)
    return f"{np.quantile(values, q):.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def error_quantiles(result: Study, counts: Sequence[int]) -> str:
    """Per count, the error's median and 95th percentile over seeds (mm), each with its
    95% interval (order statistics, :func:`study.quantile_interval`)."""
    lines = [f"error over {len(result.seeds)} seeds (mm), with 95% intervals",
             f"{'samples':>7} {'median':>20} {'95th percentile':>22}"]
    for n in counts:
        d = result.row(n).distance
        lines.append(f"{n:>7} {quantile_text(d, 0.5):>20} {quantile_text(d, 0.95):>22}")
    return "\n".join(lines)


def noise_free_table(result: Study, noise_free: dict[int, np.ndarray]) -> str:
    """The study's median error beside the same with a noise-free backup
    (:func:`study.noise_free_errors`), per count, with 95% intervals."""
    lines = [f"median error over {len(result.seeds)} seeds (mm), with 95% intervals",
             f"{'samples':>7} {'APBI':>20} {'noise-free backup':>22}"]
    for n, errors in noise_free.items():
        lines.append(f"{n:>7} {quantile_text(result.row(n).distance, 0.5):>20} {quantile_text(errors, 0.5):>22}")
    return "\n".join(lines)
