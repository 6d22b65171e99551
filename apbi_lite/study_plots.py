"""Figures and printed tables of the sample-count study (notebooks 04-05, the CLI's plot).

matplotlib is imported only when a figure is drawn. Everything is seeded: a figure or
table for a given study, seed and reading is always the same.
"""

from __future__ import annotations

import io
from typing import Sequence

import numpy as np

from .algorithm import combine, observer_values
from .errors import InputError
from .readings import DEFAULT, Reading
from .references import axis_objectives, closed_form, sample_density
from .sampling import uniform_samples
from .study_engine import PAPER_TABLE2, Study
from .survey import PAPER_OPTIMUM, SHOWN_DENSITIES, crossing_density, whole_mm_optimum
from .task import Task, paper_task


def convergence_figure(result: Study):
    """Error against the continuous optimum as the sample count grows: median and a
    5-95% band over seeds, the drift of the objective's own optimum, and the share of
    seeds within 1 mm and 2 mm on every axis."""
    import matplotlib.pyplot as plt

    n = np.array([r.samples for r in result.rows])
    dist = np.array([r.distance for r in result.rows])
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    left.fill_between(n, np.percentile(dist, 5, axis=1), np.percentile(dist, 95, axis=1), alpha=0.25,
                      label="5-95% of seeds")
    left.plot(n, np.median(dist, axis=1), "o-", label="median over seeds")
    left.plot(n, [r.drift_mm for r in result.rows], "k--", label="objective's own optimum (drift)")
    count_label = "evaluations per axis (budget)" if result.method == "adaptive" else "number of samples n"
    left.set(xlabel=count_label, ylabel="distance to the continuous optimum (mm)",
             title=f"APBI pick error, {len(result.seeds)} seeds", xscale="log")
    left.legend()
    for mm, style in ((1, "o-"), (2, "s-")):
        right.plot(n, [100 * r.within(mm) for r in result.rows], style, label=f"every axis within {mm} mm")
    right.set(xlabel=count_label, ylabel="share of seeds (%)", ylim=(0, 100), xscale="log",
              title="How often the pick is close")
    right.legend()
    for ax in (left, right):
        _sample_ticks(ax, n)
    return fig


def _sample_ticks(ax, n: np.ndarray) -> None:
    """Label a log sample-count axis at a few of the counts, without minor labels."""
    from matplotlib.ticker import NullLocator

    shown = [v for v in n if v in (20, 54, 150, 300, 1000, 3000)] or list(n)
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xticks(shown, [str(v) for v in shown])


def png_bytes(fig) -> bytes:
    """The figure as PNG bytes (so that it can be written atomically)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return buf.getvalue()


# --- Notebook 04: the objective moves with the sample density -------------------------


def density_figure(task: Task | None = None, reading: Reading = DEFAULT, axis: str = "y"):
    """Left: the continuous optimum of ``axis`` against the sample density (summed backup,
    section 4.3's Algorithm 4), with the rounding flip at k + 0.5 and Table 2's counts.
    Right: that axis's objective at 1 sample per mm (the paper's 1 mm grid) and in the
    dense limit, each scaled to its maximum, with the whole millimetres marked."""
    import matplotlib.pyplot as plt

    task = task or paper_task()
    i = task.axes.index(axis)
    per_mm = float(sample_density(task, 1, reading)[0])
    rho = np.logspace(-1.5, 3.5, 80)
    optimum = np.array([closed_form(task, reading, r)[i] for r in rho])
    limit = closed_form(task, reading)[i]
    flip = np.floor(limit) + 0.5
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    left.semilogx(rho, optimum, label="optimum of the objective at that density")
    left.axhline(limit, color="k", ls="--", lw=1, label=f"dense limit {limit:.3f} mm")
    left.axhline(flip, color="tab:red", ls=":", lw=1.5, label=f"{flip:g} mm: rounds up above, down below")
    shown = np.array(SHOWN_DENSITIES)
    left.plot(shown, [closed_form(task, reading, r)[i] for r in shown], "o", color="tab:blue")
    for r in shown:
        left.annotate(f"{r / per_mm:.0f}", (r, closed_form(task, reading, r)[i]), textcoords="offset points",
                      xytext=(0, -14), ha="center", fontsize=8)
    try:
        cross = crossing_density(task, axis, flip, reading)
        left.axvline(cross, color="tab:red", lw=0.8, alpha=0.6)
        left.annotate(f"{cross:.1f}/mm\n({cross / per_mm:.0f} samples)", (cross, flip), textcoords="offset points",
                      xytext=(-8, 10), ha="right", fontsize=8, color="tab:red")
    except InputError:  # the optimum never crosses the flip under this reading: nothing to mark
        pass
    left.set(xlabel="sample density (samples per mm; labels: samples on 0..150 mm)", ylabel=f"{axis} optimum (mm)",
             title=f"{axis} moves with the sample density (summed backup)")
    left.legend(fontsize=8, loc="lower right")

    u = np.linspace(limit - 3.5, limit + 3.5, 701)
    whole = np.arange(np.ceil(u[0]), np.floor(u[-1]) + 1)
    for density, label, style in ((1.0, "1 sample per mm (the 1 mm grid)", "-"), (None, "dense limit", "--")):
        mixtures = axis_objectives(task, reading, density)[i]
        curve = np.max([m(u) for m in mixtures], axis=0)
        at_mm = np.max([m(whole) for m in mixtures], axis=0)
        best = whole[np.argmax(at_mm)]
        line, = right.plot(u, curve / curve.max(), style, label=f"{label}: best whole mm {best:.0f}")
        right.plot(whole, at_mm / curve.max(), "o", color=line.get_color(), ms=4)
    right.axvline(flip, color="tab:red", ls=":", lw=1.5)
    right.set(xlabel=f"{axis} (mm)", ylabel="objective / its maximum", title=f"The {axis} objective near its peak",
              ylim=(0, 1.08))
    right.legend(fontsize=8, loc="lower center")
    return fig


# --- Notebook 05: Table 2 for one seed and over many ---------------------------------


def _paper_rows(result: Study) -> list[int]:
    missing = [r.samples for r in result.rows if r.samples not in PAPER_TABLE2]
    if missing:
        raise ValueError(f"Table 2 has no row for {missing[0]} samples")
    return [r.samples for r in result.rows]


def matching_rows(result: Study) -> np.ndarray:
    """Per seed, how many of Table 2's rows its picks match exactly (all three axes)."""
    counts = _paper_rows(result)
    picks = np.stack([r.picks for r in result.rows], axis=1)  # (seeds, rows, axes)
    paper = np.array([PAPER_TABLE2[n] for n in counts], dtype=float)
    return np.all(picks == paper, axis=2).sum(axis=1)


def best_matching_seed(result: Study) -> tuple[int, int]:
    """The seed (its value, not its index) whose picks match most of Table 2's rows, and
    how many; the first such seed if several match as many."""
    matches = matching_rows(result)
    i = int(np.argmax(matches))
    return int(result.seeds[i]), int(matches[i])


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
        pick, paper = row.picks[i], np.array(PAPER_TABLE2[n], dtype=float)
        lines.append(f"{n:>7}  " + "".join(f"{v:>5.0f}" for v in pick) + "    "
                     + "".join(f"{v:>5.0f}" for v in paper) + f"  {'yes' if np.array_equal(pick, paper) else ''}")
    return "\n".join(lines)


def key_figures(result: Study, counts: Sequence[int] = (54, 300), settle_mm: float = 2.0) -> str:
    """The study's headline numbers at a few counts: error against the continuous optimum
    over seeds, shares within 1 and 2 mm, the paper's sense of settled (within
    ``settle_mm`` of the seed's own pick at the largest count), and the share of seeds
    whose pick is exactly Table 2's row."""
    last = result.rows[-1].samples
    lines = [f"{len(result.seeds)} seeds; optimum (closed form) "
             + ", ".join(f"{a} {v:.3f}" for a, v in zip(result.task.axes, result.optimum)) + " mm",
             f"{'samples':>7} {'median':>7} {'p95':>6} {'<=1 mm':>7} {'<=2 mm':>7} "
             f"{f'settled vs {last}':>15} {'= Table 2':>10}"]
    for n in counts:
        row = result.row(n)
        exact = np.mean(np.all(row.picks == np.array(PAPER_TABLE2[n], dtype=float), axis=1)) if n in PAPER_TABLE2 else np.nan
        lines.append(f"{n:>7} {row.median_error_mm:>7.2f} {row.p95_error_mm:>6.2f} {row.within(1):>7.1%} "
                     f"{row.within(2):>7.1%} {result.settled_share(n, settle_mm):>15.1%} {exact:>10.1%}")
    return "\n".join(lines)


def drift_table(result: Study) -> str:
    """Per sample count, the objective's own optimum (the study's ``target``), its best
    whole mm (where 1 mm-rounded samples aim) and its distance from the dense limit."""
    task, reading, axes = result.task, result.reading, result.task.axes
    lines = [f"{'samples':>7} {'per mm':>7}  " + "".join(f"{a:>8}" for a in axes) + "  "
             + "".join(f"{a:>4}" for a in axes) + f"  {'drift (mm)':>10}"]
    for row in result.rows:
        rho = sample_density(task, row.samples, reading)
        whole, _ = whole_mm_optimum(task, reading, rho)
        lines.append(f"{row.samples:>7} {rho[0]:>7.2f}  " + "".join(f"{v:>8.3f}" for v in row.target) + "  "
                     + "".join(f"{v:>4.0f}" for v in whole) + f"  {row.drift_mm:>10.3f}")
    lines.append(f"{'limit':>7} {'inf':>7}  " + "".join(f"{v:>8.3f}" for v in result.optimum) + "  "
                 + "".join(f"{v:>4.0f}" for v in whole_mm_optimum(task, reading)[0]) + f"  {0.0:>10.3f}")
    return "\n".join(lines)


def picks_figure(result: Study):
    """Per axis: the median pick over seeds with a 5-95% band, the objective's own
    optimum at each count (it drifts with n under the summed backup), the dense limit
    (closed form), and Table 2's published picks."""
    import matplotlib.pyplot as plt

    n = np.array([r.samples for r in result.rows])
    picks = np.stack([r.picks for r in result.rows])  # (counts, seeds, axes)
    targets = np.array([r.target for r in result.rows])
    fig, panels = plt.subplots(1, len(result.task.axes), figsize=(11, 3.8), constrained_layout=True)
    paper_n = [v for v in n if v in PAPER_TABLE2]
    for a, (ax, name) in enumerate(zip(np.atleast_1d(panels), result.task.axes)):
        ax.fill_between(n, np.percentile(picks[:, :, a], 5, axis=1), np.percentile(picks[:, :, a], 95, axis=1),
                        alpha=0.25, label="5-95% of seeds")
        ax.plot(n, np.median(picks[:, :, a], axis=1), "o-", ms=3, label="median pick")
        ax.plot(n, targets[:, a], "k-", lw=1, label="objective's own optimum")
        ax.axhline(result.optimum[a], color="k", ls="--", lw=1, label=f"dense limit {result.optimum[a]:.2f}")
        ax.plot(paper_n, [PAPER_TABLE2[v][a] for v in paper_n], "rx", label="Table 2 (paper)")
        ax.set(xscale="log", xlabel="number of samples n", ylabel=f"{name} pick (mm)", title=f"{name}",
               ylim=(result.optimum[a] - 6, result.optimum[a] + 6))
        _sample_ticks(ax, n)
    np.atleast_1d(panels)[0].legend(fontsize=7, loc="lower right")
    fig.suptitle(f"Where the picks go as n grows ({len(result.seeds)} seeds)")
    return fig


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


def samples_figure(task: Task | None = None, n: int = 54, seed: int = 0, reading: Reading = DEFAULT,
                   window: tuple[float, float] = (30.0, 50.0)):
    """One seed's n samples on each axis, the value curve APBI maximises through them,
    its pick, the dense limit (closed form) and the paper's optimum, zoomed to ``window``."""
    import matplotlib.pyplot as plt

    from .algorithm import apbi

    task = task or paper_task()
    samples = uniform_samples(task, n, seed, reading)
    picks = apbi(task, samples, reading)
    grid = np.linspace(window[0], window[1], 1201)
    curves = value_curves(task, samples, reading, [grid] * len(task.axes))
    optimum = closed_form(task, reading)
    fig, panels = plt.subplots(1, len(task.axes), figsize=(11, 4), constrained_layout=True)
    for a, (ax, name) in enumerate(zip(np.atleast_1d(panels), task.axes)):
        u, v = samples[a], picks.values[a]
        seen = (u >= window[0]) & (u <= window[1])
        ax.plot(grid, curves[a], color="0.6", lw=1, label="V(u) through the samples")
        ax.plot(u[seen], v[seen], "o", ms=4, label="samples")
        ax.plot(picks.policy[a], v[picks.index[a]], "*", ms=14, color="tab:orange", label="APBI's pick")
        ax.axvline(optimum[a], color="k", ls="--", lw=1, label="dense limit (closed form)")
        ax.axvline(PAPER_OPTIMUM[a], color="tab:red", ls=":", lw=1.5, label="paper's optimum (37, 43, 40)")
        ax.set(xlim=window, xlabel=f"{name} (mm)", ylabel="V (Algorithm 2)",
               title=f"{name}: pick {picks.policy[a]:g} mm\n{seen.sum()} of {n} samples in view", ylim=(0, None))
    fig.legend(*np.atleast_1d(panels)[0].get_legend_handles_labels(), loc="outside lower center", ncol=5, fontsize=8)
    fig.suptitle(f"APBI on {n} samples, seed {seed}: pick " + ", ".join(f"{p:g}" for p in picks.policy) + " mm")
    return fig


def sample_explorer(task: Task | None = None, reading: Reading = DEFAULT, n: int = 54, seed: int = 0,
                    max_samples: int = 600, max_seed: int = 999):
    """Sliders for the sample count and the seed above :func:`samples_figure`."""
    import matplotlib.pyplot as plt

    from .widgets import explorer, int_slider

    def draw(n: int, seed: int) -> None:
        samples_figure(task, n, seed, reading)
        plt.show()

    return explorer(draw, n=int_slider("samples n", n, 1, max_samples), seed=int_slider("seed", seed, 0, max_seed))


def near_sample_share(task: Task | None = None, n: int = 54, mm: float = 1.0, seeds: int = 1000,
                      reading: Reading = DEFAULT, axis: str = "y") -> float:
    """The share of seeds whose first n samples put at least one within ``mm`` of the
    dense limit on ``axis``: a sample near the optimum exists, whether or not it is picked."""
    task = task or paper_task()
    a = task.axes.index(axis)
    u = uniform_samples(task, n, np.arange(seeds), reading)[a]
    return float(np.mean(np.any(np.abs(u - closed_form(task, reading)[a]) <= mm + 1e-9, axis=1)))


def unchanged_share(result: Study, counts: Sequence[int] = (54, 60, 80, 100)) -> float:
    """The share of seeds whose pick is the same at every one of ``counts``: Table 2's
    own sign of convergence, an output that holds still (the paper's (39, 41, 40) from
    54 to 100 samples), whatever that output is."""
    first = result.row(counts[0]).picks
    return float(np.mean(np.all([np.all(result.row(n).picks == first, axis=1) for n in counts[1:]], axis=0)))


def top_picks(result: Study, n: int, k: int = 3) -> str:
    """The ``k`` most common picks at n samples with their shares of seeds, then, per
    axis, the share of seeds on each of its two most common values."""
    picks = result.row(n).picks
    values, counts = np.unique(picks, axis=0, return_counts=True)
    order = np.argsort(-counts, kind="stable")[:k]
    share = lambda c: f"{c / len(picks):.1%}"  # noqa: E731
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
    lines = [f"{'samples':>7} {'p5':>6} {'median':>7} {'p95':>6} {'max':>6} {'<=1 mm':>7} {'<=2 mm':>7}   median pick "
             + " ".join(f"{a:>3}" for a in axes)]
    for row in result.rows if counts is None else [result.row(n) for n in counts]:
        d = row.distance
        lines.append(f"{row.samples:>7} {np.percentile(d, 5):>6.2f} {np.median(d):>7.2f} {np.percentile(d, 95):>6.2f} "
                     f"{d.max():>6.2f} {row.within(1):>7.1%} {row.within(2):>7.1%}   {'':>11} "
                     + " ".join(f"{v:>3g}" for v in np.median(row.picks, axis=0)))
    return "\n".join(lines)
