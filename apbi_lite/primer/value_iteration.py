"""Exact value iteration on a :class:`~apbi_lite.primer.model.DiscretePOMDP`: every
useful alpha-vector of V_t from those of V_{t-1} (incremental pruning, with Lark's filter
to drop the vectors that are best nowhere), and how many policy trees that avoids."""

from __future__ import annotations

import numpy as np

from .model import DiscretePOMDP, check_horizon, projections, value

#: An alpha-vector is kept only if it beats all others by more than this somewhere.
PRUNE_TOLERANCE = 1e-9


def _pointwise_undominated(alphas: np.ndarray) -> np.ndarray:
    """Indices of the vectors that no other vector beats (or equals) in every state."""
    kept: list[int] = []
    for i, alpha in enumerate(alphas):
        if kept and np.any(np.all(alphas[kept] >= alpha - PRUNE_TOLERANCE, axis=1)):
            continue
        kept = [k for k in kept if not np.all(alpha >= alphas[k] - PRUNE_TOLERANCE)] + [i]
    return np.array(kept, dtype=int)


def _witness(alpha: np.ndarray, others: np.ndarray) -> np.ndarray | None:
    """A belief where ``alpha`` beats every row of ``others`` by more than the tolerance,
    or None: the linear programme max delta s.t. b . (alpha - other) >= delta, b in the
    simplex. (scipy is imported here so that importing this module needs numpy only.)"""
    from scipy.optimize import linprog

    n = alpha.size
    cost = np.zeros(n + 1)
    cost[-1] = -1.0  # maximise delta
    upper = np.hstack([others - alpha, np.ones((len(others), 1))])
    simplex = np.hstack([np.ones(n), 0.0])[None]
    result = linprog(cost, A_ub=upper, b_ub=np.zeros(len(others)), A_eq=simplex, b_eq=[1.0],
                     bounds=[(0, 1)] * n + [(None, None)], method="highs")
    return result.x[:n] if result.status == 0 and -result.fun > PRUNE_TOLERANCE else None


def prune(alphas: np.ndarray) -> np.ndarray:
    """Indices of a parsimonious subset of ``alphas``: the same upper surface
    max_i alphas[i] . b, without the vectors that are best nowhere.

    Lark's filter: a vector with a witness belief (where it beats all kept vectors)
    shows that some vector is still missing, and the best one at that witness is kept.
    """
    candidates = list(_pointwise_undominated(alphas))
    kept: list[int] = []
    while candidates:
        if kept:
            witness = _witness(alphas[candidates[-1]], alphas[kept])
            if witness is None:
                candidates.pop()
                continue
        else:
            witness = np.full(alphas.shape[1], 1 / alphas.shape[1])
        best = max(candidates, key=lambda i: (alphas[i] @ witness, tuple(alphas[i])))
        kept.append(best)
        candidates.remove(best)
    return np.array(sorted(kept), dtype=int)


def exact_backup(model: DiscretePOMDP, alphas: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One step of exact value iteration: from the alpha-vectors of V_{t-1} to those of
    V_t, with the root action of each (the policy tree's first action).

    For each action a, every choice of a next vector per observation gives a vector
    R[:, a] + sum_o g[a, o, choice(o)]; the cross-sum over observations is pruned after
    each observation is added (incremental pruning), then once more over all actions.
    """
    g = projections(model, np.asarray(alphas, dtype=float))
    per_action: list[np.ndarray] = []
    action_of: list[np.ndarray] = []
    for a in range(len(model.actions)):
        cross = model.R[:, a][None]
        for o in range(len(model.observations)):
            cross = (cross[:, None, :] + g[a, o][None, :, :]).reshape(-1, len(model.states))
            cross = cross[prune(cross)]
        per_action.append(cross)
        action_of.append(np.full(len(cross), a))
    vectors, actions = np.vstack(per_action), np.concatenate(action_of)
    kept = prune(vectors)
    return vectors[kept], actions[kept]


def exact_horizons(model: DiscretePOMDP, horizon: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Exact value iteration from V_0 = 0, one :func:`exact_backup` per step: for
    h = 1 .. ``horizon``, the pruned alpha-vectors of V_h with their root actions."""
    steps, alphas = [], np.zeros((1, len(model.states)))
    for _ in range(check_horizon(horizon)):
        alphas, actions = exact_backup(model, alphas)
        steps.append((alphas, actions))
    return steps


def exact_value_iteration(model: DiscretePOMDP, horizon: int) -> np.ndarray:
    """The alpha-vectors of the optimal ``horizon``-step value function V_horizon
    (``horizon`` rewards, the last discounted by gamma**(horizon - 1)), pruned.
    Horizon 0 is the zero function."""
    steps = exact_horizons(model, horizon)
    return steps[-1][0] if steps else np.zeros((1, len(model.states)))


def policy_tree_count(model: DiscretePOMDP, horizon: int) -> int:
    """How many ``horizon``-step policy trees there are, |A| ** (number of nodes), with
    a tree branching |O| ways per step: what exact value iteration would face without
    pruning."""
    h, n_obs = check_horizon(horizon), len(model.observations)
    nodes = h if n_obs == 1 else (n_obs**h - 1) // (n_obs - 1)
    return len(model.actions) ** nodes


def value_gap(exact: np.ndarray, approx: np.ndarray, beliefs: np.ndarray) -> np.ndarray:
    """The exact value minus an approximation's (both alpha-vector sets) at ``beliefs``,
    rounded at 1e-9 so that float noise cannot print as -0.0000."""
    return np.asarray(np.round(value(exact, beliefs) - value(approx, beliefs), 9) + 0.0)
