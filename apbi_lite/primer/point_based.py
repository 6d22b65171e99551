"""Point-based value iteration on a :class:`~apbi_lite.primer.model.DiscretePOMDP`:
PBVI (Pineau, Gordon & Thrun 2003), which backs up only at a finite set of beliefs, with
its belief-set expansion and error bound, and Perseus (Spaan & Vlassis 2005), its
randomized form, whose stage and loop also solve notebook 08's continuous corridor."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..ties import first_best, reaches
from .model import (
    SUM_TOLERANCE,
    DiscretePOMDP,
    belief_update,
    check_horizon,
    observation_probabilities,
    projections,
    require_two_states,
    two_state_beliefs,
    uniform_belief,
    value,
)
from .value_iteration import exact_value_iteration


def point_backup(model: DiscretePOMDP, alphas: np.ndarray,
                 beliefs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One PBVI backup (Pineau et al. 2003): for each belief b only the best backed-up
    vector at b, built by choosing, per action a and observation o, the old vector best
    at the successor belief b^a_o (not at b), then the action whose vector is best at b.
    At most one vector per belief (duplicates removed), with its root action.

    The choice is made on the projections g[a, o, i] (:func:`projections`): since
    g[a, o, i] . b = gamma Pr(o | a, b) alpha_i . b^a_o, the vector that maximises the
    left side is the one best at b^a_o whenever Pr(o | a, b) > 0 (and when it is 0 the
    choice does not change the value at b)."""
    beliefs = model.check_beliefs(beliefs, "beliefs").reshape(-1, len(model.states))
    g = projections(model, np.asarray(alphas, dtype=float))
    choice = first_best(np.einsum("aois,ns->naoi", g, beliefs))  # (n, a, o)
    best_next = np.take_along_axis(g[None], choice[..., None, None], axis=3)[..., 0, :]
    per_action = model.R.T[None] + best_next.sum(axis=2)  # (n, a, s)
    root = first_best(np.einsum("nas,ns->na", per_action, beliefs), axis=1)
    vectors = per_action[np.arange(len(beliefs)), root]
    _, first = np.unique(vectors, axis=0, return_index=True)
    first = np.sort(first)
    return vectors[first], root[first]


def expand_beliefs(model: DiscretePOMDP, beliefs: np.ndarray, rounds: int = 1) -> np.ndarray:
    """PBVI's belief-set expansion, made deterministic: each round, every belief adds the
    one successor b_o^a (over all actions and possible observations) that lies farthest,
    in L1 distance, from the set so far, if it is not already in it. So the set grows
    into the beliefs reachable from where it started, at most doubling per round."""
    points = list(model.check_beliefs(beliefs, "beliefs").reshape(-1, len(model.states)))
    for _ in range(rounds):
        for b in list(points):
            successors = [belief_update(model, b, a, o)
                          for a in range(len(model.actions))
                          for o, p in enumerate(observation_probabilities(model, b, a)) if p > 0]
            distance = [np.abs(np.array(points) - s).sum(axis=1).min() for s in successors]
            if max(distance) > SUM_TOLERANCE:
                points.append(successors[int(first_best(distance))])
    return np.array(points)


def pbvi(model: DiscretePOMDP, beliefs: np.ndarray, horizon: int, expansions: int = 0) -> np.ndarray:
    """Point-based value iteration: ``horizon`` point backups at the belief set, starting
    from the zero function, after ``expansions`` rounds of :func:`expand_beliefs`.

    Every vector returned is the value of a real ``horizon``-step policy, so the value
    is a lower bound on the exact one everywhere, and equals it at a belief whose
    reachable successors the set covers.
    """
    points = expand_beliefs(model, beliefs, expansions)
    alphas = np.zeros((1, len(model.states)))
    for _ in range(check_horizon(horizon)):
        alphas, _ = point_backup(model, alphas, points)
    return alphas


def perseus_stage(old_values: np.ndarray, backup: Callable[[int], tuple[Any, np.ndarray]],
                  keep: Callable[[int], tuple[Any, np.ndarray]],
                  rng: np.random.Generator) -> tuple[list[Any], np.ndarray, int]:
    """One stage of Perseus (Spaan & Vlassis 2005), for any representation of alphas.

    ``old_values[n]`` is V_n at belief n. Until every belief is improved: back up a
    random belief n not yet improved (``backup(n)`` gives the new alpha and its values at
    every belief); if that lowers the value at n, take the old alpha best at n instead
    (``keep(n)``, same shape); then every belief whose value under the new set reaches
    its old value counts as improved. "Lowers" and "reaches" allow
    :data:`apbi_lite.ties.TIE_TOLERANCE` (:func:`~apbi_lite.ties.reaches`), so that which
    beliefs are left, and so the random order, does not hang on rounding. Returns the new
    alphas (the set of V_{n+1}), the values of V_{n+1} at the beliefs, which are never
    below ``old_values`` by more than that (the keep rule's doing, not the backup's), and
    how many backups were rejected for the old alpha."""
    new_values = np.full(len(old_values), -np.inf)
    alphas: list[Any] = []
    todo = np.ones(len(old_values), dtype=bool)
    rejected = 0
    while todo.any():
        n = int(rng.choice(np.flatnonzero(todo)))
        alpha, values = backup(n)
        if not reaches(values[n], old_values[n]):
            alpha, values = keep(n)
            rejected += 1
        alphas.append(alpha)
        new_values = np.maximum(new_values, values)
        todo &= ~reaches(new_values, old_values)
        todo[n] = False  # even if recomputing the old alpha's value there rounded it down
    return alphas, new_values, rejected


@dataclass(frozen=True)
class StageRecord:
    """What a Perseus loop did stage by stage: the mean value over the belief set before
    the first stage and after each (``mean_values``, one longer than ``rejected``), the
    backups each stage rejected for the old alpha, the largest change of value at a
    belief in the last stage, and whether that fell below the tolerance (``converged``)."""

    mean_values: np.ndarray
    rejected: np.ndarray
    last_change: float
    converged: bool

    @property
    def stages(self) -> int:
        """The stages the loop ran."""
        return len(self.rejected)


def perseus_loop(stage: Callable[[Any, np.ndarray], tuple[Any, np.ndarray, int]], start: Any,
                 values: np.ndarray, max_stages: int, tolerance: float | None,
                 progress: Callable[[int, Any], None] | None = None) -> tuple[Any, StageRecord]:
    """Perseus's outer loop, for any representation of alphas: ``stage(current, values)``
    (one :func:`perseus_stage`) gives the next value function, its values at the beliefs
    and its rejected backups. Stop when the largest change of value at a belief in a stage
    is below ``tolerance`` (None or 0: never early), or after ``max_stages``. A stage that
    rejects every backup changes no value and so stops the loop too, although the next
    stage, from the smaller set it kept, may differ. ``progress(stage,
    current)`` after each stage. Returns the last value function and the record."""
    current, means, rejected = start, [float(values.mean())], []
    change, converged = np.inf, False
    for n in range(max_stages):
        current, new_values, r = stage(current, values)
        change = float(np.max(np.abs(new_values - values)))
        values = new_values
        means.append(float(values.mean()))
        rejected.append(r)
        if progress:
            progress(n + 1, current)
        if tolerance is not None and change < tolerance:
            converged = True
            break
    return current, StageRecord(np.array(means), np.array(rejected, dtype=int), change, converged)


def _backups_at(model: DiscretePOMDP, alphas: np.ndarray, beliefs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The point backup of :func:`point_backup` at every belief (one vector and root action
    per belief, duplicates kept), by matrix products so that hundreds of states stay fast."""
    nA, nO = len(model.actions), len(model.observations)
    g = np.stack([np.stack([model.T[a] @ (model.Z[a, :, o][:, None] * alphas.T) for o in range(nO)])
                  for a in range(nA)]).transpose(0, 1, 3, 2) * model.gamma  # (a, o, i, s)
    scores = (beliefs @ g.reshape(-1, len(model.states)).T).reshape(len(beliefs), nA, nO, len(alphas))
    choice = first_best(scores)  # (n, a, o)
    q = beliefs @ model.R + np.take_along_axis(scores, choice[..., None], axis=3)[..., 0].sum(axis=2)  # (n, a)
    root = first_best(q, axis=1)
    # only the root action's vector is built: R(., a) + sum_o g[a, o, choice[n, a, o]]
    picked = g[root[:, None], np.arange(nO)[None, :], choice[np.arange(len(beliefs)), root]]  # (n, o, s)
    return model.R.T[root] + picked.sum(axis=1), root


def _perseus_stage_discrete(model: DiscretePOMDP, alphas: np.ndarray, actions: np.ndarray, beliefs: np.ndarray,
                            values: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                                                   int]:
    """One :func:`perseus_stage` with alpha-vectors: every belief's backup is computed at
    once (they all depend on the old set only), the stage then picks among them."""
    vectors, roots = _backups_at(model, alphas, beliefs)
    table = beliefs @ vectors.T  # table[m, n]: the backup at belief n, valued at belief m
    old = beliefs @ alphas.T

    def keep(n: int) -> tuple[tuple[np.ndarray, int], np.ndarray]:
        j = int(first_best(old[n]))
        return (alphas[j], int(actions[j])), old[:, j]

    chosen, values, rejected = perseus_stage(values, lambda n: ((vectors[n], int(roots[n])), table[:, n]), keep, rng)
    return np.array([c[0] for c in chosen]), np.array([c[1] for c in chosen]), values, rejected


def perseus_run(model: DiscretePOMDP, beliefs: np.ndarray, max_stages: int, tolerance: float | None = None,
                seed: int = 0, progress: Callable[[int, int], None] | None = None
                ) -> tuple[np.ndarray, np.ndarray, StageRecord]:
    """Perseus, randomized point-based value iteration (Spaan & Vlassis 2005): stages of
    :func:`perseus_stage` over ``beliefs`` from the lower bound alpha_0 = min R / (1 - gamma)
    everywhere, until the largest change of value at a belief in a stage is below
    ``tolerance`` or for ``max_stages`` (:func:`perseus_loop`). Each stage backs up only as
    many beliefs as it takes to improve all of them, so the value at every belief never
    decreases. Returns the alpha-vectors, the action of each and the stages' record;
    ``progress(stage, max_stages)`` is called after each stage."""
    beliefs = model.check_beliefs(beliefs, "beliefs").reshape(-1, len(model.states))
    rng = np.random.default_rng(seed)
    start = (np.full((1, len(model.states)), model.R.min() / (1 - model.gamma)), np.zeros(1, dtype=int))
    stages = check_horizon(max_stages, "iterations")

    def stage(current: tuple[np.ndarray, np.ndarray], values: np.ndarray):
        alphas, actions, values, rejected = _perseus_stage_discrete(model, *current, beliefs, values, rng)
        return (alphas, actions), values, rejected

    (alphas, actions), record = perseus_loop(stage, start, value(start[0], beliefs), stages, tolerance,
                                             progress and (lambda n, _: progress(n, stages)))
    return alphas, actions, record


def perseus(model: DiscretePOMDP, beliefs: np.ndarray, iterations: int, seed: int = 0,
            progress: Callable[[int, int], None] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """:func:`perseus_run` for exactly ``iterations`` stages: the alpha-vectors and their actions."""
    alphas, actions, _ = perseus_run(model, beliefs, iterations, None, seed, progress)
    return alphas, actions


def belief_set_density(beliefs: np.ndarray) -> float:
    """epsilon_B of PBVI's error bound for a two-state model: the largest L1 distance
    from any belief of the simplex to the nearest belief of ``beliefs``,
    max_{b'} min_{b in B} ||b - b'||_1. With beliefs (p, 1 - p) the L1 distance is
    2 |p - p'|, so it is the widest gap between consecutive p's (the farthest belief sits
    mid-gap) or twice the distance from an end of [0, 1] to the nearest p."""
    array = np.asarray(beliefs, dtype=float)
    if array.ndim != 2 or array.shape[1] != 2:
        raise InputError("beliefs", f"shape {array.shape}, expected (n, 2): the density is computed for two states")
    p = np.sort(array[:, 0])
    return float(max(2 * p[0], 2 * (1 - p[-1]), np.diff(p).max(initial=0.0)))


def pbvi_error_bound(model: DiscretePOMDP, beliefs: np.ndarray) -> float:
    """PBVI's error bound (Pineau, Gordon & Thrun 2003, Theorem 1): for any horizon,
    ||V^B - V*||_inf <= (R_max - R_min) epsilon_B / (1 - gamma)^2, with epsilon_B the
    density of the belief set (:func:`belief_set_density`). Infinite for gamma = 1."""
    require_two_states(model)
    spread = float(model.R.max() - model.R.min())
    return spread * belief_set_density(beliefs) / (1 - model.gamma) ** 2 if model.gamma < 1 else float("inf")


@dataclass(frozen=True)
class PBVIComparison:
    """PBVI on an even grid of beliefs and on the beliefs that expansions reach from the
    centre of the simplex, each beside exact value iteration at the same horizon."""

    horizon: int
    exact: np.ndarray
    grid: np.ndarray
    grid_alphas: np.ndarray
    reached: np.ndarray
    reached_alphas: np.ndarray


def pbvi_comparison(model: DiscretePOMDP, horizon: int, grid_size: int = 3, rounds: int = 3) -> PBVIComparison:
    """PBVI on ``grid_size`` evenly spaced beliefs and on what ``rounds`` expansions reach
    from the centre, with the exact alpha-vectors they approximate."""
    require_two_states(model)
    grid = two_state_beliefs(np.linspace(0, 1, grid_size))
    reached = expand_beliefs(model, uniform_belief(model), rounds)
    return PBVIComparison(horizon, exact_value_iteration(model, horizon), grid, pbvi(model, grid, horizon), reached,
                          pbvi(model, reached, horizon))
