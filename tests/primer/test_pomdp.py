"""apbi_lite.discrete: the Tiger model, the belief update, exact value iteration and PBVI,
checked by hand, against pomdp-py, and against each other.

The pomdp-py peer is defined here (benchmarks/bench_discrete.py reuses it). pomdp-py
offers two exact solvers, and they are not the same computation:

* ``pomdp_py.algorithms.value_function.value``: the recursion of section 2.1 over the
  belief tree, in float64, with the usual discounting. Its horizon h is h rewards, the
  last discounted by gamma**(h-1) (horizon 1 is the immediate reward alone), exactly the
  package's horizon, so the two are compared at gamma = 0.95 to 1e-9.
* ``pomdp_py.ValueIteration``: every policy tree, without pruning (3, 27, 2187,
  14 348 907 ... trees for Tiger), each with its values per state (an alpha-vector). It
  stores the discount as a C float (float32) and weights the subtree below depth d by
  gamma**d, so reward t gets gamma**(1 + 2 + ... + t): it agrees with the textbook value
  only at gamma = 1 or h <= 2 (and then to float32). It is compared at gamma = 1, where
  both quirks vanish, for h <= 3.

The model is pomdp-py's own Tiger example, whose listening transition leaks 1e-9 to the
other side; the peer removes that leak (it alone moves values by ~1e-8), and
``test_tiger_matches_pomdp_py_example`` checks every other entry is the same. Random
three-state models, rewritten entry by entry as pomdp-py tables, catch index mix-ups
that Tiger's symmetry would hide.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pomdp_py
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pomdp_py.algorithms.value_function import value as belief_tree_value
from pomdp_py.problems.tiger import tiger_problem as pomdp_py_tiger_example
from pomdp_py.utils import templates

from apbi_lite.errors import InputError
from apbi_lite.exercises import check_belief_update
from apbi_lite.primer import plots, tables
from apbi_lite.primer.model import (
    DiscretePOMDP,
    belief_update,
    follow_history,
    observation_probabilities,
    tiger,
    two_state_beliefs,
    value,
)
from apbi_lite.primer.point_based import (
    belief_set_density,
    expand_beliefs,
    pbvi,
    pbvi_comparison,
    pbvi_error_bound,
    point_backup,
)
from apbi_lite.primer.value_iteration import (
    exact_backup,
    exact_horizons,
    exact_value_iteration,
    policy_tree_count,
    prune,
    value_gap,
)

# --- the pomdp-py peer -------------------------------------------------------------

class _LeakFreeTigerTransition(pomdp_py_tiger_example.TransitionModel):
    """pomdp-py's Tiger transition, except that listening keeps the tiger where it is
    with probability 1, not 1 - 1e-9: the leak alone moves the values by ~1e-8."""

    def probability(self, next_state, state, action):
        if action.name == "listen":
            return float(next_state == state)
        return super().probability(next_state, state, action)


@dataclass
class PomdpPyPeer:
    """A POMDP as pomdp-py objects, listed in the package's index order, so that beliefs
    and alpha-vectors can be handed back and forth as arrays."""

    states: list
    actions: list
    observations: list
    transition_model: pomdp_py.TransitionModel
    observation_model: pomdp_py.ObservationModel
    reward_model: pomdp_py.RewardModel
    gamma: float

    def histogram(self, b: np.ndarray) -> pomdp_py.Histogram:
        return pomdp_py.Histogram({s: float(p) for s, p in zip(self.states, b)})

    def value(self, b: np.ndarray, horizon: int) -> float:
        """The optimal ``horizon``-step value at ``b`` by pomdp-py's belief-tree recursion."""
        return belief_tree_value(self.histogram(b), self.states, self.actions, self.observations,
                                 self.transition_model, self.observation_model, self.reward_model,
                                 self.gamma, horizon=horizon)

    def policy_tree_vectors(self, horizon: int) -> np.ndarray:
        """One row per policy tree that ``pomdp_py.ValueIteration`` enumerates: its values
        per state, i.e. an (unpruned) alpha-vector. See the module docstring on gamma."""
        agent = pomdp_py.Agent(self.histogram(np.full(len(self.states), 1 / len(self.states))),
                               templates.UniformPolicyModel(self.actions), self.transition_model,
                               self.observation_model, self.reward_model)
        planner = pomdp_py.ValueIteration(horizon=horizon, discount_factor=self.gamma)
        trees = planner._build_policy_trees(1, agent)  # what plan() maximises over
        return np.array([[tree.values[s] for s in self.states] for tree in trees])

    def belief_update(self, b: np.ndarray, action: int, observation: int) -> np.ndarray:
        updated = pomdp_py.update_histogram_belief(self.histogram(b), self.actions[action],
                                                   self.observations[observation],
                                                   self.observation_model, self.transition_model)
        return np.array([updated[s] for s in self.states])


def pomdp_py_tiger(gamma: float = 0.95) -> PomdpPyPeer:
    """pomdp-py's own Tiger example (listen noise 0.15), in the package's order: states
    (tiger-left, tiger-right), actions (open-left, open-right, listen), observations
    (tiger-left, tiger-right) for the package's (hear-left, hear-right). The one change
    is the leak-free listening transition above."""
    example = pomdp_py_tiger_example
    return PomdpPyPeer(
        states=[example.TigerState(s) for s in ("tiger-left", "tiger-right")],
        actions=[example.TigerAction(a) for a in ("open-left", "open-right", "listen")],
        observations=[example.TigerObservation(o) for o in ("tiger-left", "tiger-right")],
        transition_model=_LeakFreeTigerTransition(),
        observation_model=example.ObservationModel(noise=0.15),
        reward_model=example.RewardModel(),
        gamma=gamma,
    )


def pomdp_py_tabular(model: DiscretePOMDP) -> PomdpPyPeer:
    """Any package model rewritten as pomdp-py's tabular models, entry by entry."""
    S = [templates.SimpleState(s) for s in model.states]
    A = [templates.SimpleAction(a) for a in model.actions]
    O = [templates.SimpleObservation(o) for o in model.observations]  # noqa: E741 - the paper's O, beside S and A
    return PomdpPyPeer(
        states=S, actions=A, observations=O,
        transition_model=templates.TabularTransitionModel(
            {(S[s], A[a], S[t]): model.T[a, s, t] for a, s, t in np.ndindex(model.T.shape)}),
        observation_model=templates.TabularObservationModel(
            {(S[t], A[a], O[o]): model.Z[a, t, o] for a, t, o in np.ndindex(model.Z.shape)}),
        reward_model=templates.TabularRewardModel(
            {(S[s], A[a]): model.R[s, a] for s, a in np.ndindex(model.R.shape)}),
        gamma=model.gamma,
    )


HORIZONS = (1, 2, 3, 4)
SEVERAL = [0.0, 0.1, 0.3, 0.5, 0.62, 0.85, 0.97, 1.0]  # b(tiger-left)


GRID_101 = two_state_beliefs(np.linspace(0, 1, 101))
DENSE = two_state_beliefs(np.linspace(0, 1, 4001))


def random_model(seed: int, n_states: int = 3, n_actions: int = 2, n_observations: int = 2) -> DiscretePOMDP:
    """A POMDP with no symmetry at all: catches index mix-ups that Tiger hides."""
    rng = np.random.default_rng(seed)
    return DiscretePOMDP(
        states=tuple(f"s{i}" for i in range(n_states)),
        actions=tuple(f"a{i}" for i in range(n_actions)),
        observations=tuple(f"o{i}" for i in range(n_observations)),
        T=rng.dirichlet(np.ones(n_states), size=(n_actions, n_states)),
        Z=rng.dirichlet(np.ones(n_observations), size=(n_actions, n_states)),
        R=rng.uniform(-10, 10, size=(n_states, n_actions)),
        gamma=0.9,
    )


# --- by hand -------------------------------------------------------------------------

def test_horizon_1_at_the_centre_is_listening():
    """Opening either door at (0.5, 0.5) is worth 0.5*10 + 0.5*(-100) = -45; listening -1."""
    model, b = tiger(), np.array([0.5, 0.5])
    assert b @ model.R[:, 0] == b @ model.R[:, 1] == -45
    assert value(exact_value_iteration(model, 1), b) == pytest.approx(-1, abs=1e-12)


def test_horizon_2_at_the_centre_listens_twice():
    """After one listen the belief is 0.85 or 0.15, where opening is worth
    0.85*10 - 0.15*100 = -6.5 < -1, so the best is listen, listen: -1 - 0.95."""
    assert value(exact_value_iteration(tiger(), 2), np.array([0.5, 0.5])) == pytest.approx(-1.95, abs=1e-12)


def test_horizon_3_at_the_centre_listens_twice_then_opens_if_they_agree():
    """Two agreeing growls (probability 0.85**2 + 0.15**2) give b = 0.85**2 / that, where
    opening the other door pays 10 b - 100 (1 - b); two disagreeing ones leave 0.5: listen."""
    agree = 0.85**2 + 0.15**2
    b = 0.85**2 / agree
    expected = -1 - 0.95 + 0.95**2 * (agree * (10 * b - 100 * (1 - b)) + (1 - agree) * -1)
    assert value(exact_value_iteration(tiger(), 3), np.array([0.5, 0.5])) == pytest.approx(expected, abs=1e-12)


def test_belief_update_by_hand():
    model = tiger()
    b = belief_update(model, np.array([0.5, 0.5]), "listen", "hear-left")
    np.testing.assert_allclose(b, [0.85, 0.15], atol=1e-15)
    b = belief_update(model, b, "listen", "hear-left")
    np.testing.assert_allclose(b, [0.85**2 / (0.85**2 + 0.15**2), 0.15**2 / (0.85**2 + 0.15**2)], atol=1e-15)
    np.testing.assert_allclose(belief_update(model, b, "open-left", "hear-right"), [0.5, 0.5], atol=1e-15)
    np.testing.assert_allclose(observation_probabilities(model, np.array([0.5, 0.5]), "listen"), [0.5, 0.5])


def test_tiger_arrays_follow_the_documented_order():
    model = tiger(gamma=0.9)
    assert model.states == ("tiger-left", "tiger-right")
    assert model.actions == ("open-left", "open-right", "listen")
    assert model.gamma == 0.9
    np.testing.assert_array_equal(model.R, [[-100, 10, -1], [10, -100, -1]])
    np.testing.assert_array_equal(model.T[2], np.eye(2))
    np.testing.assert_array_equal(model.Z[2], [[0.85, 0.15], [0.15, 0.85]])


# --- against pomdp-py ------------------------------------------------------------------

def test_tiger_matches_pomdp_py_example():
    """Every T, Z, R entry equals pomdp-py's Tiger example, T to within its 1e-9 leak."""
    from pomdp_py.problems.tiger import tiger_problem as example

    model, peer = tiger(), pomdp_py_tiger()
    transition = example.TransitionModel()
    for a, action in enumerate(peer.actions):
        for s, state in enumerate(peer.states):
            assert model.R[s, a] == example.RewardModel().sample(state, action, None)
            for t, next_state in enumerate(peer.states):
                assert model.T[a, s, t] == pytest.approx(transition.probability(next_state, state, action), abs=1e-9)
                assert model.T[a, s, t] == peer.transition_model.probability(next_state, state, action)
            for o, observation in enumerate(peer.observations):
                assert model.Z[a, s, o] == peer.observation_model.probability(observation, state, action)


@pytest.mark.parametrize("horizon", HORIZONS)
def test_exact_value_iteration_matches_pomdp_py(horizon):
    model, peer = tiger(), pomdp_py_tiger()
    alphas = exact_value_iteration(model, horizon)
    for b in two_state_beliefs(SEVERAL):
        assert value(alphas, b) == pytest.approx(peer.value(b, horizon), abs=1e-9), b


@pytest.mark.parametrize("horizon", HORIZONS)
def test_pbvi_on_101_beliefs_matches_pomdp_py_there(horizon):
    """101 evenly spaced beliefs are dense enough for Tiger up to horizon 4: PBVI's value
    at each of them is the optimal one."""
    model, peer = tiger(), pomdp_py_tiger()
    alphas = pbvi(model, GRID_101, horizon)
    expected = [peer.value(b, horizon) for b in GRID_101]
    np.testing.assert_allclose(value(alphas, GRID_101), expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize("horizon", (1, 2, 3))
def test_exact_value_iteration_matches_pomdp_py_policy_trees(horizon):
    """pomdp_py.ValueIteration's unpruned policy trees, at gamma = 1 (module docstring):
    the same upper surface, from far more vectors."""
    model, peer = tiger(gamma=1.0), pomdp_py_tiger(gamma=1.0)
    trees = peer.policy_tree_vectors(horizon)
    alphas = exact_value_iteration(model, horizon)
    assert len(alphas) <= len(trees) == policy_tree_count(model, horizon)
    np.testing.assert_allclose(value(alphas, DENSE), value(trees, DENSE), rtol=0, atol=1e-9)


@pytest.mark.parametrize("seed", (0, 1))
def test_exact_value_iteration_matches_pomdp_py_on_a_random_model(seed):
    """No symmetry to hide a swapped index: T, Z and R rewritten as pomdp-py tables."""
    model = random_model(seed)
    peer = pomdp_py_tabular(model)
    beliefs = np.random.default_rng(seed).dirichlet(np.ones(3), size=6)
    for horizon in (1, 2, 3):
        alphas = exact_value_iteration(model, horizon)
        for b in beliefs:
            assert value(alphas, b) == pytest.approx(peer.value(b, horizon), abs=1e-9)


def test_belief_update_matches_pomdp_py_along_a_history():
    model, peer = tiger(), pomdp_py_tiger()
    history = [("listen", 0), ("listen", 0), ("listen", 1), ("listen", 0), ("open-right", 1), ("listen", 1)]
    b = mine = np.array([0.5, 0.5])
    for action, o in history:
        a = model.action_index(action)
        mine, b = belief_update(model, mine, a, o), peer.belief_update(b, a, o)
        np.testing.assert_allclose(mine, b, rtol=0, atol=1e-12)


def test_belief_update_matches_pomdp_py_on_a_random_model():
    model = random_model(3)
    peer = pomdp_py_tabular(model)
    b = mine = np.array([0.2, 0.3, 0.5])
    for a, o in [(0, 1), (1, 1), (1, 0), (0, 0), (1, 1)]:
        mine, b = belief_update(model, mine, a, o), peer.belief_update(b, a, o)
        np.testing.assert_allclose(mine, b, rtol=0, atol=1e-12)


# --- PBVI against exact ----------------------------------------------------------------

@pytest.mark.parametrize("horizon", HORIZONS)
def test_pbvi_never_above_exact_on_a_dense_grid(horizon):
    model = tiger()
    exact = value(exact_value_iteration(model, horizon), DENSE)
    for beliefs in (GRID_101, two_state_beliefs([0.5]), two_state_beliefs([0.1, 0.5, 0.93])):
        assert np.all(value(pbvi(model, beliefs, horizon), DENSE) <= exact + 1e-9)


@settings(max_examples=40, deadline=None)
@given(points=st.lists(st.floats(0, 1), min_size=1, max_size=6), horizon=st.integers(1, 4),
       at=st.floats(0, 1))
def test_pbvi_is_a_lower_bound_for_any_belief_set(points, horizon, at):
    model = tiger()
    b = two_state_beliefs(at)
    assert (value(pbvi(model, two_state_beliefs(points), horizon), b)
            <= value(exact_value_iteration(model, horizon), b) + 1e-9)


def test_pbvi_is_a_lower_bound_on_a_random_model():
    model = random_model(4)
    rng = np.random.default_rng(4)
    beliefs, anywhere = rng.dirichlet(np.ones(3), size=5), rng.dirichlet(np.ones(3), size=500)
    exact = value(exact_value_iteration(model, 3), anywhere)
    assert np.all(value(pbvi(model, beliefs, 3), anywhere) <= exact + 1e-9)


def _backup_via_successors(model, alphas, b, at_successor=True):
    """PBVI's backup at b written from section 2.1 with explicit successor beliefs: per
    action and observation, the old vector best at b^a_o (by belief_update), projected
    back through T and Z; then the action whose vector is best at b. With
    ``at_successor=False``, the misreading: the old vector best at b itself."""
    best_value, best = -np.inf, None
    for a in range(len(model.actions)):
        vector = model.R[:, a].copy()
        for o, p_o in enumerate(observation_probabilities(model, b, a)):
            if p_o <= 0:
                continue
            successor = belief_update(model, b, a, o) if at_successor else b
            alpha = alphas[int(np.argmax(alphas @ successor))]
            vector += model.gamma * np.array([sum(model.T[a, s, s2] * model.Z[a, s2, o] * alpha[s2]
                                                  for s2 in range(len(model.states)))
                                              for s in range(len(model.states))])
        if vector @ b > best_value:
            best_value, best = vector @ b, vector
    return best


@pytest.mark.parametrize("model_seed", [None, 5, 6])
def test_point_backup_takes_the_old_vector_best_at_the_successor_belief(model_seed):
    """Against an independent computation through b^a_o, on old vectors and beliefs for
    which taking the vector best at b instead gives a different backup somewhere (checked
    too, so that the test can tell the two readings apart)."""
    model = tiger() if model_seed is None else random_model(model_seed)
    rng = np.random.default_rng(0 if model_seed is None else model_seed)
    n = len(model.states)
    alphas = np.vstack([10 * np.eye(n), rng.normal(0, 10, size=(4, n))])
    beliefs = np.vstack([rng.dirichlet(np.ones(n), size=12), np.full((1, n), 1 / n)])
    if model_seed is None:
        beliefs = np.vstack([beliefs, two_state_beliefs([0.45, 0.55, 0.6])])
    misread = 0
    for b in beliefs:
        vectors, _ = point_backup(model, alphas, b)
        expected = _backup_via_successors(model, alphas, b)
        np.testing.assert_allclose(vectors[0], expected, rtol=0, atol=1e-9)
        misread += int(not np.allclose(_backup_via_successors(model, alphas, b, at_successor=False), expected))
    assert misread > 0


def test_belief_set_density_by_hand_and_against_a_dense_search():
    assert belief_set_density(two_state_beliefs([0.0, 0.5, 1.0])) == pytest.approx(0.5)  # mid-gap at 0.25: 2 * 0.25
    assert belief_set_density(two_state_beliefs([0.5])) == pytest.approx(1.0)  # an end of the simplex: 2 * 0.5
    assert belief_set_density(two_state_beliefs([0.2, 0.3])) == pytest.approx(1.4)  # from b(s0) = 1: 2 * 0.7
    rng = np.random.default_rng(1)
    everywhere = two_state_beliefs(np.linspace(0, 1, 20001))
    for _ in range(5):
        points = two_state_beliefs(rng.random(rng.integers(1, 7)))
        brute = np.abs(everywhere[:, None, :] - points[None]).sum(axis=-1).min(axis=1).max()
        assert belief_set_density(points) == pytest.approx(brute, abs=1e-4)
    with pytest.raises(InputError, match="^beliefs:"):
        belief_set_density(np.ones((2, 3)) / 3)


def test_pbvi_error_bound_is_the_theorem_s_formula_and_holds_on_tiger():
    model = tiger()
    grid = two_state_beliefs(np.linspace(0, 1, 3))
    assert pbvi_error_bound(model, grid) == pytest.approx(110 * 0.5 / 0.05**2)  # R from -100 to 10, gamma 0.95
    for beliefs in (grid, expand_beliefs(model, np.array([0.5, 0.5]), 3)):
        gaps = value(exact_value_iteration(model, 4), DENSE) - value(pbvi(model, beliefs, 4), DENSE)
        assert gaps.max() <= pbvi_error_bound(model, beliefs)
    assert pbvi_error_bound(tiger(gamma=1.0), grid) == np.inf


def test_expansion_reaches_what_the_centre_needs():
    """V_4 at (0.5, 0.5) depends only on beliefs reachable in 3 steps: three rounds of
    expansion from the centre find them (6 points), and PBVI there is exact at the centre;
    with fewer rounds it is not."""
    model, b0 = tiger(), np.array([0.5, 0.5])
    points = expand_beliefs(model, b0, rounds=3)
    np.testing.assert_allclose(np.sort(points[:, 0]), np.sort([0.5, 0.85, 0.15, 0.85**2 / 0.745,
                                                                0.15**2 / 0.745, 0.85**3 / (0.85**3 + 0.15**3)]))
    exact = value(exact_value_iteration(model, 4), b0)
    assert value(pbvi(model, b0, 4, expansions=3), b0) == pytest.approx(exact, abs=1e-9)
    assert value(pbvi(model, b0, 4, expansions=2), b0) < exact - 1


def test_prune_keeps_the_upper_surface_and_only_useful_vectors():
    rng = np.random.default_rng(5)
    alphas = rng.normal(size=(40, 3))
    kept = prune(alphas)
    anywhere = rng.dirichlet(np.ones(3), size=2000)
    np.testing.assert_allclose(value(alphas[kept], anywhere), value(alphas, anywhere), atol=1e-9)
    best_somewhere = np.unique((anywhere @ alphas.T).argmax(axis=1))
    assert set(best_somewhere) <= set(kept) and len(kept) < len(alphas)


def test_prune_keeps_a_vector_best_by_a_hair_and_drops_one_best_nowhere():
    """The last vector touches the kink at b = (0.6, 0.4) from 1e-6 above (or below)."""
    surface = np.array([[1.0, 0.0], [0.0, 1.0], [0.6, 0.6]])
    assert list(prune(np.vstack([surface, [0.8 + 1e-6, 0.3 + 1e-6]]))) == [0, 1, 2, 3]
    assert list(prune(np.vstack([surface, [0.8 - 1e-6, 0.3 - 1e-6]]))) == [0, 1, 2]


def test_exact_backup_reports_the_root_action():
    """At horizon 1 the vectors are the rows of R: one per action."""
    model = tiger()
    alphas, actions = exact_backup(model, np.zeros((1, 2)))
    assert sorted(zip(actions, map(tuple, alphas))) == [(0, (-100, 10)), (1, (10, -100)), (2, (-1, -1))]


def test_exact_horizons_are_the_backups_one_after_another():
    model = random_model(6)
    steps = exact_horizons(model, 3)
    assert exact_horizons(model, 0) == [] and exact_value_iteration(model, 0).tolist() == [[0.0, 0.0, 0.0]]
    previous = np.zeros((1, 3))
    for alphas, actions in steps:
        expected, expected_actions = exact_backup(model, previous)
        np.testing.assert_array_equal(alphas, expected)
        np.testing.assert_array_equal(actions, expected_actions)
        previous = alphas
    np.testing.assert_array_equal(steps[-1][0], exact_value_iteration(model, 3))


def test_policy_tree_count_counts_an_action_per_node():
    """A tree of horizon h branching |O| ways has 1 + |O| + ... + |O|**(h-1) nodes."""
    assert [policy_tree_count(tiger(), h) for h in range(5)] == [1, 3, 27, 2187, 14_348_907]
    three_observations = random_model(0, n_actions=2, n_observations=3)
    assert policy_tree_count(three_observations, 2) == 2 ** (1 + 3)
    deaf = random_model(0, n_actions=2, n_observations=1)
    assert policy_tree_count(deaf, 3) == 2**3


def test_follow_history_is_the_updates_one_after_another():
    model = tiger()
    history = [("listen", "hear-left"), ("listen", 1), (2, "hear-left"), ("open-left", "hear-right")]
    beliefs, heard = follow_history(model, [0.5, 0.5], history)
    assert beliefs.shape == (5, 2) and heard.shape == (4,)
    np.testing.assert_allclose(beliefs[:3, 0], [0.5, 0.85, 0.5], atol=1e-15)
    np.testing.assert_allclose(heard, [0.5, 0.85 * 0.15 + 0.15 * 0.85, 0.5, 0.5], atol=1e-15)
    b = np.array([0.5, 0.5])
    for (action, observation), after in zip(history, beliefs[1:]):
        b = belief_update(model, b, action, observation)
        np.testing.assert_array_equal(after, b)
    with pytest.raises(InputError, match="^observation"):
        follow_history(model, [0.5, 0.5], [("listen", "silence")])


def test_value_gap_is_never_negative_zero_and_measures_pbvi():
    model, b0 = tiger(), np.array([0.5, 0.5])
    exact = exact_value_iteration(model, 4)
    assert str(value_gap(exact, exact, b0)) == "0.0"
    approx = pbvi(model, two_state_beliefs([0.0, 1.0]), 4)
    gap = value_gap(exact, approx, b0)
    assert gap == pytest.approx(value(exact, b0) - value(approx, b0), abs=1e-9) and gap > 40
    assert np.all(value_gap(exact, approx, DENSE) >= 0)


# --- what notebook 01 prints and draws ---------------------------------------------------

def _rows(text: str, skip: int) -> list[list[str]]:
    return [line.split() for line in text.splitlines()[skip:]]


def test_history_and_horizon_tables_print_the_model_s_numbers():
    model = tiger()
    history = [("listen", "hear-left"), ("open-right", "hear-left")]
    beliefs, heard = follow_history(model, [0.5, 0.5], history)
    rows = _rows(tables.history_table(model, history, beliefs, heard), 2)
    assert rows == [["listen", "hear-left", "0.5000", "0.8500"], ["open-right", "hear-left", "0.5000", "0.5000"]]
    steps = exact_horizons(model, 3)
    rows = _rows(tables.horizon_table(model, steps), 1)
    assert [int(r[1]) for r in rows] == [len(alphas) for alphas, _ in steps]
    assert [r[2] for r in rows] == ["3", "27", "2,187"]
    np.testing.assert_allclose([float(r[3]) for r in rows], [-1, -1.95, 2.3098], atol=5e-5)
    assert {r[4] for r in rows} == {"listen"}


def test_pbvi_tables_agree_with_pbvi_itself():
    model, b0 = tiger(), np.array([0.5, 0.5])
    exact = exact_value_iteration(model, 3)
    rows = _rows(tables.pbvi_grid_table(model, 3, [2, 11]), 2)
    for n, row in zip((2, 11), rows):
        approx = pbvi(model, two_state_beliefs(np.linspace(0, 1, n)), 3)
        assert int(row[0]) == n and int(row[1]) == len(approx)
        assert float(row[2]) == pytest.approx(value(exact, b0) - value(approx, b0), abs=5e-5)
        assert row[-1] == "no"
    rows = _rows(tables.pbvi_expansion_table(model, 3, 2), 1)
    assert [int(r[0]) for r in rows] == [0, 1, 2]
    assert [int(r[1]) for r in rows] == [len(expand_beliefs(model, b0, k)) for k in range(3)]
    assert float(rows[-1][2]) == pytest.approx(value(pbvi(model, b0, 3, expansions=2), b0), abs=5e-5)


def test_gap_intervals_names_where_an_approximation_falls_short():
    model = tiger()
    exact = exact_value_iteration(model, 2)
    assert tables.gap_intervals(model, exact, exact).startswith("no gap")
    listen_only = np.array([[-1.0 - 0.95, -1.0 - 0.95]])  # listen twice, whatever the belief
    text = tables.gap_intervals(model, exact, listen_only)
    # listening twice is optimal in the middle only: the gap covers both ends of [0, 1]
    spans = [tuple(map(float, m)) for m in re.findall(r"\[([\d.]+), ([\d.]+)\]", text)]
    assert len(spans) == 2 and spans[0][0] == 0.0 and spans[1][1] == 1.0
    assert "largest gap" in text


def test_notebook_01_figures_are_labelled():
    model = tiger()
    try:
        fig = plots.plot_horizons(model, exact_horizons(model, 2))
        assert [ax.get_title() for ax in fig.axes] == ["horizon 1: 3 alpha-vectors", "horizon 2: 5 alpha-vectors"]
        assert all(ax.get_xlabel() == "b(tiger-left)" for ax in fig.axes)
        assert fig.axes[0].get_ylabel() == "expected discounted reward"
        assert len(fig.legends[0].get_texts()) == 4  # three first actions and the value
        fig = plots.plot_pbvi_comparison(model, pbvi_comparison(model, 3, grid_size=3, rounds=2))
        assert [ax.get_title() for ax in fig.axes] == ["3 evenly spaced beliefs, horizon 3",
                                                       "4 beliefs reached from (0.5, 0.5), horizon 3"]
        beliefs, _ = follow_history(model, [0.5, 0.5], [("listen", "hear-left")])
        fig = plots.plot_beliefs_on_simplex(model, beliefs, ["listen / hear-left"])
        assert fig.axes[0].get_xlabel() == "b(tiger-left)" and fig.axes[1].get_ylabel() == "b(tiger-left)"
        with pytest.raises(InputError, match="two states"):
            pbvi_comparison(random_model(0), 2)
    finally:
        plt.close("all")


def test_model_tables_lists_every_array():
    text = tables.model_tables(tiger())
    assert text.count("T[") == text.count("Z[") == 3 and text.endswith("gamma = 0.95")
    assert "tiger-left          -100          10          -1" in text


# --- bad input -------------------------------------------------------------------------

def tiger_arrays(**changes) -> dict:
    model = tiger()
    arrays = dict(states=model.states, actions=model.actions, observations=model.observations,
                  T=model.T.copy(), Z=model.Z.copy(), R=model.R.copy(), gamma=model.gamma)
    return arrays | changes


def test_transition_row_not_summing_to_one_is_named():
    T = tiger().T.copy()
    T[2, 0] = [0.9, 0.0]
    with pytest.raises(InputError, match=r"^T\[2, 0\]: row sums to 0.9, not 1$"):
        DiscretePOMDP(**tiger_arrays(T=T))


def test_observation_row_not_summing_to_one_is_named():
    Z = tiger().Z.copy()
    Z[2, 1] = [0.15, 0.8]
    with pytest.raises(InputError, match=r"^Z\[2, 1\]: row sums to 0.95, not 1$"):
        DiscretePOMDP(**tiger_arrays(Z=Z))


def test_negative_probability_is_named():
    T = tiger().T.copy()
    T[2, 1] = [-0.1, 1.1]
    with pytest.raises(InputError, match=r"^T\[2, 1, 0\]: probability -0.1 is negative$"):
        DiscretePOMDP(**tiger_arrays(T=T))


@pytest.mark.parametrize("name, array, message", [
    ("T", np.ones((3, 2, 3)) / 3, r"^T: shape \(3, 2, 3\), expected \(3, 2, 2\) = \(actions, states, states\)$"),
    ("Z", np.ones((2, 2, 2)) / 2, r"^Z: shape \(2, 2, 2\), expected \(3, 2, 2\)"),
    ("R", np.zeros((3, 2)), r"^R: shape \(3, 2\), expected \(2, 3\) = \(states, actions\)$"),
])
def test_wrong_shapes_are_named(name, array, message):
    with pytest.raises(InputError, match=message):
        DiscretePOMDP(**tiger_arrays(**{name: array}))


def test_bad_gamma_and_names():
    with pytest.raises(InputError, match=r"^gamma: 1.5 is not in \(0, 1\]$"):
        tiger(gamma=1.5)
    with pytest.raises(InputError, match=r"^R\[1, 2\]: inf is not a finite number$"):
        DiscretePOMDP(**tiger_arrays(R=np.array([[-100, 10, -1], [10, -100, np.inf]])))
    with pytest.raises(InputError, match=r"^states: need distinct names"):
        DiscretePOMDP(**tiger_arrays(states=("a", "a")))


@pytest.mark.parametrize("b, message", [
    ([0.7, 0.5], r"^b: sums to 1.2, not 1$"),
    ([1.2, -0.2], r"^b\[1\]: probability -0.2 is negative$"),
    ([0.2, 0.3, 0.5], r"^b: shape \(3,\), expected"),
    ([np.nan, 1.0], r"^b\[0\]: nan is not a finite number$"),
])
def test_belief_off_the_simplex_is_named(b, message):
    with pytest.raises(InputError, match=message):
        belief_update(tiger(), np.array(b), "listen", "hear-left")


def test_belief_set_off_the_simplex_names_the_row():
    with pytest.raises(InputError, match=r"^beliefs\[1\]: row sums to 0.9, not 1$"):
        pbvi(tiger(), np.array([[0.5, 0.5], [0.4, 0.5]]), 2)


def test_unknown_action_impossible_observation_and_bad_horizon():
    model = tiger()
    with pytest.raises(InputError, match=r"^action: 'jump' is not one of open-left, open-right, listen$"):
        belief_update(model, np.array([0.5, 0.5]), "jump", 0)
    with pytest.raises(InputError, match=r"^observation: index 2 is outside 0..1$"):
        belief_update(model, np.array([0.5, 0.5]), "listen", 2)
    certain = DiscretePOMDP(**tiger_arrays(Z=np.stack([np.full((2, 2), 0.5)] * 2 + [np.eye(2)])))
    with pytest.raises(InputError, match=r"^observation: 'hear-right' has probability 0"):
        belief_update(certain, np.array([1.0, 0.0]), "listen", "hear-right")
    with pytest.raises(InputError, match=r"^horizon: must be a non-negative integer, got -1$"):
        exact_value_iteration(model, -1)


# --- the notebook's exercise check ------------------------------------------------------

def test_check_belief_update_passes_the_reference_and_names_mistakes():
    assert check_belief_update(belief_update).passed

    def stub(model, b, a, o):
        raise NotImplementedError

    assert "not done yet" in str(check_belief_update(stub))

    def transposed(model, b, a, o):
        unnormalised = b @ model.T[a].T * model.Z[a, :, o]
        return unnormalised / unnormalised.sum()

    def unnormalised(model, b, a, o):
        return b @ model.T[a] * model.Z[a, :, o]

    for wrong, words in [(transposed, "transpose"), (unnormalised, "sums to")]:
        feedback = check_belief_update(wrong)
        assert feedback.done and not feedback.passed and words in str(feedback)
