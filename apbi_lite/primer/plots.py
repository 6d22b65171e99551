"""Figures for notebook 01 (the POMDP primer): two-state beliefs on the simplex and
alpha-vectors as lines over b(s_0), for exact value iteration and PBVI. The ideas are in
:mod:`apbi_lite.primer.pomdp`; this is only how they are shown."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .pomdp import DiscretePOMDP, PBVIComparison, require_two_states, two_state_beliefs, uniform_belief, value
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
    :func:`apbi_lite.primer.pomdp.exact_horizons`, side by side on a shared value axis."""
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
