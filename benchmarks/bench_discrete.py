"""Tiger, solved three ways side by side: the package's exact value iteration and PBVI
against pomdp-py's value iteration, for horizons 1 to 5 (time, vectors kept, value).

The pomdp-py side is the peer that ``tests/primer/test_pomdp.py`` cross-checks against (its
docstring says how the two are aligned), imported from there so that the test and the
benchmark compare with one and the same thing. Two pomdp-py solvers are timed:
``pomdp_py.ValueIteration``, which enumerates every policy tree without pruning, and the
belief-tree recursion ``value_function.value``, which gives the value at one belief.
"""

from __future__ import annotations

import numpy as np

from apbi_lite.primer.model import tiger, two_state_beliefs, value
from apbi_lite.primer.point_based import pbvi
from apbi_lite.primer.value_iteration import exact_value_iteration, policy_tree_count
from benchmarks.timing import best_of
from tests.primer.test_pomdp import pomdp_py_tiger

#: pomdp_py.ValueIteration keeps every policy tree; past this horizon it would need
#: 3**15 = 14 348 907 trees (hours and gigabytes), so it is not run there.
POLICY_TREE_HORIZON_LIMIT = 3


def _timed(function, *args, repeat: int = 3):
    """``function(*args)`` and the fastest of ``repeat`` runs of it, in seconds."""
    return function(*args), best_of(lambda: function(*args), repeat)


def main() -> None:
    model, peer = tiger(), pomdp_py_tiger()
    b0 = np.array([0.5, 0.5])
    grid = two_state_beliefs(np.linspace(0, 1, 101))
    exact_value_iteration(model, 1)  # import scipy's LP solver before timing anything
    print("Tiger, gamma = 0.95; times in ms (best of 3; pomdp-py VI one run); k = alpha-vectors (policy trees) kept;"
          " V = value at b = (0.5, 0.5)")
    header = (f"{'h':>2} | {'exact VI':>9} {'k':>3} {'V':>9} | {'PBVI-101':>9} {'k':>3} {'V':>9} |"
              f" {'pomdp-py VI':>11} {'k':>19} {'V':>9} | {'belief tree':>11} {'V':>9}")
    print(header)
    print("-" * len(header))
    for h in range(1, 6):
        exact, t_exact = _timed(exact_value_iteration, model, h)
        point, t_point = _timed(pbvi, model, grid, h)
        tree_value, t_tree = _timed(peer.value, b0, h)
        trees_count = policy_tree_count(model, h)
        if h <= POLICY_TREE_HORIZON_LIMIT:
            trees, t_trees = _timed(peer.policy_tree_vectors, h, repeat=1)
            vi_cells = f"{1e3 * t_trees:11.1f} {len(trees):19,d} {value(trees, b0):9.4f}"
        else:
            vi_cells = f"{'not run':>11} {trees_count:19,d} {'-':>9}"
        print(f"{h:>2} | {1e3 * t_exact:9.1f} {len(exact):3d} {value(exact, b0):9.4f} |"
              f" {1e3 * t_point:9.1f} {len(point):3d} {value(point, b0):9.4f} |"
              f" {vi_cells} | {1e3 * t_tree:11.1f} {tree_value:9.4f}")
    print("PBVI-101: PBVI at 101 evenly spaced beliefs. belief tree: pomdp-py's value_function"
          " recursion at b = (0.5, 0.5) only.\npomdp-py VI's V differs from h = 3 on because it"
          " discounts reward t by gamma**(1+...+t) (see tests/primer/test_pomdp.py).")
