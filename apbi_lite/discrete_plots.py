"""Drawing and printing for notebook 01 (the POMDP primer): two-state beliefs on the
simplex, alpha-vectors as lines over b(s_0), the model's arrays, and the tables that
compare PBVI with exact value iteration. The ideas are in :mod:`apbi_lite.discrete`;
this is only how they are shown."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .discrete import (DiscretePOMDP, expand_beliefs, exact_value_iteration, pbvi, policy_tree_count,
                       two_state_beliefs, value, value_gap)
from .errors import InputError

#: One colour per action index, the same in every figure.
ACTION_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange")
#: How many evenly spaced beliefs "everywhere on [0, 1]" means in the tables.
TABLE_GRID_POINTS = 1001
#: How many the curves are drawn with.
CURVE_GRID_POINTS = 401


def _require_two_states(model: DiscretePOMDP) -> None:
    if len(model.states) != 2:
        raise InputError("model", f"these plots draw two states, not {len(model.states)}")


def model_tables(model: DiscretePOMDP) -> str:
    """R[s, a], then T[a] and Z[a] for each action, as aligned text tables."""
    def table(title: str, rows: tuple[str, ...], columns: tuple[str, ...], array: np.ndarray) -> str:
        width = max(map(len, rows + columns)) + 1
        lines = [title, " " * width + "".join(f"{c:>{width}}" for c in columns)]
        lines += [f"{r:<{width}}" + "".join(f"{x:>{width}.4g}" for x in row) for r, row in zip(rows, array)]
        return "\n".join(lines)

    S, O = model.states, model.observations
    parts = [table("R[s, a]  (reward)", S, model.actions, model.R)]
    for a, action in enumerate(model.actions):
        parts.append(table(f"T[{action}, s, s']  (next state)", S, S, model.T[a]))
        parts.append(table(f"Z[{action}, s', o]  (observation)", S, O, model.Z[a]))
    return "\n\n".join(parts) + f"\n\ngamma = {model.gamma}"


def plot_beliefs_on_simplex(model: DiscretePOMDP, beliefs: np.ndarray, steps: list[str]) -> plt.Figure:
    """Left: the beliefs as points on the simplex b(s_0) + b(s_1) = 1, each labelled with
    the steps at which it was held, and an arrow per update. Right: b(s_0) against the
    step, labelled with the action and observation that led to it."""
    _require_two_states(model)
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
    simplex.legend(loc="lower left", fontsize="small")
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
    _require_two_states(model)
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
    _require_two_states(model)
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


def _centre(model: DiscretePOMDP) -> np.ndarray:
    return np.full(len(model.states), 1 / len(model.states))


def _belief_text(b: np.ndarray) -> str:
    return "(" + ", ".join(f"{x:g}" for x in b) + ")"


def history_table(model: DiscretePOMDP, history: list[tuple[str, str]], beliefs: np.ndarray,
                  probabilities: np.ndarray) -> str:
    """Each step of :func:`apbi_lite.discrete.follow_history`: the action, what was
    heard, its probability Pr(o | a, b) and the first state's belief afterwards."""
    first = f"b({model.states[0]})"
    lines = [f"{'action':>10} {'heard':>10} {'Pr(o | a, b)':>13}   {first}",
             f"{'':>10} {'':>10} {'':>13}   {beliefs[0][0]:.4f}"]
    for (action, observation), p_o, b in zip(history, probabilities, beliefs[1:]):
        lines.append(f"{action:>10} {observation:>10} {p_o:13.4f}   {b[0]:.4f}")
    return "\n".join(lines)


def horizon_table(model: DiscretePOMDP, steps: list[tuple[np.ndarray, np.ndarray]],
                  b: np.ndarray | None = None) -> str:
    """Per horizon of :func:`apbi_lite.discrete.exact_horizons`: the vectors kept, the
    policy trees there would be without pruning, the value at ``b`` (the centre of the
    simplex by default) and the first action of the vector best there."""
    b = _centre(model) if b is None else np.asarray(b, dtype=float)
    lines = [f"h  vectors kept  policy trees (no pruning)  V_h{_belief_text(b)}  best first action there"]
    for h, (alphas, actions) in enumerate(steps, start=1):
        best = model.actions[actions[np.argmax(alphas @ b)]]
        lines.append(f"{h}  {len(alphas):12d}  {policy_tree_count(model, h):25,d}  {value(alphas, b):13.4f}  {best}")
    return "\n".join(lines)


def plot_horizons(model: DiscretePOMDP, steps: list[tuple[np.ndarray, np.ndarray]],
                  ylim: tuple[float, float] = (-30, 15)) -> plt.Figure:
    """One panel of :func:`plot_alpha_vectors` per horizon of
    :func:`apbi_lite.discrete.exact_horizons`, side by side on a shared value axis."""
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


def pbvi_grid_table(model: DiscretePOMDP, horizon: int, sizes: list[int]) -> str:
    """PBVI on ``n`` evenly spaced beliefs, for each n of ``sizes``, against exact value
    iteration: vectors kept, the gap (exact minus PBVI) at the centre and the largest
    on [0, 1], and whether PBVI is ever above the exact value."""
    _require_two_states(model)
    b0, everywhere = _centre(model), two_state_beliefs(np.linspace(0, 1, TABLE_GRID_POINTS))
    exact = exact_value_iteration(model, horizon)
    lines = [f"horizon {horizon}: exact value at {_belief_text(b0)} = {value(exact, b0):.4f}",
             f" |B|  vectors  gap at {_belief_text(b0)}  largest gap on [0, 1]  PBVI above exact anywhere?"]
    for n in sizes:
        approx = pbvi(model, two_state_beliefs(np.linspace(0, 1, n)), horizon)
        gaps = value_gap(exact, approx, everywhere)
        lines.append(f"{n:4d}  {len(approx):7d}  {value_gap(exact, approx, b0):17.4f}  {gaps.max():21.4f}"
                     f"  {'yes' if gaps.min() < 0 else 'no'}")
    return "\n".join(lines)


def pbvi_expansion_table(model: DiscretePOMDP, horizon: int, rounds: int) -> str:
    """PBVI on the beliefs that 0 .. ``rounds`` rounds of
    :func:`apbi_lite.discrete.expand_beliefs` reach from the centre: the set's size, the
    value and gap at the centre, the largest gap on [0, 1], and the points."""
    _require_two_states(model)
    b0, everywhere = _centre(model), two_state_beliefs(np.linspace(0, 1, TABLE_GRID_POINTS))
    exact = exact_value_iteration(model, horizon)
    lines = [f"rounds  |B|  V_{horizon} at {_belief_text(b0)}  gap there  largest gap on [0, 1]"
             f"   b({model.states[0]}) of the points"]
    for k in range(rounds + 1):
        points = expand_beliefs(model, b0, k)
        approx = pbvi(model, points, horizon)
        lines.append(f"{k:6d}  {len(points):3d}  {value(approx, b0):17.4f}  {value_gap(exact, approx, b0):9.4f}"
                     f"  {value_gap(exact, approx, everywhere).max():21.4f}"
                     f"   {np.array2string(points[:, 0], precision=3)}")
    return "\n".join(lines)


def gap_intervals(model: DiscretePOMDP, exact: np.ndarray, approx: np.ndarray,
                  tolerance: float = 1e-6) -> str:
    """Where on [0, 1] (in b(s_0), to the table grid's 0.001) an approximation is below
    the exact value by more than ``tolerance``, and where the gap is largest."""
    _require_two_states(model)
    p = np.linspace(0, 1, TABLE_GRID_POINTS)
    gaps = value_gap(exact, approx, two_state_beliefs(p))
    below = np.flatnonzero(gaps > tolerance)
    first = f"b({model.states[0]})"
    if not below.size:
        return f"no gap larger than {tolerance:g} anywhere on [0, 1]"
    runs = np.split(below, np.flatnonzero(np.diff(below) > 1) + 1)
    where = " and ".join(f"[{p[r[0]]:.3f}, {p[r[-1]]:.3f}]" for r in runs)
    k = int(np.argmax(gaps))
    return (f"below the exact value by more than {tolerance:g} for {first} in {where};"
            f" largest gap {gaps[k]:.4f} at {first} = {p[k]:.3f}")


def plot_pbvi_comparison(model: DiscretePOMDP, horizon: int, grid_size: int = 3, rounds: int = 3,
                         ylim: tuple[float, float] = (-10, 15)) -> plt.Figure:
    """Two panels of :func:`plot_point_based`: PBVI on ``grid_size`` evenly spaced beliefs,
    and on the beliefs ``rounds`` expansions reach from the centre."""
    _require_two_states(model)
    exact = exact_value_iteration(model, horizon)
    grid = two_state_beliefs(np.linspace(0, 1, grid_size))
    reached = expand_beliefs(model, _centre(model), rounds)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    plot_point_based(axes[0], model, exact, pbvi(model, grid, horizon), grid,
                     f"{grid_size} evenly spaced beliefs, horizon {horizon}")
    plot_point_based(axes[1], model, exact, pbvi(model, reached, horizon), reached,
                     f"{len(reached)} beliefs reached from {_belief_text(_centre(model))}, horizon {horizon}")
    axes[0].set_ylim(*ylim)
    for ax in axes:
        ax.legend(loc="lower center", fontsize="small")
    fig.tight_layout()
    return fig
