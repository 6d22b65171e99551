"""Figures, tables and explorers for notebooks 02 and 03: the belief, reward and value
curves of Definitions 4-6, the growth of the summed backup (Definition 5, Algorithm 4),
the trace of Algorithms 1-4, and the three-step policy tree of Fig. 3.

The model is in :mod:`apbi_lite.algorithm` and :mod:`apbi_lite.references`; this module
only computes what a figure or a table shows. matplotlib and ipywidgets are imported
when a figure or an explorer is made.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from . import gaussian
from .algorithm import Picks, SensorGaussians, combine
from .errors import InputError
from .literal import Trace
from .readings import DEFAULT, Reading
from .references import closed_form, next_axis_backup, sample_density
from .sampling import sample_bounds, uniform_samples
from .task import Task, paper_task, task_from_dict

#: One colour per observer, the same in every figure.
OBSERVER_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown")
#: Grid step (mm) of the curves; the marked argmax is exact to this step.
CURVE_STEP_MM = 0.01


def _axis_index(task: Task, axis: str) -> int:
    if axis not in task.axes:
        raise InputError("axis", f"unknown axis {axis!r}; the task has {', '.join(task.axes)}")
    return task.axes.index(axis)


def sensor_table(task: Task, reading: Reading = DEFAULT) -> str:
    """Table 1 with each sensor's Gaussian (Definitions 3-4): interval, mean and sd, mm."""
    g = SensorGaussians.of(task, reading)
    names = ["main"] + [f"observer {i + 1}" for i in range(len(task.observers))]
    intervals = [task.main] + list(task.observers)
    means = [g.main_mean] + list(g.obs_mean)
    sds = [g.main_sd] + list(g.obs_sd)
    lines = [f"sigma rule {reading.sigma}: sd = (P_max - P_min) / {reading.sigma_divisor:.4g}",
             f"{'sensor':<11}" + "".join(f"{a + ': [min, max]   mean     sd':>30}" for a in task.axes)]
    for name, interval, mean, sd in zip(names, intervals, means, sds):
        cells = "".join(f"{f'[{interval[a][0]:g}, {interval[a][1]:g}]':>16}{m:>7.2f}{s:>7.3f}"
                        for a, m, s in zip(task.axes, mean, sd))
        lines.append(f"{name:<11}{cells}")
    return "\n".join(lines)


def product_table(task: Task, axis: str, scale: Callable, mean: Callable, sd: Callable,
                  reading: Reading = DEFAULT, tolerance: float = 1e-12) -> str:
    """Each observer's belief times the main sensor's reward on ``axis``, b_o(u) R(u), as
    a scaled Gaussian: its scale, mean and sd by :func:`apbi_lite.gaussian.product`; whether
    the formulas ``scale``, ``mean`` and ``sd`` (functions of (m1, s1, m2, s2), say derived
    with sympy) give the same three numbers; and whether the scaled Gaussian is b_o R
    pointwise on the axis's sensor window, both to ``tolerance`` (relative)."""
    a = _axis_index(task, axis)
    g = SensorGaussians.of(task, reading)
    u = np.linspace(*sensor_window(task, axis), 4001)
    check = f"(to {tolerance:g})"
    lines = [f"{f'b_o({axis}) R({axis})':<12}{'scale':>10}{'mean':>9}{'sd':>8}  {'sympy = gaussian.product':>26}"
             f"  {'= b_o R pointwise':>18}"]
    for o in range(len(task.observers)):
        args = (g.obs_mean[o, a], g.obs_sd[o, a], g.main_mean[a], g.main_sd[a])
        k, m, s = gaussian.product(*args)
        formulas = max(abs(scale(*args) / k - 1), abs(mean(*args) / m - 1), abs(sd(*args) / s - 1)) < tolerance
        direct = g.belief(a, u)[o] * g.reward(a, u)
        pointwise = np.max(np.abs(k * gaussian.pdf(u, m, s) - direct)) / direct.max() < tolerance
        lines.append(f"observer {o + 1:<3}{k:>10.5f}{m:>9.3f}{s:>8.3f}  {f'{formulas} {check}':>26}"
                     f"  {f'{pointwise} {check}':>18}")
    return "\n".join(lines)


@dataclass(frozen=True)
class AxisCurves:
    """One axis's functions on a grid of its sampling interval, for n uniform samples.

    ``alpha_next`` is Algorithm 4's backup per observer as n uniform samples of the next
    axis give it on average (the reading's sum, mean or max; 0 on the last axis), so
    ``values`` is V_o(u) = b_o(u) (R(u) + gamma alpha'_o) (Algorithms 2-3) and ``value``
    their combination over observers (Definition 6's sum, or the max)."""

    axis: str
    u: np.ndarray  # (m,) mm
    reward: np.ndarray  # (m,) R(u), the main sensor's Gaussian
    beliefs: np.ndarray  # (observers, m) b_o(u) = Z_o(u)
    alpha_next: np.ndarray  # (observers,)
    values: np.ndarray  # (observers, m) V_o(u)
    value: np.ndarray  # (m,) V(u)
    no_backup: np.ndarray  # (m,) V(u) with gamma = 0: the reward term alone

    @property
    def argmax(self) -> float:
        """Where V is largest (mm), to ``CURVE_STEP_MM``."""
        return float(self.u[np.argmax(self.value)])

    @property
    def argmax_no_backup(self) -> float:
        """Where the reward term alone is largest (mm)."""
        return float(self.u[np.argmax(self.no_backup)])

    @property
    def backup_share(self) -> float:
        """The share of V at its argmax that comes from gamma alpha' (0 to 1): how little
        the reward still counts there."""
        k = int(np.argmax(self.value))
        return float(1.0 - self.no_backup[k] / self.value[k]) if self.value[k] > 0 else 0.0


def axis_curves(task: Task, axis: str, reading: Reading = DEFAULT, n: int = 150,
                step: float = CURVE_STEP_MM) -> AxisCurves:
    """Reward, beliefs and value of ``axis`` on a grid over its sampling interval, with the
    backup that n uniform samples of the next axis give (their density times the
    integral of R Z under the summed backup: :func:`apbi_lite.references.next_axis_backup`)."""
    a = _axis_index(task, axis)
    if n < 1:
        raise InputError("n", f"must be at least 1, got {n}")
    g = SensorGaussians.of(task, reading)
    bounds = sample_bounds(task, reading)
    lo, hi = bounds[a]
    u = lo + step * np.arange(int(np.floor((hi - lo) / step + 1e-9)) + 1)
    density = sample_density(task, n, reading)[a + 1] if a + 1 < len(task.axes) else None
    alpha_next = next_axis_backup(g, a, bounds, reading, density)
    reward, beliefs = g.reward(a, u), g.belief(a, u)
    values = beliefs * (reward + task.gamma * alpha_next[:, None])
    return AxisCurves(axis, u, reward, beliefs, alpha_next, values, combine(values, reading),
                      combine(beliefs * reward, reading))


def plot_belief_reward_value(task: Task, axis: str = "x", reading: Reading = DEFAULT, n: int = 150,
                             window: tuple[float, float] | None = None):
    """Two panels over one axis: above, the reward R (main sensor) and each observer's
    belief b_o, with the sensor intervals as bars; below, V_o per observer, their
    combination V with its argmax marked, and the reward term alone (gamma = 0)."""
    import matplotlib.pyplot as plt

    c = axis_curves(task, axis, reading, n)
    a = task.axes.index(axis)
    window = window or sensor_window(task, axis)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(13, 7), sharex=True, constrained_layout=True)

    top.plot(c.u, c.reward, color="black", lw=2.5, label="reward $R(u)$: main sensor")
    for o, b in enumerate(c.beliefs):
        top.plot(c.u, b, color=OBSERVER_COLOURS[o % len(OBSERVER_COLOURS)], lw=1.6,
                 label=f"belief $b_{o + 1}(u) = Z_{o + 1}(u)$: observer {o + 1}")
    peak = max(c.reward.max(), c.beliefs.max())
    intervals = [(task.main[axis], "black")] + [(obs[axis], OBSERVER_COLOURS[o % len(OBSERVER_COLOURS)])
                                                 for o, obs in enumerate(task.observers)]
    for k, ((lo, hi), colour) in enumerate(intervals):
        top.plot([lo, hi], [-0.04 * peak * (k + 1)] * 2, color=colour, lw=4, solid_capstyle="butt")
    top.set(ylabel="density (1/mm)", ylim=(-0.05 * peak * (len(intervals) + 1), 1.1 * peak),
            title=f"{axis}: sensor intervals (bars) become Gaussians, "
                  f"{reading.sigma} rule: sd = width / {reading.sigma_divisor:.3g}")
    top.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1))

    for o, v in enumerate(c.values):
        k = o + 1
        bottom.plot(c.u, v, color=OBSERVER_COLOURS[o % len(OBSERVER_COLOURS)], lw=1, alpha=0.8,
                    label=f"$V_{k} = b_{k}(R + \\gamma\\alpha'_{k})$, $\\alpha'_{k}$ = {c.alpha_next[o]:.3g}")
    how = "sum over observers (Def. 6)" if reading.observations == "sum" else "best observer (Alg. 1-2)"
    bottom.plot(c.u, c.value, color="black", lw=2.5, label=f"$V(u)$: {how}")
    bottom.plot(c.u, c.no_backup, color="0.5", lw=1.5, ls="--", label="reward term alone ($\\gamma$ = 0)")
    vmax = c.value.max()
    bottom.axvline(c.argmax, color="tab:red", lw=1.2)
    bottom.plot([c.argmax], [vmax], "o", color="tab:red", zorder=3)
    bottom.annotate(f"argmax {c.argmax:.2f} mm", (c.argmax, vmax), textcoords="offset points", xytext=(6, -14),
                    color="tab:red")
    bottom.plot([c.argmax_no_backup], [c.no_backup.max()], "o", mfc="white", color="0.4", zorder=3,
                label=f"argmax of the reward term: {c.argmax_no_backup:.2f} mm")
    if a + 1 < len(task.axes):
        nxt = f"backup from n = {n} samples of {task.axes[a + 1]} ({reading.backup})"
    else:
        nxt = "last horizon: alpha' = 0"
    bottom.set(xlabel=f"{axis} (mm)", ylabel="value V", xlim=window, ylim=(0, 1.15 * vmax if vmax > 0 else 1),
               title=f"value, gamma = {task.gamma:g}, {nxt}; {100 * c.backup_share:.0f}% of V at the argmax is backup")
    bottom.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1))
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    return fig


def sensor_window(task: Task, axis: str, margin: float = 15.0) -> tuple[float, float]:
    """The part of an axis's range around its sensor intervals (what the figures show)."""
    ends = np.array([task.main[axis]] + [o[axis] for o in task.observers], dtype=float)
    lo, hi = task.ranges[axis]
    return max(lo, float(ends.min()) - margin), min(hi, float(ends.max()) + margin)


def with_axis_sensors(task: Task, axis: str, main: tuple[float, float],
                      observers: Sequence[tuple[float, float]], gamma: float) -> Task:
    """``task`` with one axis's main and observer intervals and gamma replaced (validated
    like a task file: a zero-width interval raises :class:`InputError`)."""
    d = task.to_dict()
    d["main"][axis] = [float(main[0]), float(main[1])]
    if len(observers) != len(d["observers"]):
        raise InputError("observers", f"expected {len(d['observers'])} intervals, got {len(observers)}")
    for o, interval in enumerate(observers):
        d["observers"][o][axis] = [float(interval[0]), float(interval[1])]
    d["gamma"] = float(gamma)
    return task_from_dict(d)


def belief_reward_value_explorer(task: Task | None = None, axis: str = "x", n: int = 150):
    """Sliders for one axis's sensor intervals, the sigma rule, gamma and the sample count
    n; each change redraws :func:`plot_belief_reward_value` with the argmax marked."""
    import ipywidgets as w
    import matplotlib.pyplot as plt

    from . import widgets
    from .readings import OPTIONS

    task = task or paper_task()
    _axis_index(task, axis)
    window = sensor_window(task, axis)

    def interval_slider(description: str, value: tuple[float, float]):
        return w.FloatRangeSlider(value=value, min=window[0], max=window[1], step=0.5, description=description,
                                  continuous_update=False, readout_format=".1f",
                                  style={"description_width": "initial"})

    controls = {"main": interval_slider(f"main {axis} (mm)", task.main[axis])}
    for o, obs in enumerate(task.observers):
        controls[f"observer_{o + 1}"] = interval_slider(f"observer {o + 1} {axis} (mm)", obs[axis])
    controls["sigma"] = w.Dropdown(options=OPTIONS["sigma"], value=DEFAULT.sigma, description="sigma rule")
    controls["gamma"] = widgets.slider("gamma", task.gamma, 0.0, 0.99, 0.01)
    controls["n"] = widgets.int_slider("samples n", n, 1, 1000)

    def draw(main, sigma, gamma, n, **observers):
        try:
            changed = with_axis_sensors(task, axis, main, [observers[f"observer_{o + 1}"]
                                                           for o in range(len(task.observers))], gamma)
        except InputError as exc:
            print(f"cannot draw: {exc}")
            return
        fig = plot_belief_reward_value(changed, axis, DEFAULT.with_(sigma=sigma), n, window)
        plt.show()
        plt.close(fig)

    return widgets.explorer(draw, **controls)


@dataclass(frozen=True)
class BackupRow:
    """The backup of one axis at one sample count n (Definition 5, Algorithm 4)."""

    n: int
    summed: np.ndarray  # (observers,) alpha'_o summed over n next-axis samples, averaged over seeds
    expected: np.ndarray  # (observers,) n / width * integral of R Z: what the sum tends to
    mean: np.ndarray  # (observers,) the same samples averaged instead of summed (over seeds too)
    backup_share: float  # share of V at its argmax that is gamma alpha' (the summed backup)
    optimum: np.ndarray  # (axes,) mm: the argmax of the objective at this sample density


def backup_growth(task: Task, counts: Sequence[int], seeds: Sequence[int] = range(200), axis: str = "x",
                  reading: Reading = DEFAULT) -> list[BackupRow]:
    """How Algorithm 4's summed backup of ``axis`` grows with n (on each seed's first n
    uniform samples, averaged over the seeds), against its mean, and what that does to
    the objective's optimum (:func:`apbi_lite.references.closed_form` at the density of
    n samples)."""
    a = _axis_index(task, axis)
    if a + 1 >= len(task.axes):
        raise InputError("axis", f"{axis} is the last horizon: it has no backup")
    summed = reading.with_(backup="sum")
    g = SensorGaussians.of(task, reading)
    bounds = sample_bounds(task, reading)
    draws = uniform_samples(task, max(counts), list(seeds), reading)[a + 1]  # (seeds, n)
    rows = []
    for n in counts:
        nxt = draws[:, :n]
        terms = g.reward(a + 1, nxt)[:, None, :] * g.belief(a + 1, nxt)  # (seeds, observers, n): R T Z, T = 1
        density = sample_density(task, n, reading)
        expected = next_axis_backup(g, a, bounds, summed, density[a + 1])
        rows.append(BackupRow(n, terms.sum(axis=-1).mean(axis=0), expected, terms.mean(axis=-1).mean(axis=0),
                              axis_curves(task, axis, summed, n).backup_share, closed_form(task, summed, density)))
    return rows


def backup_table(task: Task, rows: Sequence[BackupRow], axis: str = "x", reading: Reading = DEFAULT) -> str:
    """The rows of :func:`backup_growth` as text, with the limit of dense samples last."""
    obs = range(len(task.observers))
    lines = [f"alpha'_o of {axis}: summed over n samples (Algorithm 4, average over seeds), what the sum tends to "
             "(n / width x integral of R Z), and the mean",
             f"{'n':>5}  " + "".join(f"{'sum o' + str(o + 1):>10}" for o in obs) + "  "
             + "".join(f"{'expect o' + str(o + 1):>11}" for o in obs) + "  "
             + "".join(f"{'mean o' + str(o + 1):>10}" for o in obs)]
    for r in rows:
        lines.append(f"{r.n:>5}  " + "".join(f"{v:>10.4f}" for v in r.summed) + "  "
                     + "".join(f"{v:>11.4f}" for v in r.expected) + "  " + "".join(f"{v:>10.6f}" for v in r.mean))
    lines += ["", f"what it does to the objective (summed backup): share of V at {axis}'s argmax that is backup, "
                  "and the optimum at that density",
              f"{'n':>5}  {'backup share':>12}  " + "".join(f"{a + ' (mm)':>10}" for a in task.axes)]
    for r in rows:
        lines.append(f"{r.n:>5}  {r.backup_share:>12.1%}  " + "".join(f"{v:>10.2f}" for v in r.optimum))
    limit = closed_form(task, reading.with_(backup="sum"))
    lines.append(f"{'dense':>5}  {'100.0%':>12}  " + "".join(f"{v:>10.2f}" for v in limit))
    return "\n".join(lines)


def trace_table(task: Task, trace: Trace, reading: Reading = DEFAULT, digits: int = 4) -> str:
    """What :func:`apbi_lite.literal.apbi_literal` did, call by call of PBViteration, in the
    order of Algorithm 1 (observation outside, horizon inside): alpha' (Algorithm 4),
    alpha = R + gamma alpha' (Algorithm 3), b and V = b alpha (Algorithm 2) for every sample,
    and V_hor[h] after the call (lines 8-10)."""
    width = digits + 8

    def number(x: float) -> str:
        # near the subnormal range (below 2.2e-308) the last digits are platform noise: say so instead
        return f"{x:>{width}.{digits - 1}e}" if x == 0 or abs(x) >= 1e-300 else f"{'<1e-300':>{width}}"

    label = "sum_o V" if reading.observations == "sum" else "max_o V"
    lines = []
    for row in trace.rows:
        h, o, axis = row["h"], row["o"], row["axis"]
        a = task.axes.index(axis)
        nxt = f"from h={h - 1} ({task.axes[a + 1]})" if h > 1 else "(last horizon: nothing after it)"
        lines.append(f"h={h} ({axis}), observation o={o + 1}: alpha' = {row['alpha_next']:.{digits - 1}e} {nxt}")
        lines.append(f"  {'u (mm)':<16}" + "".join(f"{x:>{width}g}" for x in row["u"]))
        for name, key in (("R(u)", "R"), ("alpha(u)", "alpha"), (f"b_{o + 1}(u)", "b"), ("V(u)", "V"),
                          (label + " so far", "V_combined")):
            lines.append(f"  {name:<16}" + "".join(number(x) for x in row[key]))
        v_hor = row["V_hor"]
        lines.append(f"  V_hor[{h}] = {v_hor:.{digits - 1}e}" if v_hor >= 0 else f"  V_hor[{h}] = -1 (not set yet)")
    return "\n".join(lines)


def trace_agreement(task: Task, trace: Trace, per_observer: Sequence[np.ndarray]) -> float:
    """The largest relative difference between the V that each PBViteration call of a
    :class:`~apbi_lite.literal.Trace` recorded and the vectorised one for the same axis
    and observer (``per_observer``: :func:`apbi_lite.algorithm.observer_values`)."""
    largest = 0.0
    for row in trace.rows:
        literal = np.asarray(row["V"], dtype=float)
        fast = np.asarray(per_observer[task.axes.index(row["axis"])][row["o"]], dtype=float)
        largest = max(largest, float(np.max(np.abs(literal - fast) / np.maximum(np.abs(literal), 1e-300))))
    return largest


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
    for a, (axis, u) in enumerate(zip(task.axes, samples)):
        u = np.asarray(u, dtype=float)
        v = np.asarray(picks.values[a]).reshape(-1)
        order = np.argsort(u, kind="stable")
        xs = (np.arange(len(u)) + 0.5) / len(u)
        y = -(a + 1.0)
        for slot, k in enumerate(order):
            picked = k == index[a]
            ax.plot([parent[0], xs[slot]], [parent[1], y], color=red if picked else grey,
                    lw=2.5 if picked else 0.8, zorder=1)
            ax.plot(xs[slot], y, "o", ms=14, mfc=red if picked else "white", mec=red if picked else grey, zorder=2)
            ax.annotate(f"{u[k]:g}", (xs[slot], y), ha="center", va="center", fontsize=7,
                        color="white" if picked else "black", zorder=3)
            ax.annotate(f"V={v[k]:.2g}", (xs[slot], y), textcoords="offset points", xytext=(0, -17), ha="center",
                        fontsize=7, color=red if picked else "0.3", zorder=3,
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85))
            if not picked and a + 1 < levels:
                ax.plot([xs[slot]] * 2, [y - 0.22, y - 0.42], color=grey, lw=0.8, ls=":", zorder=1)
        ax.annotate(f"{axis} (h = {levels - a})", (-0.02, y), ha="right", va="center", fontweight="bold")
        parent = (xs[list(order).index(index[a])], y)
    path = ", ".join(f"{axis} = {np.asarray(u, dtype=float)[k]:g}" for axis, u, k in zip(task.axes, samples, index))
    ax.set(xlim=(-0.12, 1.02), ylim=(-levels - 0.5, 0.4),
           title=f"Three-step policy tree (Fig. 3), {sizes[0]} samples per level; picked: {path} mm\n"
                 "(the unpicked nodes' subtrees, cut short, are the same: the backup does not depend on the sample)")
    ax.axis("off")
    return ax.figure
