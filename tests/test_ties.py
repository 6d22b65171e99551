"""Where exactly tied candidates decide, the solvers' choice does not hang on the last bits
(apbi_lite.ties): inputs that differ by 1e-15, as another machine's rounding would make
them, give the same solution. Each case carries its negative control: with exact
comparisons (``TIE_TOLERANCE = 0``) the same inputs give different solutions."""

from functools import cache

import numpy as np
import pytest

from apbi_lite import ties
from apbi_lite.corridor.compare import gather_beliefs
from apbi_lite.corridor.discretise import grid, grid_beliefs, grid_model
from apbi_lite.corridor.mixtures import Mixture
from apbi_lite.corridor.model import corridor
from apbi_lite.corridor.perseus import solve
from apbi_lite.primer.model import tiger, two_state_beliefs, value
from apbi_lite.primer.point_based import pbvi, perseus
from apbi_lite.primer.value_iteration import exact_value_iteration

#: Relative noise of the size rounding leaves in a sum of products.
LAST_BITS = 1e-15
EVERYWHERE = two_state_beliefs(np.linspace(0, 1, 1001))


def jitter(array: np.ndarray, seed: int) -> np.ndarray:
    """``array`` with its last bits changed (seed 0: unchanged)."""
    return array if seed == 0 else array * (1 + LAST_BITS * np.random.default_rng(seed).standard_normal(array.shape))


def normalised(p: np.ndarray) -> np.ndarray:
    return p / p.sum(axis=-1, keepdims=True)


def test_first_best_gives_a_tie_to_the_first_and_a_real_difference_to_the_larger():
    assert ties.first_best(np.array([1.0, 3.0, 2.0])) == 1
    assert ties.first_best(np.array([-1.95, -1.95 + 4e-16, -3.0])) == 0  # a tie: the first
    assert ties.first_best(np.array([1e6, 1e6 * (1 + 1e-12)])) == 0  # relative to the size
    assert ties.first_best(np.array([1e6, 1e6 * (1 + 1e-6)])) == 1
    assert ties.first_best(np.array([0.5, 0.5 + 1e-6])) == 1
    assert list(ties.first_best(np.array([[0.0, 1.0], [2.0, 2.0]]), axis=1)) == [1, 0]
    assert list(ties.first_best(np.array([[0.0, 1.0], [2.0, 2.0]]), axis=0)) == [1, 1]


def test_a_single_row_is_decided_as_a_row_of_a_table_is():
    # first_best takes a one-dimensional row in Python floats (the solvers' loops call it
    # per row); it must choose as the array path does, ties, infinities and NaN included
    rng = np.random.default_rng(0)
    rows = [np.round(rng.standard_normal(int(rng.integers(1, 12))), 1) * 10.0 ** int(rng.integers(-3, 4))
            for _ in range(2000)]
    rows += [np.array([-np.inf, -np.inf]), np.array([np.inf, 1.0, np.inf]), np.array([1.0, np.nan, 2.0]),
             np.array([1e6, 1e6 * (1 + 1e-12)]), np.array([-1.95, -1.95 + 4e-16, -3.0])]
    for row in rows:
        assert ties.first_best(row) == ties.first_best(row[None, :], axis=1)[0], row


def test_reaches_allows_the_tolerance_and_no_more():
    assert ties.reaches(2.0 - 1e-12, 2.0) and ties.reaches(2.0, 2.0) and not ties.reaches(2.0 - 1e-6, 2.0)
    assert list(ties.reaches(np.array([1.0, 0.0]), np.array([1.0 + 1e-13, 1e-3]))) == [True, False]


def _pbvi_eleven(seed: int) -> tuple[int, float]:
    """PBVI at horizon 4 on Tiger's eleven evenly spaced beliefs (notebook 01): the vectors
    kept and the largest gap to the exact value on [0, 1]."""
    model = tiger()
    alphas = pbvi(model, normalised(jitter(two_state_beliefs(np.linspace(0, 1, 11)), seed)), 4)
    gap = value(exact_value_iteration(model, 4), EVERYWHERE) - value(alphas, EVERYWHERE)
    return len(alphas), round(float(gap.max()), 6)


@cache
def _corridor_beliefs(count: int, tolerance: float) -> Mixture:
    """The corridor's belief set as gathered under ``tolerance`` (its belief updates compress)."""
    return gather_beliefs(corridor(), count, 0)


def _discrete_perseus(seed: int) -> tuple[int, float]:
    """The corridor's discrete Perseus (400 points, 60 beliefs, 60 stages): alphas, mean value."""
    model = corridor()
    s, beliefs = grid(model, 400), _corridor_beliefs(60, ties.TIE_TOLERANCE)
    on_grid = grid_beliefs(beliefs, s)
    alphas, _ = perseus(grid_model(model, 400), normalised(jitter(on_grid, seed)), 60, seed=0)
    return len(alphas), round(float(value(alphas, on_grid).mean()), 9)


def _continuous_perseus(seed: int) -> tuple[int, float]:
    """The corridor's continuous Perseus (40 beliefs, 40 stages, K = 10): alphas, mean value."""
    model = corridor()
    beliefs = _corridor_beliefs(40, ties.TIE_TOLERANCE)
    moved = Mixture(beliefs.weights, jitter(beliefs.means, seed), beliefs.variances)
    alphas = solve(model, moved, 10, 40, seed=0).value_function
    return len(alphas), round(float(alphas.values(beliefs).mean()), 9)


@pytest.mark.parametrize("solver", [_pbvi_eleven, _discrete_perseus, _continuous_perseus],
                         ids=["pbvi-tiger-11", "discrete-perseus", "continuous-perseus"])
def test_inputs_that_differ_in_their_last_bits_give_the_same_solution(solver, monkeypatch):
    seeds = range(4)
    assert len({solver(seed) for seed in seeds}) == 1
    monkeypatch.setattr(ties, "TIE_TOLERANCE", 0.0)  # exact comparisons: the last bits choose
    assert len({solver(seed) for seed in seeds}) > 1
