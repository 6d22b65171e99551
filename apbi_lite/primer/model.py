"""A small discrete POMDP and its beliefs: the model, the Tiger problem, Bayes' rule.

This is the ground the paper stands on (section 2.1): a tuple <S, A, T, R, Z, O> and a
belief b over S updated by Bayes' rule. The t-step value

    V(b, a) = sum_s b(s) R(s, a) + gamma * sum_o Pr(o | a, b) V*_{t-1}(b_o^a)

is piecewise linear and convex in b: the maximum of alpha-vectors, one per t-step policy
tree (:func:`value`). :mod:`~apbi_lite.primer.value_iteration` builds every useful
alpha-vector; :mod:`~apbi_lite.primer.point_based` backs up only at a finite set of
beliefs, the idea APBI carries over to continuous states (section 4.3).

Array conventions (indices a: action, s: state, s2: next state, o: observation):
``T[a, s, s2] = Pr(s2 | s, a)``, ``Z[a, s2, o] = Pr(o | s2, a)``, ``R[s, a]``.
Alpha-vectors are the rows of a (k, |S|) array; the value at b is ``max_i alphas[i] @ b``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError

#: How far a probability row may be from summing to 1 and still count as a distribution.
SUM_TOLERANCE = 1e-9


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


def projections(model: DiscretePOMDP, alphas: np.ndarray) -> np.ndarray:
    """g[a, o, i, s] = gamma * sum_s2 T[a, s, s2] Z[a, s2, o] alphas[i, s2]: what following
    vector i after action a and observation o is worth from state s, discounted."""
    return model.gamma * np.einsum("ast,ato,it->aois", model.T, model.Z, alphas)


def uniform_belief(model: DiscretePOMDP) -> np.ndarray:
    """The centre of the simplex: every state equally likely."""
    return np.full(len(model.states), 1 / len(model.states))


def require_two_states(model: DiscretePOMDP) -> None:
    """The primer's figures and tables draw beliefs as one number, b(s_0): two states."""
    if len(model.states) != 2:
        raise InputError("model", f"these plots draw two states, not {len(model.states)}")


def check_horizon(horizon: int, field: str = "horizon") -> int:
    if isinstance(horizon, bool) or not isinstance(horizon, (int, np.integer)) or horizon < 0:
        raise InputError(field, f"must be a non-negative integer, got {horizon!r}")
    return int(horizon)
