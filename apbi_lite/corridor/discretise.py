"""The corridor on a grid, as the primer's :class:`~apbi_lite.primer.model.DiscretePOMDP`:
the cross-check for the continuous solver.

n evenly spaced states over the bounds (the ends included). Each function is evaluated
on the grid and normalised: T[a, i, :] is proportional to N(s_j; s_i + shift_a,
variance_a) (computed in log space, so a row near a wall, whose Gaussian lies mostly
beyond it, puts its mass on the states by the wall: the robot stops there), Z[a, j, :]
is p(o | s_j) divided by its sum over o, R[j, a] = r_a(s_j). The spacing must stay well
below the transition's standard deviation (0.22 on the corridor: 400 points give 0.1).
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..primer.model import DiscretePOMDP
from .mixtures import Mixture, density
from .model import Corridor

#: Grid points by default.
GRID_POINTS = 400


def grid(model: Corridor, points: int = GRID_POINTS) -> np.ndarray:
    """The grid's states, ``points`` of them from one end to the other."""
    if isinstance(points, bool) or not isinstance(points, (int, np.integer)) or points < 2:
        raise InputError("points", f"must be a whole number of at least 2, got {points!r}")
    return np.linspace(*model.bounds, int(points))


def grid_model(model: Corridor, points: int = GRID_POINTS) -> DiscretePOMDP:
    """The corridor discretised on :func:`grid` (states named by their position)."""
    s = grid(model, points)
    log_t = np.stack([-(s[None, :] - s[:, None] - shift) ** 2 / (2 * var)
                      for shift, var in zip(model.shifts, model.transition_variances)])
    t = np.exp(log_t - log_t.max(axis=2, keepdims=True))
    z = model.observation_likelihoods(s).T
    z = np.broadcast_to(z / z.sum(axis=1, keepdims=True), (len(model.actions), *z.shape))
    r = np.stack([density(reward, s) for reward in model.rewards], axis=1)
    return DiscretePOMDP(states=tuple(f"{x:.6g}" for x in s), actions=model.actions, observations=model.observations,
                         T=t / t.sum(axis=2, keepdims=True), Z=z, R=r, gamma=model.gamma)


def grid_beliefs(beliefs: Mixture, s: np.ndarray) -> np.ndarray:
    """Mixture beliefs (one, or a set (N, Kb)) as distributions on the grid ``s``: the
    density at each state, normalised (mass beyond the ends is dropped)."""
    p = np.maximum(density(beliefs, s), 0.0)
    return p / p.sum(axis=-1, keepdims=True)


def open_grid_model(model: Corridor, margin: float, points: int,
                    leak: bool = False) -> tuple[np.ndarray, DiscretePOMDP]:
    """The corridor as the continuous backup sees it, on a grid of ``points`` over the
    bounds widened by ``margin`` on each side: no walls inside that span (the transition is
    renormalised only at its ends), observations normalised where any is likely (uniform
    beyond). With ``leak``, also the continuous backup's loss where sum_o p(o | s) < 1:
    from s the robot reaches s' with probability T(s, s') c(s'), c = sum_o p(o | s') capped
    at 1, and otherwise an absorbing state of reward 0 (the last state). Returns the grid
    (without that state) and the model; used to ask whether the walls or that loss explain
    the two solvers' value gap."""
    lo, hi = model.bounds
    s = np.linspace(lo - margin, hi + margin, int(points))
    t = np.stack([np.exp(-(s[None, :] - s[:, None] - shift) ** 2 / (2 * var))
                  for shift, var in zip(model.shifts, model.transition_variances)])
    t /= t.sum(axis=2, keepdims=True)
    likelihoods = model.observation_likelihoods(s).T
    coverage = likelihoods.sum(axis=1)
    z = np.where(coverage[:, None] > 1e-12, likelihoods / np.maximum(coverage, 1e-300)[:, None],
                 1 / len(model.observations))
    kept = np.minimum(coverage, 1.0) if leak else np.ones(len(s))
    n = len(s)
    T = np.zeros((len(model.actions), n + 1, n + 1))
    T[:, :n, :n], T[:, :n, n], T[:, n, n] = t * kept, (t * (1 - kept)).sum(axis=2), 1.0
    Z = np.vstack([z, np.full((1, len(model.observations)), 1 / len(model.observations))])
    R = np.zeros((n + 1, len(model.actions)))
    R[:n] = np.stack([density(reward, s) for reward in model.rewards], axis=1)
    return s, DiscretePOMDP(states=tuple(f"{x:.6g}" for x in s) + ("lost",), actions=model.actions,
                            observations=model.observations, T=T,
                            Z=np.broadcast_to(Z, (len(model.actions), *Z.shape)), R=R, gamma=model.gamma)
