"""Text tables for notebook 01 (the POMDP primer): the model's arrays, a belief history,
exact value iteration horizon by horizon, and PBVI against it. The ideas are in
:mod:`~apbi_lite.primer.model`, :mod:`~apbi_lite.primer.value_iteration` and
:mod:`~apbi_lite.primer.point_based`; this only computes and prints what the tables show.
"""

from __future__ import annotations

import numpy as np

from .model import DiscretePOMDP, require_two_states, two_state_beliefs, uniform_belief, value
from .point_based import belief_set_density, expand_beliefs, pbvi, pbvi_error_bound
from .value_iteration import exact_value_iteration, policy_tree_count, value_gap

#: How many evenly spaced beliefs "everywhere on [0, 1]" means in the tables.
TABLE_GRID_POINTS = 1001


def model_tables(model: DiscretePOMDP) -> str:
    """R[s, a], then T[a] and Z[a] for each action, as aligned text tables."""
    def table(title: str, rows: tuple[str, ...], columns: tuple[str, ...], array: np.ndarray) -> str:
        width = max(map(len, rows + columns)) + 1
        lines = [title, " " * width + "".join(f"{c:>{width}}" for c in columns)]
        lines += [f"{r:<{width}}" + "".join(f"{x:>{width}.4g}" for x in row) for r, row in zip(rows, array)]
        return "\n".join(lines)

    S, O = model.states, model.observations  # noqa: E741 - the paper's S and O (states, observations)
    parts = [table("R[s, a]  (reward)", S, model.actions, model.R)]
    for a, action in enumerate(model.actions):
        parts.append(table(f"T[{action}, s, s']  (next state)", S, S, model.T[a]))
        parts.append(table(f"Z[{action}, s', o]  (observation)", S, O, model.Z[a]))
    return "\n\n".join(parts) + f"\n\ngamma = {model.gamma}"


def belief_text(b: np.ndarray) -> str:
    return "(" + ", ".join(f"{x:g}" for x in b) + ")"


def history_table(model: DiscretePOMDP, history: list[tuple[str, str]], beliefs: np.ndarray,
                  probabilities: np.ndarray) -> str:
    """Each step of :func:`apbi_lite.primer.model.follow_history`: the action, what was
    heard, its probability Pr(o | a, b) and the first state's belief afterwards."""
    first = f"b({model.states[0]})"
    lines = [f"{'action':>10} {'heard':>10} {'Pr(o | a, b)':>13}   {first}",
             f"{'':>10} {'':>10} {'':>13}   {beliefs[0][0]:.4f}"]
    for (action, observation), p_o, b in zip(history, probabilities, beliefs[1:]):
        lines.append(f"{action:>10} {observation:>10} {p_o:13.4f}   {b[0]:.4f}")
    return "\n".join(lines)


def horizon_table(model: DiscretePOMDP, steps: list[tuple[np.ndarray, np.ndarray]],
                  b: np.ndarray | None = None) -> str:
    """Per horizon of :func:`apbi_lite.primer.value_iteration.exact_horizons`: the vectors kept, the
    policy trees there would be without pruning, the value at ``b`` (the centre of the
    simplex by default) and the first action of the vector best there."""
    b = uniform_belief(model) if b is None else np.asarray(b, dtype=float)
    lines = [f"h  vectors kept  policy trees (no pruning)  V_h{belief_text(b)}  best first action there"]
    for h, (alphas, actions) in enumerate(steps, start=1):
        best = model.actions[actions[np.argmax(alphas @ b)]]
        lines.append(f"{h}  {len(alphas):12d}  {policy_tree_count(model, h):25,d}  {value(alphas, b):13.4f}  {best}")
    return "\n".join(lines)


def pbvi_grid_table(model: DiscretePOMDP, horizon: int, sizes: list[int]) -> str:
    """PBVI on ``n`` evenly spaced beliefs, for each n of ``sizes``, against exact value
    iteration: vectors kept, the gap (exact minus PBVI) at the centre and the largest
    on [0, 1], the set's density epsilon_B and PBVI's error bound for it
    (:func:`~apbi_lite.primer.point_based.pbvi_error_bound`), and whether PBVI is ever above
    the exact value."""
    require_two_states(model)
    b0, everywhere = uniform_belief(model), two_state_beliefs(np.linspace(0, 1, TABLE_GRID_POINTS))
    exact = exact_value_iteration(model, horizon)
    lines = [f"horizon {horizon}: exact value at {belief_text(b0)} = {value(exact, b0):.4f}",
             f" |B|  vectors  gap at {belief_text(b0)}  largest gap on [0, 1]  eps_B  bound  "
             "PBVI above exact anywhere?"]
    for n in sizes:
        points = two_state_beliefs(np.linspace(0, 1, n))
        approx = pbvi(model, points, horizon)
        gaps = value_gap(exact, approx, everywhere)
        lines.append(f"{n:4d}  {len(approx):7d}  {value_gap(exact, approx, b0):17.4f}  {gaps.max():21.4f}"
                     f"  {belief_set_density(points):5.3f}  {pbvi_error_bound(model, points):5.0f}"
                     f"  {'yes' if gaps.min() < 0 else 'no'}")
    return "\n".join(lines)


def pbvi_expansion_table(model: DiscretePOMDP, horizon: int, rounds: int) -> str:
    """PBVI on the beliefs that 0 .. ``rounds`` rounds of
    :func:`apbi_lite.primer.point_based.expand_beliefs` reach from the centre: the set's size, the
    value and gap at the centre, the largest gap on [0, 1], the set's density epsilon_B
    and PBVI's error bound for it, and the points."""
    require_two_states(model)
    b0, everywhere = uniform_belief(model), two_state_beliefs(np.linspace(0, 1, TABLE_GRID_POINTS))
    exact = exact_value_iteration(model, horizon)
    lines = [f"rounds  |B|  V_{horizon} at {belief_text(b0)}  gap there  largest gap on [0, 1]  eps_B  bound"
             f"   b({model.states[0]}) of the points"]
    for k in range(rounds + 1):
        points = expand_beliefs(model, b0, k)
        approx = pbvi(model, points, horizon)
        lines.append(f"{k:6d}  {len(points):3d}  {value(approx, b0):17.4f}  {value_gap(exact, approx, b0):9.4f}"
                     f"  {value_gap(exact, approx, everywhere).max():21.4f}"
                     f"  {belief_set_density(points):5.3f}  {pbvi_error_bound(model, points):5.0f}"
                     f"   {np.array2string(points[:, 0], precision=3)}")
    return "\n".join(lines)


def gap_intervals(model: DiscretePOMDP, exact: np.ndarray, approx: np.ndarray,
                  tolerance: float = 1e-6) -> str:
    """Where on [0, 1] (in b(s_0), to the table grid's 0.001) an approximation is below
    the exact value by more than ``tolerance``, and where the gap is largest."""
    require_two_states(model)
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
