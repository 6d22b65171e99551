"""Tiger, solved three ways side by side: the package's exact value iteration and PBVI
against pomdp-py's value iteration, for horizons 1 to 5 (time, vectors kept, value).

This module also holds the pomdp-py peer that ``tests/test_discrete.py`` cross-checks
against, so that the test and the benchmark compare with one and the same thing.

pomdp-py offers two exact solvers, and they are not the same computation:

* ``pomdp_py.algorithms.value_function.value``: the recursion of section 2.1 over the
  belief tree, in float64, with the usual discounting (reward t weighted gamma**t). It
  gives the optimal value at one belief; its cost grows like (|A| |O|)**horizon.
* ``pomdp_py.ValueIteration``: every policy tree, without pruning (3, 27, 2187,
  14 348 907 ... trees for Tiger), each with its vector of values per state. It stores
  the discount as a C float (float32) and weights the subtree below depth d by
  gamma**d, so reward t gets gamma**(1 + 2 + ... + t): its values agree with the
  textbook ones only for gamma = 1 or horizons of at most 2 (and then only to float32).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pomdp_py
from pomdp_py.algorithms.value_function import value as belief_tree_value
from pomdp_py.problems.tiger import tiger_problem as pomdp_py_tiger_example
from pomdp_py.utils import templates

from apbi_lite.discrete import DiscretePOMDP, exact_value_iteration, pbvi, tiger, value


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
    O = [templates.SimpleObservation(o) for o in model.observations]
    sizes = (range(len(A)), range(len(S)))
    return PomdpPyPeer(
        states=S, actions=A, observations=O,
        transition_model=templates.TabularTransitionModel(
            {(S[s], A[a], S[t]): model.T[a, s, t] for a in sizes[0] for s in sizes[1] for t in sizes[1]}),
        observation_model=templates.TabularObservationModel(
            {(S[t], A[a], O[o]): model.Z[a, t, o] for a in sizes[0] for t in sizes[1]
             for o in range(len(O))}),
        reward_model=templates.TabularRewardModel(
            {(S[s], A[a]): model.R[s, a] for a in sizes[0] for s in sizes[1]}),
        gamma=model.gamma,
    )


#: pomdp_py.ValueIteration keeps every policy tree; past this horizon it would need
#: 3**15 = 14 348 907 trees (hours and gigabytes), so it is not run there.
POLICY_TREE_HORIZON_LIMIT = 3


def _timed(function, *args):
    start = time.perf_counter()
    result = function(*args)
    return result, time.perf_counter() - start


def main() -> None:
    model, peer = tiger(), pomdp_py_tiger()
    b0 = np.array([0.5, 0.5])
    grid = np.stack([np.linspace(0, 1, 101), np.linspace(1, 0, 101)], axis=1)
    exact_value_iteration(model, 1)  # import scipy's LP solver before timing anything
    print("Tiger, gamma = 0.95; times in ms (one run each); k = alpha-vectors (policy trees) kept;"
          " V = value at b = (0.5, 0.5)")
    header = (f"{'h':>2} | {'exact VI':>9} {'k':>3} {'V':>9} | {'PBVI-101':>9} {'k':>3} {'V':>9} |"
              f" {'pomdp-py VI':>11} {'k':>19} {'V':>9} | {'belief tree':>11} {'V':>9}")
    print(header)
    print("-" * len(header))
    for h in range(1, 6):
        exact, t_exact = _timed(exact_value_iteration, model, h)
        point, t_point = _timed(pbvi, model, grid, h)
        tree_value, t_tree = _timed(peer.value, b0, h)
        trees_count = 3 ** (2**h - 1)  # |A| ** (number of nodes in a binary-observation tree)
        if h <= POLICY_TREE_HORIZON_LIMIT:
            trees, t_trees = _timed(peer.policy_tree_vectors, h)
            vi_cells = f"{1e3 * t_trees:11.1f} {len(trees):19,d} {value(trees, b0):9.4f}"
        else:
            vi_cells = f"{'not run':>11} {trees_count:19,d} {'-':>9}"
        print(f"{h:>2} | {1e3 * t_exact:9.1f} {len(exact):3d} {value(exact, b0):9.4f} |"
              f" {1e3 * t_point:9.1f} {len(point):3d} {value(point, b0):9.4f} |"
              f" {vi_cells} | {1e3 * t_tree:11.1f} {tree_value:9.4f}")
    print("PBVI-101: PBVI at 101 evenly spaced beliefs. belief tree: pomdp-py's value_function"
          " recursion at b = (0.5, 0.5) only.\npomdp-py VI's V differs from h = 3 on because it"
          " discounts reward t by gamma**(1+...+t) (see this module's docstring).")
