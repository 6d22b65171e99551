"""Figures and the explorer of notebooks 02-03: one axis's belief, reward and value
curves (Definitions 4-6) and the three-step policy tree of Fig. 3. Each figure takes
what :mod:`apbi_lite.walkthrough.curves` or :func:`apbi_lite.algorithm.apbi` computed
and draws it; matplotlib and ipywidgets are imported when a figure or an explorer is made.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .. import widgets
from ..algorithm import Picks, apbi
from ..errors import InputError
from ..literal import LiteralTrace, apbi_literal
from ..readings import DEFAULT, OPTIONS, Reading
from ..sampling import uniform_samples
from ..task import Task, paper_task
from .curves import AxisCurves, axis_curves, axis_index, sensor_window, with_axis_sensors

#: One colour per observer, the same in every figure.
OBSERVER_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown")


def plot_belief_reward_value(task: Task, c: AxisCurves, reading: Reading = DEFAULT,
                             window: tuple[float, float] | None = None, dpi: float | None = None):
    """Two panels over one axis (``c``: :func:`~apbi_lite.walkthrough.curves.axis_curves`
    of ``task`` under ``reading``): above, the reward R (main sensor) and each observer's
    belief b_o, with the sensor intervals as bars; below, V_o per observer, their
    combination V with its argmax marked, and the reward term alone (gamma = 0). The
    artists are made here and set by :func:`update_belief_reward_value`."""
    import matplotlib.pyplot as plt

    observers = len(task.observers)
    colours = [OBSERVER_COLOURS[o % len(OBSERVER_COLOURS)] for o in range(observers)]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(13, 7), sharex=True, constrained_layout=True, dpi=dpi)
    top.plot([], [], color="black", lw=2.5, label="reward $R(u)$: main sensor")
    for o in range(observers):
        top.plot([], [], color=colours[o], lw=1.6, label=f"belief $b_{o + 1}(u) = Z_{o + 1}(u)$: observer {o + 1}")
    for colour in ["black", *colours]:  # the sensor intervals, as bars under the curves
        top.plot([], [], color=colour, lw=4, solid_capstyle="butt")
    top.set(ylabel="density (1/mm)")
    top.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1))
    for o in range(observers):
        bottom.plot([], [], color=colours[o], lw=1, alpha=0.8, label=" ")
    bottom.plot([], [], color="black", lw=2.5, label=" ")
    bottom.plot([], [], color="0.5", lw=1.5, ls="--", label="reward term alone ($\\gamma$ = 0)")
    bottom.plot([], [], "o", mfc="white", color="0.4", zorder=3, label=" ")
    bottom.axvline(0, color="tab:red", lw=1.2)
    bottom.plot([], [], "o", color="tab:red", zorder=3)
    bottom.annotate("", (0, 0), textcoords="offset points", xytext=(6, -14), color="tab:red")
    bottom.set(xlabel=f"{c.axis} (mm)", ylabel="value V")
    bottom.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1))
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    update_belief_reward_value(fig, task, c, reading, window)
    return fig


def update_belief_reward_value(fig, task: Task, c: AxisCurves, reading: Reading = DEFAULT,
                               window: tuple[float, float] | None = None) -> list:
    """Set a :func:`plot_belief_reward_value` figure (same axis and observers) to ``c``;
    returns the artists that change: every curve, bar, mark, title and legend, and the
    value axes (their limits follow the curves)."""
    axis, n = c.axis, c.n
    a = task.axes.index(axis)
    window = window or sensor_window(task, axis)
    top, bottom = fig.axes
    observers = len(c.beliefs)
    reward, beliefs, bars = top.lines[0], top.lines[1:1 + observers], top.lines[1 + observers:]
    reward.set_data(c.u, c.reward)
    for line, b in zip(beliefs, c.beliefs):
        line.set_data(c.u, b)
    peak = max(c.reward.max(), c.beliefs.max())
    intervals = [task.main[axis]] + [obs[axis] for obs in task.observers]
    for k, (bar, (lo, hi)) in enumerate(zip(bars, intervals)):
        bar.set_data([lo, hi], [-0.04 * peak * (k + 1)] * 2)
    top.set(ylim=(-0.05 * peak * (len(intervals) + 1), 1.1 * peak),
            title=f"{axis}: sensor intervals (bars) become Gaussians, "
                  f"{reading.sigma} rule: sd = width / {reading.sigma_divisor:.3g}")

    per_observer = bottom.lines[:observers]
    total, no_backup, hollow, rule, dot = bottom.lines[observers:observers + 5]
    labels = bottom.get_legend().get_texts()
    for o, (line, v) in enumerate(zip(per_observer, c.values)):
        k = o + 1
        line.set_data(c.u, v)
        labels[o].set_text(f"$V_{k} = b_{k}(R + \\gamma\\alpha'_{k})$, $\\alpha'_{k}$ = {c.alpha_next[o]:.3g}")
    how = "sum over observers (Def. 6)" if reading.observations == "sum" else "best observer (Alg. 1-2)"
    total.set_data(c.u, c.value)
    labels[observers].set_text(f"$V(u)$: {how}")
    no_backup.set_data(c.u, c.no_backup)
    vmax = c.value.max()
    rule.set_xdata([c.argmax, c.argmax])
    dot.set_data([c.argmax], [vmax])
    note = bottom.texts[0]
    note.xy = (c.argmax, vmax)
    note.set_text(f"argmax {c.argmax:.2f} mm")
    hollow.set_data([c.argmax_no_backup], [c.no_backup.max()])
    labels[observers + 2].set_text(f"argmax of the reward term: {c.argmax_no_backup:.2f} mm")
    if a + 1 < len(task.axes):
        nxt = f"backup from n = {n} samples of {task.axes[a + 1]} ({reading.backup})"
    else:
        nxt = "last horizon: alpha' = 0"
    bottom.set(xlim=window, ylim=(0, 1.15 * vmax if vmax > 0 else 1),
               title=f"value, gamma = {task.gamma:g}, {nxt}; {100 * c.backup_share:.0f}% of V at the argmax is backup")
    return [*top.lines, top.title, top.yaxis, *bottom.lines, note, bottom.title, bottom.get_legend(), bottom.yaxis]


#: The values the static book draws the belief explorer for: every sigma rule, and these.
GRID_GAMMAS = (0.0, 0.95)
GRID_COUNTS = (20, 150, 1000)


def belief_reward_value_explorer(task: Task | None = None, axis: str = "x", n: int = 150) -> widgets.Explorer:
    """Sliders for one axis's sensor intervals, the sigma rule, gamma and the sample count
    n; each change redraws :func:`plot_belief_reward_value` with the argmax marked, in the
    same figure. The book embeds every sigma rule for a few gammas and counts."""
    import ipywidgets as w

    task = task or paper_task()
    axis_index(task, axis)
    window = sensor_window(task, axis)

    def interval_slider(description: str, value: tuple[float, float]):
        return w.FloatRangeSlider(value=value, min=window[0], max=window[1], step=0.5, description=description,
                                  continuous_update=False, readout_format=".1f",
                                  style={"description_width": "initial"})

    controls = {"main": interval_slider(f"main {axis} (mm)", task.main[axis])}
    for o, obs in enumerate(task.observers):
        controls[f"observer_{o + 1}"] = interval_slider(f"observer {o + 1} {axis} (mm)", obs[axis])
    controls["sigma"] = widgets.dropdown("sigma rule", OPTIONS["sigma"], DEFAULT.sigma)
    controls["gamma"] = widgets.slider("gamma", task.gamma, 0.0, 0.99, 0.01)
    controls["n"] = widgets.int_slider("samples n", n, 1, 1000)

    def update(fig, main, sigma, gamma, n, **observers) -> list:
        changed = with_axis_sensors(task, axis, main, [observers[f"observer_{o + 1}"]
                                                       for o in range(len(task.observers))], gamma)
        reading = DEFAULT.with_(sigma=sigma)
        return update_belief_reward_value(fig, changed, axis_curves(changed, axis, reading, n), reading, window)

    # 80 dpi: a 13 x 7 inch figure redrawn at 100 dpi would take the explorer near 300 ms
    fig = plot_belief_reward_value(task, axis_curves(task, axis, DEFAULT, n), DEFAULT, window, dpi=80)
    grid: dict[str, list] = {"sigma": list(OPTIONS["sigma"]), "gamma": sorted({*GRID_GAMMAS, task.gamma}),
                             "n": sorted({*GRID_COUNTS, n})}
    return widgets.Explorer(fig, update, controls, grid, title=f"belief, reward and value on {axis}")


def plot_policy_tree(task: Task, samples: Sequence[np.ndarray], picks: Picks, ax=None):
    """Fig. 3's three-step policy tree for the given samples: one level per horizon, x at
    the root, each level's samples in order of value; the picked sample of a level
    branches into every sample of the next (T = 1: any next sample can be chosen), the
    others' identical subtrees are cut short. The picked path is drawn in red and every
    node carries its sample (mm) and V."""
    import matplotlib.pyplot as plt

    levels = len(task.axes)
    sizes = [len(u) for u in samples]
    if max(sizes) > 20:
        raise InputError("samples", f"the tree is drawn for at most 20 samples per level, got {max(sizes)}")
    index = np.asarray(picks.index).reshape(-1)
    if ax is None:
        _, ax = plt.subplots(figsize=(max(8.0, 1.35 * max(sizes) + 2), 2.2 * levels + 1.2), constrained_layout=True)
    red, grey = "tab:red", "0.55"
    root = (0.5, 0.0)
    ax.plot(*root, "s", color="black", ms=10)
    ax.annotate(f"start: choose {task.axes[0]}", root, textcoords="offset points", xytext=(0, 9), ha="center")
    parent = root

    def segments(starts, ends, y0, y1):  # segments from (start, y0) to (end, y1) as one line, NaN between them
        gap = np.full(len(ends), np.nan)
        return (np.column_stack([np.broadcast_to(starts, len(ends)), ends, gap]).ravel(),
                np.column_stack([np.full(len(ends), y0), np.full(len(ends), y1), gap]).ravel())

    for a, (axis, u) in enumerate(zip(task.axes, samples)):
        u = np.asarray(u, dtype=float)
        v = np.asarray(picks.values[a]).reshape(-1)
        order = np.argsort(u, kind="stable")
        xs = (np.arange(len(u)) + 0.5) / len(u)
        y = -(a + 1.0)
        picked = order == index[a]  # per slot
        # one line per kind of artist and level (a redraw of the explorer draws them all)
        ax.plot(*segments(parent[0], xs[~picked], parent[1], y), color=grey, lw=0.8, zorder=1)
        ax.plot([parent[0], xs[picked][0]], [parent[1], y], color=red, lw=2.5, zorder=1)
        ax.plot(xs[~picked], np.full((~picked).sum(), y), "o", ms=14, mfc="white", mec=grey, ls="none", zorder=2)
        ax.plot(xs[picked], [y], "o", ms=14, mfc=red, mec=red, ls="none", zorder=2)
        if a + 1 < levels:
            ax.plot(*segments(xs[~picked], xs[~picked], y - 0.22, y - 0.42), color=grey, lw=0.8, ls=":", zorder=1)
        for slot, k in enumerate(order):
            ax.annotate(f"{u[k]:g}", (xs[slot], y), ha="center", va="center", fontsize=7,
                        color="white" if picked[slot] else "black", zorder=3)
            ax.annotate(f"V={v[k]:.2g}", (xs[slot], y), textcoords="offset points", xytext=(0, -17), ha="center",
                        fontsize=7, color=red if picked[slot] else "0.3", zorder=3,
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85))
        ax.annotate(f"{axis} (h = {levels - a})", (-0.02, y), ha="right", va="center", fontweight="bold")
        parent = (xs[picked][0], y)
    path = ", ".join(f"{axis} = {np.asarray(u, dtype=float)[k]:g}" for axis, u, k in zip(task.axes, samples, index))
    ax.set(xlim=(-0.12, 1.02), ylim=(-levels - 0.5, 0.4),
           title=f"Three-step policy tree (Fig. 3), {sizes[0]} samples per level; picked: {path} mm\n"
                 "(the unpicked nodes' subtrees, cut short, are the same: the backup does not depend on the sample)")
    ax.axis("off")
    return ax.figure


def plot_trace_backups(ax, trace: LiteralTrace) -> list:
    """Algorithm 4's alpha' of every call of PBViteration in a literal run's ``trace``, in
    Algorithm 1's order (observation outside, horizons inside), as bars of log10 alpha';
    the last horizon's, 0, is written, not drawn. On axes it drew before (the same task),
    only the bars, their values and the x axis change; returns those artists."""
    rows = trace.rows
    alpha = np.array([r["alpha_next"] for r in rows], dtype=float)
    logs = np.log10(np.where(alpha > 0, alpha, 1.0))
    low = float(np.floor(logs[alpha > 0].min())) - 1 if np.any(alpha > 0) else -3.0
    y = np.arange(len(rows))[::-1]
    if not ax.patches:  # first drawn: the bars, their value labels and the call labels
        colours = [OBSERVER_COLOURS[r["o"] % len(OBSERVER_COLOURS)] for r in rows]
        ax.barh(y, np.zeros(len(rows)), color=colours)
        for k in y:
            ax.annotate("", (0, k), xytext=(4, 0), textcoords="offset points", va="center", fontsize=8)
        ax.set_yticks(y, [f"o={r['o'] + 1}, h={r['h']} ({r['axis']})" for r in rows], fontsize=8)
        ax.set(xlabel="log10 alpha' (Algorithm 4)", title="the trace: alpha' per call")
        ax.grid(axis="x", alpha=0.3)
    for bar, note, value, log, k in zip(ax.patches, ax.texts, alpha, logs, y):
        bar.set_x(low)
        bar.set_width(log - low if value > 0 else 0.0)
        note.xy = (low, k)
        note.set_text("0: the last horizon" if value == 0 else f"{value:.2e}")
    ax.set_xlim(low, max(0.0, float(logs.max())) + 0.5)
    return [*ax.patches, *ax.texts, ax.xaxis]


def policy_tree_figure(task: Task, samples: Sequence[np.ndarray], reading: Reading = DEFAULT, seed: int | None = None):
    """Notebook 03's run in one figure: the policy tree of :func:`plot_policy_tree` for
    ``samples`` (picks from the vectorised code) beside the literal transcription's
    trace (:func:`plot_trace_backups`), titled with both runs' picks."""
    import matplotlib.pyplot as plt

    # 80 dpi: the tree is mostly text, and a redraw at 100 dpi would take the explorer past 300 ms
    fig, _ = plt.subplots(1, 2, figsize=(14, 6.2), width_ratios=(2.6, 1), constrained_layout=True, dpi=80)
    update_policy_tree_figure(fig, task, samples, reading, seed)
    return fig


def update_policy_tree_figure(fig, task: Task, samples: Sequence[np.ndarray], reading: Reading = DEFAULT,
                              seed: int | None = None) -> list:
    """Draw a :func:`policy_tree_figure` for other samples: the tree's axes drawn again,
    the trace's bars set; returns the artists that change (the tree's axes whole)."""
    tree, backups = fig.axes
    tree.clear()
    trace = LiteralTrace()
    literal, _ = apbi_literal(task, [list(u) for u in samples], reading, trace=trace)
    picks = apbi(task, samples, reading)
    plot_policy_tree(task, samples, picks, ax=tree)
    changed = plot_trace_backups(backups, trace)
    same = np.allclose(literal, picks.policy)
    shown = ", ".join(f"{p:g}" for p in picks.policy)
    where = f"seed {seed}, " if seed is not None else ""
    title = fig.suptitle(f"{where}{len(samples[0])} samples per axis: picks ({shown}) mm; "
                         f"the literal transcription {'agrees' if same else 'disagrees'}")
    return [tree, *changed, title]


def policy_tree_explorer(task: Task | None = None, n: int = 6, seed: int = 58, reading: Reading = DEFAULT,
                         max_samples: int = 10, max_seed: int = 999) -> widgets.Explorer:
    """Sliders for the seed and the sample count n above :func:`policy_tree_figure`: the
    tree and the trace change as the samples do."""
    task = task or paper_task()

    def update(fig, n: int, seed: int) -> list:
        return update_policy_tree_figure(fig, task, uniform_samples(task, n, seed, reading), reading, seed)

    controls = {"n": widgets.int_slider("samples n", n, 1, max_samples),
                "seed": widgets.int_slider("seed", seed, 0, max_seed)}
    fig = policy_tree_figure(task, uniform_samples(task, n, seed, reading), reading, seed)
    return widgets.Explorer(fig, update, controls, title="the policy tree and the trace for a seed and n")
