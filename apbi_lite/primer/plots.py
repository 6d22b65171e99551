"""Figures for notebook 01 (the POMDP primer): two-state beliefs on the simplex and
alpha-vectors as lines over b(s_0), for exact value iteration and PBVI. The ideas are in
:mod:`~apbi_lite.primer.model`, :mod:`~apbi_lite.primer.value_iteration` and
:mod:`~apbi_lite.primer.point_based`; this is only how they are shown."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .. import widgets
from ..errors import InputError
from .model import (
    DiscretePOMDP,
    belief_update,
    observation_probabilities,
    require_two_states,
    two_state_beliefs,
    uniform_belief,
    value,
)
from .point_based import PBVIComparison
from .tables import belief_text

#: One colour per action index, the same in every figure.
ACTION_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange")
#: How many the curves are drawn with.
CURVE_GRID_POINTS = 401


def plot_beliefs_on_simplex(model: DiscretePOMDP, beliefs: np.ndarray, steps: list[str]) -> plt.Figure:
    """Left: the beliefs as points on the simplex b(s_0) + b(s_1) = 1, each labelled with
    the steps at which it was held, and an arrow per update. Right: b(s_0) against the
    step, labelled with the action and observation that led to it."""
    require_two_states(model)
    beliefs = np.asarray(beliefs)
    first, second = (f"b({s})" for s in model.states)
    fig, (simplex, trace) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1, 1.4]})
    simplex.plot([1, 0], [0, 1], color="0.75", lw=4, zorder=0, label=f"simplex: {first} + {second} = 1")
    for start, end in zip(beliefs[:-1], beliefs[1:]):
        simplex.annotate("", xy=end, xytext=start,
                         arrowprops=dict(arrowstyle="->", color="0.3", connectionstyle="arc3,rad=0.5"))
    held: dict[tuple[float, float], list[int]] = {}
    for k, b in enumerate(beliefs):
        held.setdefault(tuple(np.round(b, 9)), []).append(k)
    for b, ks in held.items():
        simplex.scatter(*b, color="black", zorder=2)
        simplex.annotate("step " + ", ".join(map(str, ks)), b, textcoords="offset points", xytext=(-8, -14),
                         ha="right", fontsize="small")
    simplex.set(xlabel=first, ylabel=second, xlim=(-0.1, 1.1), ylim=(-0.1, 1.1), aspect="equal",
                title="beliefs on the simplex (arrows: updates)")
    simplex.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), fontsize="small", frameon=False)  # off the data
    trace.plot(range(len(beliefs)), beliefs[:, 0], "o-", color="0.3")
    trace.set_xticks(range(len(beliefs)), [f"{k}: {s}" for k, s in enumerate(["start"] + steps)],
                     rotation=30, ha="right", fontsize="small")
    trace.set(ylabel=first, ylim=(-0.02, 1.02), title="belief after each step (action / observation)")
    trace.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_alpha_vectors(ax: plt.Axes, model: DiscretePOMDP, alphas: np.ndarray, actions: np.ndarray,
                       title: str) -> None:
    """Each alpha-vector as the line alpha . b over b(s_0) in [0, 1], coloured by its
    first action; the value (their upper surface) in black."""
    require_two_states(model)
    p = np.linspace(0, 1, CURVE_GRID_POINTS)
    beliefs = two_state_beliefs(p)
    for alpha, a in zip(alphas, actions):
        ax.plot(p, beliefs @ alpha, color=ACTION_COLOURS[a], lw=1, alpha=0.7)
    ax.plot(p, value(alphas, beliefs), color="black", lw=2.5)
    for a in sorted(set(int(a) for a in actions)):
        ax.plot([], [], color=ACTION_COLOURS[a], label=f"first action: {model.actions[a]}")
    ax.plot([], [], color="black", lw=2.5, label="value V(b) = max alpha . b")
    ax.set(xlabel=f"b({model.states[0]})", ylabel="expected discounted reward", title=title)
    ax.grid(alpha=0.3)


def plot_point_based(ax: plt.Axes, model: DiscretePOMDP, exact: np.ndarray, point_based: np.ndarray,
                     beliefs: np.ndarray, title: str) -> None:
    """The exact value, PBVI's value from ``beliefs`` and the beliefs themselves, marked
    on PBVI's value: where the two curves part, the belief set was too thin."""
    require_two_states(model)
    p = np.linspace(0, 1, CURVE_GRID_POINTS)
    grid = two_state_beliefs(p)
    beliefs = np.asarray(beliefs).reshape(-1, 2)
    ax.plot(p, value(exact, grid), color="black", lw=2.5, label="exact value")
    ax.plot(p, value(point_based, grid), color="tab:orange", lw=1.8, ls="--",
            label=f"PBVI, {len(point_based)} vectors")
    ax.scatter(beliefs[:, 0], value(point_based, beliefs), color="tab:orange", edgecolor="black", zorder=3,
               label=f"{len(beliefs)} belief points")
    ax.set(xlabel=f"b({model.states[0]})", ylabel="expected discounted reward", title=title)
    ax.grid(alpha=0.3)


def plot_horizons(model: DiscretePOMDP, steps: list[tuple[np.ndarray, np.ndarray]],
                  ylim: tuple[float, float] = (-30, 15)) -> plt.Figure:
    """One panel of :func:`plot_alpha_vectors` per horizon of
    :func:`apbi_lite.primer.value_iteration.exact_horizons`, side by side on a shared value axis."""
    fig, axes = plt.subplots(1, len(steps), figsize=(4 * len(steps), 4), sharey=True, squeeze=False)
    for h, (ax, (alphas, actions)) in enumerate(zip(axes[0], steps), start=1):
        plot_alpha_vectors(ax, model, alphas, actions, f"horizon {h}: {len(alphas)} alpha-vectors")
    axes[0, 0].set_ylim(*ylim)
    handles, labels = [], []
    for ax in axes[0]:  # every action that is best somewhere at some horizon, once
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(handle)
                labels.append(label)
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize="small")
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    return fig


def plot_pbvi_comparison(model: DiscretePOMDP, comparison: PBVIComparison,
                         ylim: tuple[float, float] = (-10, 15)) -> plt.Figure:
    """Two panels of :func:`plot_point_based`: PBVI on the comparison's evenly spaced
    beliefs, and on the beliefs its expansions reached from the centre."""
    c, centre = comparison, belief_text(uniform_belief(model))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    plot_point_based(axes[0], model, c.exact, c.grid_alphas, c.grid,
                     f"{len(c.grid)} evenly spaced beliefs, horizon {c.horizon}")
    plot_point_based(axes[1], model, c.exact, c.reached_alphas, c.reached,
                     f"{len(c.reached)} beliefs reached from {centre}, horizon {c.horizon}")
    axes[0].set_ylim(*ylim)
    for ax in axes:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=3, fontsize="small", frameon=False)
    fig.tight_layout()
    return fig


def alpha_belief_figure(model: DiscretePOMDP, steps: list[tuple[np.ndarray, np.ndarray]], horizon: int,
                        belief: float, ylim: tuple[float, float] = (-30, 15)) -> plt.Figure:
    """Left: horizon ``horizon``'s alpha-vectors over b(s_0) (every horizon's drawn once,
    the others hidden), the value, the belief b(s_0) = ``belief`` on it and the vector
    best there, whose first action is the one chosen. Right: the simplex, the belief and
    where the chosen action moves it for each observation, with Pr(o | a, b). Drawn by
    :func:`update_alpha_belief_figure`."""
    require_two_states(model)
    p = np.linspace(0, 1, CURVE_GRID_POINTS)
    grid = two_state_beliefs(p)
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.4), width_ratios=(1.5, 1), constrained_layout=True)
    for h, (alphas, actions) in enumerate(steps, start=1):  # one group of lines per horizon, shown one at a time
        for alpha, a in zip(alphas, actions):
            left.plot(p, grid @ alpha, color=ACTION_COLOURS[a], lw=1, alpha=0.7, gid=f"horizon {h}")
        left.plot(p, value(alphas, grid), color="black", lw=2.5, gid=f"horizon {h}")
    left.plot([], [], color="0.2", lw=4, alpha=0.35, gid="best", label="the vector best at b")
    left.plot([], [], "o", color="black", ms=9, gid="belief", label="the belief b on the value")
    for a in sorted({int(a) for _, actions in steps for a in actions}):
        left.plot([], [], color=ACTION_COLOURS[a], label=f"first action: {model.actions[a]}")
    left.set(xlabel=f"b({model.states[0]})", ylabel="expected discounted reward", ylim=ylim, xlim=(0, 1))
    left.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, fontsize="small", frameon=False)
    left.grid(alpha=0.3)
    first, second = (f"b({s})" for s in model.states)
    right.plot([1, 0], [0, 1], color="0.75", lw=4, zorder=0)
    right.plot([], [], "o", color="black", ms=9, zorder=3)
    for o in range(len(model.observations)):
        right.plot([], [], "s", ms=8, color=f"C{o}", zorder=3, label=f"after {model.observations[o]}")
    right.set(xlabel=first, ylabel=second, xlim=(-0.1, 1.1), ylim=(-0.1, 1.1), aspect="equal")
    right.legend(loc="upper right", fontsize="small")
    update_alpha_belief_figure(fig, model, steps, horizon, belief)
    return fig


def update_alpha_belief_figure(fig: plt.Figure, model: DiscretePOMDP, steps: list[tuple[np.ndarray, np.ndarray]],
                               horizon: int, belief: float) -> list:
    """Show horizon ``horizon`` and the belief b(s_0) = ``belief`` in a figure of
    :func:`alpha_belief_figure` (the same model and steps); returns the artists that
    change (the axes, ticks and legends never do)."""
    if not 1 <= horizon <= len(steps):
        raise InputError("horizon", f"must be between 1 and {len(steps)}, got {horizon}")
    if not 0 <= belief <= 1:
        raise InputError("belief", f"b({model.states[0]}) must be between 0 and 1, got {belief}")
    left, right = fig.axes
    b = two_state_beliefs(belief)[0]
    alphas, actions = steps[horizon - 1]
    lines: dict[str, list] = {}
    for line in left.lines:
        gid = line.get_gid() or ""  # the legend's handles have none
        lines.setdefault(gid, []).append(line)
        if gid.startswith("horizon "):
            line.set_visible(gid == f"horizon {horizon}")
    k = int(np.argmax(alphas @ b))
    chosen = int(actions[k])
    v = float(alphas[k] @ b)
    (best,), (here,) = lines["best"], lines["belief"]
    best.set_data([0, 1], [alphas[k][1], alphas[k][0]])
    best.set_color(ACTION_COLOURS[chosen])
    here.set_data([belief], [v])
    left.set_title(f"horizon {horizon}: {len(alphas)} alpha-vectors; at b = ({belief:.2f}, {1 - belief:.2f}) "
                   f"V = {v:.4g}, choose {model.actions[chosen]}", fontsize="medium")
    point, *after = right.lines[1:]
    point.set_data([b[0]], [b[1]])
    heard = observation_probabilities(model, b, chosen)
    moves = []
    for o, marker in enumerate(after):
        nxt = belief_update(model, b, chosen, o) if heard[o] > 0 else b
        marker.set_data([nxt[0]], [nxt[1]])
        moves.append(f"{model.observations[o]} ({heard[o]:.2f}): {nxt[0]:.2f}")
    right.set_title(f"{model.actions[chosen]} moves b({model.states[0]}) to\n" + ";  ".join(moves),
                    fontsize="medium")
    return [*left.lines, left.title, point, *after, right.title]


def alpha_belief_explorer(model: DiscretePOMDP, steps: list[tuple[np.ndarray, np.ndarray]], horizon: int = 3,
                          belief: float = 0.5):
    """Sliders for the horizon and the belief above :func:`alpha_belief_figure`: which
    alpha-vector is best where, the action it chooses, and where that action moves the
    belief."""
    def update(fig, horizon: int, belief: float) -> list:
        return update_alpha_belief_figure(fig, model, steps, horizon, belief)

    controls = {"horizon": widgets.int_slider("horizon", horizon, 1, len(steps)),
                "belief": widgets.slider(f"b({model.states[0]})", belief, 0.0, 1.0, 0.01)}
    return widgets.Explorer(alpha_belief_figure(model, steps, horizon, belief), update, controls,
                            title="alpha-vectors, the chosen action and the belief's move")
