"""A small discrete POMDP, the Tiger problem, and the two classic ways of solving it.

This is the ground the paper stands on (section 2.1): a tuple <S, A, T, R, Z, O>, a
belief b over S updated by Bayes' rule, and the t-step value

    V(b, a) = sum_s b(s) R(s, a) + gamma * sum_o Pr(o | a, b) V*_{t-1}(b_o^a),

which is piecewise linear and convex in b: the maximum of alpha-vectors, one per t-step
policy tree. Exact value iteration builds every useful alpha-vector; point-based value
iteration (PBVI, Pineau et al. 2003) backs up only at a finite set of beliefs, which is
the idea APBI carries over to continuous states (section 4.3). Perseus (Spaan & Vlassis
2005), its randomized form, solves the grids of notebook 08's corridor.

Array conventions (indices a: action, s: state, s2: next state, o: observation):
``T[a, s, s2] = Pr(s2 | s, a)``, ``Z[a, s2, o] = Pr(o | s2, a)``, ``R[s, a]``.
Alpha-vectors are the rows of a (k, |S|) array; the value at b is ``max_i alphas[i] @ b``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..ties import first_best, reaches

#: How far a probability row may be from summing to 1 and still count as a distribution.
SUM_TOLERANCE = 1e-9
#: An alpha-vector is kept only if it beats all others by more than this somewhere.
PRUNE_TOLERANCE = 1e-9


def _field(name: str, index: tuple[int, ...]) -> str:
    return f"{name}[{', '.join(str(int(i)) for i in index)}]" if index else name


def _check_finite(name: str, array: np.ndarray) -> None:
    bad = np.argwhere(~np.isfinite(array))
    if bad.size:
        index = tuple(bad[0])
        raise InputError(_field(name, index), f"{array[index]} is not a finite number")


def _check_distributions(name: str, array: np.ndarray) -> None:
    """Raise InputError unless every row along the last axis of ``array`` is a
    probability distribution: the message names the array and the offending index."""
    _check_finite(name, array)
    bad = np.argwhere(array < 0)
    if bad.size:
        index = tuple(bad[0])
        raise InputError(_field(name, index), f"probability {array[index]:.12g} is negative")
    sums = array.sum(axis=-1)
    off = np.abs(sums - 1) > SUM_TOLERANCE
    if np.any(off):
        index = tuple(np.argwhere(off)[0]) if off.ndim else ()
        what = "row sums" if index else "sums"
        raise InputError(_field(name, index), f"{what} to {sums[index]:.12g}, not 1")


def _check_shape(name: str, array: np.ndarray, expected: tuple[int, ...], meaning: str) -> None:
    if array.shape != expected:
        raise InputError(name, f"shape {array.shape}, expected {expected} = ({meaning})")


@dataclass(frozen=True)
class DiscretePOMDP:
    """The tuple <S, A, T, R, Z, O> of section 2.1 with a discount ``gamma``, as arrays.

    Checked on construction (shapes, probability rows, 0 < gamma <= 1; gamma = 1 is fine
    for the finite horizons solved here) and read-only afterwards, so a model that exists
    is a valid one.
    """

    states: tuple[str, ...]
    actions: tuple[str, ...]
    observations: tuple[str, ...]
    T: np.ndarray
    Z: np.ndarray
    R: np.ndarray
    gamma: float

    def __post_init__(self) -> None:
        for name in ("states", "actions", "observations"):
            names = tuple(getattr(self, name))
            if not names or len(set(names)) != len(names):
                raise InputError(name, f"need distinct names, got {names}")
            object.__setattr__(self, name, names)
        nS, nA, nO = len(self.states), len(self.actions), len(self.observations)
        arrays = {"T": ((nA, nS, nS), "actions, states, states"),
                  "Z": ((nA, nS, nO), "actions, states, observations"),
                  "R": ((nS, nA), "states, actions")}
        for name, (shape, meaning) in arrays.items():
            array = np.array(getattr(self, name), dtype=float)
            _check_shape(name, array, shape, meaning)
            array.setflags(write=False)
            object.__setattr__(self, name, array)
        _check_distributions("T", self.T)
        _check_distributions("Z", self.Z)
        _check_finite("R", self.R)
        if not 0 < self.gamma <= 1:
            raise InputError("gamma", f"{self.gamma} is not in (0, 1]")
        object.__setattr__(self, "gamma", float(self.gamma))

    def action_index(self, action: int | str) -> int:
        """The index of ``action``, given by index or by name."""
        return _index(self.actions, action, "action")

    def observation_index(self, observation: int | str) -> int:
        """The index of ``observation``, given by index or by name."""
        return _index(self.observations, observation, "observation")

    def check_beliefs(self, beliefs: np.ndarray, name: str = "b") -> np.ndarray:
        """``beliefs`` as a float array, one belief (|S|,) or a stack of them (n, |S|),
        after checking that each lies on the probability simplex over the states."""
        array = np.array(beliefs, dtype=float)
        if array.ndim not in (1, 2) or array.shape[-1] != len(self.states):
            raise InputError(name, f"shape {array.shape}, expected (n, {len(self.states)}) or "
                                   f"({len(self.states)},) = ([beliefs,] states)")
        _check_distributions(name, array)
        return array


def _index(names: tuple[str, ...], key: int | str, field: str) -> int:
    if isinstance(key, str):
        if key not in names:
            raise InputError(field, f"{key!r} is not one of {', '.join(names)}")
        return names.index(key)
    if not 0 <= key < len(names):
        raise InputError(field, f"index {key} is outside 0..{len(names) - 1}")
    return int(key)


def tiger(gamma: float = 0.95) -> DiscretePOMDP:
    """The Tiger problem (Kaelbling, Littman & Cassandra 1998).

    A tiger is behind the left or the right door. Listening costs 1 and reports the
    tiger's side correctly with probability 0.85; opening the tiger's door costs 100,
    the other door pays 10, and either opening resets the tiger to a random side (the
    observation after opening carries no information).
    """
    noise = 0.15  # hearing the tiger on the wrong side
    keep, reset = np.eye(2), np.full((2, 2), 0.5)
    hear = np.array([[1 - noise, noise],
                     [noise, 1 - noise]])
    return DiscretePOMDP(
        states=("tiger-left", "tiger-right"),
        actions=("open-left", "open-right", "listen"),
        observations=("hear-left", "hear-right"),
        T=np.stack([reset, reset, keep]),
        Z=np.stack([reset, reset, hear]),
        R=np.array([[-100.0, 10.0, -1.0],    # tiger-left:  open-left, open-right, listen
                    [10.0, -100.0, -1.0]]),  # tiger-right
        gamma=gamma,
    )


def observation_probabilities(model: DiscretePOMDP, b: np.ndarray, action: int | str) -> np.ndarray:
    """Pr(o | b, a) for every observation o: predict the next state, then observe it."""
    a = model.action_index(action)
    return model.check_beliefs(b) @ model.T[a] @ model.Z[a]


def belief_update(model: DiscretePOMDP, b: np.ndarray, action: int | str,
                  observation: int | str) -> np.ndarray:
    """Bayes' rule: b_o^a(s2) is proportional to Z[a, s2, o] * sum_s T[a, s, s2] b(s).

    Raises InputError if ``observation`` cannot follow ``action`` from ``b``.
    """
    a, o = model.action_index(action), model.observation_index(observation)
    unnormalised = (model.check_beliefs(b) @ model.T[a]) * model.Z[a, :, o]
    total = unnormalised.sum()
    if total <= 0:
        raise InputError("observation", f"{model.observations[o]!r} has probability 0 after "
                                        f"{model.actions[a]!r} from this belief")
    return unnormalised / total


def two_state_beliefs(p: float | np.ndarray) -> np.ndarray:
    """The beliefs (p, 1 - p) of a two-state model, one row per value of ``p``:
    the points of the simplex, parametrised by the first state's probability."""
    p = np.atleast_1d(np.asarray(p, dtype=float))
    return np.stack([p, 1 - p], axis=-1)


def follow_history(model: DiscretePOMDP, b: np.ndarray,
                   history: list[tuple[int | str, int | str]]) -> tuple[np.ndarray, np.ndarray]:
    """The beliefs along ``history``, a list of (action, observation) pairs, starting
    from ``b`` (k + 1 rows for k steps), and Pr(o | a, b) of each step's observation
    from the belief before it (k values)."""
    beliefs, probabilities = [model.check_beliefs(b)], []
    for action, observation in history:
        o = model.observation_index(observation)
        probabilities.append(observation_probabilities(model, beliefs[-1], action)[o])
        beliefs.append(belief_update(model, beliefs[-1], action, o))
    return np.array(beliefs), np.array(probabilities)


def value(alphas: np.ndarray, beliefs: np.ndarray) -> np.ndarray:
    """The value max_i alphas[i] . b at each belief: a 0-d array for one belief, one
    value per row for a stack."""
    return np.asarray(np.max(np.asarray(beliefs, dtype=float) @ np.asarray(alphas).T, axis=-1))


def _projections(model: DiscretePOMDP, alphas: np.ndarray) -> np.ndarray:
    """g[a, o, i, s] = gamma * sum_s2 T[a, s, s2] Z[a, s2, o] alphas[i, s2]: what following
    vector i after action a and observation o is worth from state s, discounted."""
    return model.gamma * np.einsum("ast,ato,it->aois", model.T, model.Z, alphas)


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
    g = _projections(model, np.asarray(alphas, dtype=float))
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
    for _ in range(_check_horizon(horizon)):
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
    h, n_obs = _check_horizon(horizon), len(model.observations)
    nodes = h if n_obs == 1 else (n_obs**h - 1) // (n_obs - 1)
    return len(model.actions) ** nodes


def value_gap(exact: np.ndarray, approx: np.ndarray, beliefs: np.ndarray) -> np.ndarray:
    """The exact value minus an approximation's (both alpha-vector sets) at ``beliefs``,
    rounded at 1e-9 so that float noise cannot print as -0.0000."""
    return np.asarray(np.round(value(exact, beliefs) - value(approx, beliefs), 9) + 0.0)


def point_backup(model: DiscretePOMDP, alphas: np.ndarray,
                 beliefs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One PBVI backup (Pineau et al. 2003): for each belief b only the best backed-up
    vector at b, built by choosing, per action a and observation o, the old vector best
    at the successor belief b^a_o (not at b), then the action whose vector is best at b.
    At most one vector per belief (duplicates removed), with its root action.

    The choice is made on the projections g[a, o, i] (:func:`_projections`): since
    g[a, o, i] . b = gamma Pr(o | a, b) alpha_i . b^a_o, the vector that maximises the
    left side is the one best at b^a_o whenever Pr(o | a, b) > 0 (and when it is 0 the
    choice does not change the value at b)."""
    beliefs = model.check_beliefs(beliefs, "beliefs").reshape(-1, len(model.states))
    g = _projections(model, np.asarray(alphas, dtype=float))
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
    for _ in range(_check_horizon(horizon)):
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
    stages = _check_horizon(max_stages, "iterations")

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


def _check_horizon(horizon: int, field: str = "horizon") -> int:
    if isinstance(horizon, bool) or not isinstance(horizon, (int, np.integer)) or horizon < 0:
        raise InputError(field, f"must be a non-negative integer, got {horizon!r}")
    return int(horizon)


def require_two_states(model: DiscretePOMDP) -> None:
    """The primer's figures and tables draw beliefs as one number, b(s_0): two states."""
    if len(model.states) != 2:
        raise InputError("model", f"these plots draw two states, not {len(model.states)}")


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


def uniform_belief(model: DiscretePOMDP) -> np.ndarray:
    """The centre of the simplex: every state equally likely."""
    return np.full(len(model.states), 1 / len(model.states))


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
