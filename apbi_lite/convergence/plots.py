"""Figures of notebooks 04-05 and of ``apbi-lite study --plot`` (matplotlib, imported
only when a figure is drawn). Each takes computed results (a
:class:`~apbi_lite.results.Study`, a :class:`~apbi_lite.convergence.survey.DensityCurve`,
a :class:`~apbi_lite.convergence.study.SampleRun`) and draws them.
"""

from __future__ import annotations

import io

import numpy as np

from ..paper import REPORTED_OPTIMUM, TABLE2
from ..readings import DEFAULT, Reading
from ..results import Study
from ..task import Task
from ..widgets import explorer, int_slider
from .study import SampleRun, sample_run
from .survey import DensityCurve


def convergence_figure(result: Study):
    """Error against the continuous optimum as the sample count grows: median and a
    5-95% band over seeds, the drift of the objective's own optimum, and the share of
    seeds within 1 mm and 2 mm on every axis."""
    import matplotlib.pyplot as plt

    n = np.array([r.evaluations for r in result.rows])
    dist = np.array([r.distance for r in result.rows])
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    left.fill_between(n, np.percentile(dist, 5, axis=1), np.percentile(dist, 95, axis=1), alpha=0.25,
                      label="5-95% of seeds")
    left.plot(n, np.median(dist, axis=1), "o-", label="median over seeds")
    left.plot(n, [r.drift_mm for r in result.rows], "k--", label="objective's own optimum (drift)")
    count_label = "evaluations per axis (budget)" if result.method == "adaptive" else "number of samples n"
    left.set(xlabel=count_label, ylabel="distance to the continuous optimum (mm)",
             title=f"APBI pick error, {len(result.seeds)} seeds", xscale="log")
    left.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.18), frameon=False)  # off the data
    for mm, style in ((1, "o-"), (2, "s-")):
        right.plot(n, [100 * r.within(mm) for r in result.rows], style, label=f"every axis within {mm} mm")
    right.set(xlabel=count_label, ylabel="share of seeds (%)", ylim=(0, 100), xscale="log",
              title="How often the pick is close")
    right.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.18), frameon=False)
    for ax in (left, right):
        _sample_ticks(ax, n)
    return fig


def error_slopes_figure(result: Study, anchor: int | None = None):
    """The median and 95th-percentile error and the drift against n on log-log axes, with
    reference slopes 1/n and 1/sqrt(n) drawn through the median at ``anchor`` (default:
    the smallest count): a power law is a straight line, its slope the exponent."""
    import matplotlib.pyplot as plt

    n = np.array([r.evaluations for r in result.rows], dtype=float)
    dist = np.array([r.distance for r in result.rows])
    median = np.median(dist, axis=1)
    i = 0 if anchor is None else int(np.flatnonzero(n == anchor)[0])
    fig, ax = plt.subplots(figsize=(9, 4.4), constrained_layout=True)
    ax.loglog(n, median, "o-", label="median error over seeds")
    ax.loglog(n, np.percentile(dist, 95, axis=1), "s-", alpha=0.7, label="95th percentile")
    ax.loglog(n, [max(r.drift_mm, 1e-3) for r in result.rows], "k^--", label="drift of the objective's own optimum")
    ax.loglog(n, median[i] * n[i] / n, color="tab:red", ls=":", lw=1.5, label="slope 1/n")
    ax.loglog(n, median[i] * np.sqrt(n[i] / n), color="tab:green", ls=":", lw=1.5, label="slope 1/sqrt(n)")
    count_label = "evaluations per axis (budget)" if result.method == "adaptive" else "number of samples n"
    ax.set(xlabel=count_label, ylabel="distance to the continuous optimum (mm)",
           title=f"APBI pick error against n, {len(result.seeds)} seeds (log-log)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    _sample_ticks(ax, n.astype(int))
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


def density_figure(curve: DensityCurve):
    """Left: the continuous optimum of one axis against the sample density (summed
    backup, Algorithm 4), with the rounding flip at k + 0.5 and a few densities labelled
    by their sample counts. Right: that axis's objective at 1 sample per mm (the paper's
    1 mm grid) and in the dense limit, each scaled to its maximum, whole mm marked."""
    import matplotlib.pyplot as plt

    axis = curve.axis
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    left.semilogx(curve.densities, curve.optimum, label="optimum of the objective at that density")
    left.axhline(curve.limit, color="k", ls="--", lw=1, label=f"dense limit {curve.limit:.3f} mm")
    left.axhline(curve.flip, color="tab:red", ls=":", lw=1.5, label=f"{curve.flip:g} mm: rounds up above, down below")
    left.plot(curve.shown, curve.shown_optimum, "o", color="tab:blue")
    for r, y in zip(curve.shown, curve.shown_optimum):
        left.annotate(f"{r / curve.per_mm:.0f}", (r, y), textcoords="offset points", xytext=(0, -14), ha="center",
                      fontsize=8)
    if curve.crossing is not None:
        left.axvline(curve.crossing, color="tab:red", lw=0.8, alpha=0.6)
        left.annotate(f"{curve.crossing:.1f}/mm\n({curve.crossing / curve.per_mm:.0f} samples)",
                      (curve.crossing, curve.flip), textcoords="offset points", xytext=(-8, 10), ha="right",
                      fontsize=8, color="tab:red")
    left.set(xlabel="sample density (samples per mm; labels: samples on 0..150 mm)", ylabel=f"{axis} optimum (mm)",
             title=f"{axis} moves with the sample density (summed backup)")
    left.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)  # off the data

    for profile, style in zip(curve.profiles, ("-", "--")):
        line, = right.plot(profile.u, profile.value, style,
                           label=f"{profile.label}: best whole mm {profile.best_whole:.0f}")
        right.plot(profile.whole, profile.at_whole, "o", color=line.get_color(), ms=4)
    right.axvline(curve.flip, color="tab:red", ls=":", lw=1.5)
    right.set(xlabel=f"{axis} (mm)", ylabel="objective / its maximum", title=f"The {axis} objective near its peak",
              ylim=(0, 1.08))
    right.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)
    return fig


def picks_figure(result: Study):
    """Per axis: the median pick over seeds with a 5-95% band, the objective's own
    optimum at each count (it drifts with n under the summed backup), the dense limit
    (closed form), and Table 2's published picks."""
    import matplotlib.pyplot as plt

    n = np.array([r.evaluations for r in result.rows])
    picks = np.stack([r.picks for r in result.rows])  # (counts, seeds, axes)
    targets = np.array([r.target for r in result.rows])
    fig, panels = plt.subplots(1, len(result.task.axes), figsize=(11, 3.8), constrained_layout=True)
    paper_n = [v for v in n if v in TABLE2]
    for a, (ax, name) in enumerate(zip(np.atleast_1d(panels), result.task.axes)):
        ax.fill_between(n, np.percentile(picks[:, :, a], 5, axis=1), np.percentile(picks[:, :, a], 95, axis=1),
                        alpha=0.25, label="5-95% of seeds")
        ax.plot(n, np.median(picks[:, :, a], axis=1), "o-", ms=3, label="median pick")
        ax.plot(n, targets[:, a], "k-", lw=1, label="objective's own optimum")
        ax.axhline(result.optimum[a], color="k", ls="--", lw=1, label="dense limit (closed form)")
        paper = [TABLE2[v][a] for v in paper_n]
        ax.plot(paper_n, paper, "rx", label="Table 2 (paper)")
        ax.set(xscale="log", xlabel="number of samples n", ylabel=f"{name} pick (mm)",
               title=f"{name} (dense limit {result.optimum[a]:.2f} mm)",  # the paper's points stay inside:
               ylim=(min([result.optimum[a] - 6, *(p - 1 for p in paper)]),
                     max([result.optimum[a] + 6, *(p + 1 for p in paper)])))
        _sample_ticks(ax, n)
    fig.legend(*np.atleast_1d(panels)[0].get_legend_handles_labels(), loc="outside lower center", ncol=5,
               fontsize=8, frameon=False)  # below the panels, off the data
    fig.suptitle(f"Where the picks go as n grows ({len(result.seeds)} seeds)")
    return fig


def samples_figure(run: SampleRun):
    """One seed's n samples on each axis, the value curve APBI maximises through them,
    its pick, the dense limit (closed form) and the paper's optimum, zoomed to the run's
    window."""
    import matplotlib.pyplot as plt

    task, picks, window = run.task, run.picks, (float(run.grid[0]), float(run.grid[-1]))
    fig, panels = plt.subplots(1, len(task.axes), figsize=(11, 4), constrained_layout=True)
    for a, (ax, name) in enumerate(zip(np.atleast_1d(panels), task.axes)):
        u, v = run.samples[a], picks.values[a]
        seen = (u >= window[0]) & (u <= window[1])
        ax.plot(run.grid, run.curves[a], color="0.6", lw=1, label="V(u) through the samples")
        ax.plot(u[seen], v[seen], "o", ms=4, label="samples")
        ax.plot(picks.policy[a], v[picks.index[a]], "*", ms=14, color="tab:orange", label="APBI's pick")
        ax.axvline(run.optimum[a], color="k", ls="--", lw=1, label="dense limit (closed form)")
        ax.axvline(REPORTED_OPTIMUM[a], color="tab:red", ls=":", lw=1.5, label="paper's optimum (37, 43, 40)")
        ax.set(xlim=window, xlabel=f"{name} (mm)", ylabel="V (Algorithm 2)",
               title=f"{name}: pick {picks.policy[a]:g} mm\n{seen.sum()} of {run.n} samples in view", ylim=(0, None))
    fig.legend(*np.atleast_1d(panels)[0].get_legend_handles_labels(), loc="outside lower center", ncol=5, fontsize=8)
    fig.suptitle(f"APBI on {run.n} samples, seed {run.seed}: pick " + ", ".join(f"{p:g}" for p in picks.policy) + " mm")
    return fig


def sample_explorer(task: Task | None = None, reading: Reading = DEFAULT, n: int = 54, seed: int = 0,
                    max_samples: int = 600, max_seed: int = 999):
    """Sliders for the sample count and the seed above :func:`samples_figure`."""
    import matplotlib.pyplot as plt

    def draw(n: int, seed: int) -> None:
        samples_figure(sample_run(task, n, seed, reading))
        plt.show()

    return explorer(draw, n=int_slider("samples n", n, 1, max_samples), seed=int_slider("seed", seed, 0, max_seed))
