"""Drawing and printing for notebook 01 (the POMDP primer): two-state beliefs on the
simplex, alpha-vectors as lines over b(s_0), and the model's arrays as labelled tables.
The ideas are in :mod:`apbi_lite.discrete`; this is only how they are shown."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .discrete import DiscretePOMDP, value
from .errors import InputError

#: One colour per action index, the same in every figure.
ACTION_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:orange")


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
    p = np.linspace(0, 1, 401)
    beliefs = np.stack([p, 1 - p], axis=1)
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
    p = np.linspace(0, 1, 401)
    grid = np.stack([p, 1 - p], axis=1)
    beliefs = np.asarray(beliefs).reshape(-1, 2)
    ax.plot(p, value(exact, grid), color="black", lw=2.5, label="exact value")
    ax.plot(p, value(point_based, grid), color="tab:orange", lw=1.8, ls="--",
            label=f"PBVI, {len(point_based)} vectors")
    ax.scatter(beliefs[:, 0], value(point_based, beliefs), color="tab:orange", edgecolor="black", zorder=3,
               label=f"{len(beliefs)} belief points")
    ax.set(xlabel=f"b({model.states[0]})", ylabel="expected discounted reward", title=title)
    ax.grid(alpha=0.3)
