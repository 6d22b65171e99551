"""apbi_lite.corridor.compare and the discrete Perseus: the two solvers over the same
belief set and in the same simulator (at the CLI's default settings, solved once for the
module: about 20 s), the recorded default run notebook 08 prints, and the
convergence in K and in the grid (smaller belief sets)."""

import numpy as np
import pytest

from apbi_lite.corridor.compare import Settings, compare, components_study, grid_study, study_table
from apbi_lite.corridor.discretise import grid, grid_model, open_grid_model
from apbi_lite.corridor.model import corridor, observation_coverage
from apbi_lite.corridor.recorded import DEFAULT_RUN
from apbi_lite.primer.pomdp import _backups_at, pbvi, perseus, point_backup, tiger, two_state_beliefs, value

MODEL = corridor()


@pytest.fixture(scope="module")
def comparison():
    return compare(MODEL, Settings())


#: How far a recorded value may be from a new run of it under the same lock on another
#: machine: BLAS kernels round the sums differently in their last bits (1e-16 relative),
#: and 100 stages carry that forward; every choice the solvers make stays the same
#: (apbi_lite.ties), so nothing larger can move. Counts and settings must be equal.
RECORD_RTOL = 1e-9


@pytest.mark.slow
def test_the_default_run_is_the_recorded_one_notebook_08_prints(comparison):
    d = comparison.to_dict()
    timings = {"solve_s", "discrete_solve_s", "wall_s"}
    assert set(d) == set(DEFAULT_RUN)
    for key in sorted(set(d) - timings):
        if isinstance(DEFAULT_RUN[key], int):
            assert d[key] == DEFAULT_RUN[key], key
        elif key == "inner_product_max_error":  # quadrature's rounding: that it stays at it
            assert d[key] < 1e-12 and DEFAULT_RUN[key] < 1e-12
        else:
            assert np.allclose(d[key], DEFAULT_RUN[key], rtol=RECORD_RTOL, atol=0), key


@pytest.mark.slow
def test_both_solvers_rank_the_belief_set_alike_but_value_it_apart(comparison):
    d = comparison.to_dict()
    assert d["value_correlation"] > 0.95
    assert d["inner_product_max_error"] < 1e-3
    # Not agreement: at the defaults the continuous values lie below the discrete ones,
    # their intervals apart (notebook 08, section 5, says what differs).
    assert d["value_ci"][1] < d["discrete_value_ci"][0]
    assert d["value_start"] < d["discrete_value_start"]


@pytest.mark.slow
def test_both_policies_return_alike_and_far_above_the_random_policy(comparison):
    d = comparison.to_dict()
    assert d["discrete_return_ci"][0] <= d["return_mean"] <= d["discrete_return_ci"][1]
    assert min(d["return_ci"][0], d["discrete_return_ci"][0]) > d["random_return_ci"][1] + 1.0
    assert len(comparison.returns.returns) == 100 and comparison.returns.states.shape == (100, 31)


@pytest.mark.slow
def test_every_policy_meets_the_same_start_states(comparison):
    assert np.array_equal(comparison.returns.states[:, 0], comparison.random_returns.states[:, 0])
    assert np.array_equal(comparison.returns.states[:, 0], comparison.discrete_returns.states[:, 0])


def test_twenty_components_value_the_beliefs_above_five_and_nine():
    rows = components_study(MODEL, [5, 9, 20], Settings(beliefs=60, iterations=40, runs=20))
    assert [r.setting for r in rows] == [5, 9, 20]
    assert rows[2].value_mean > max(rows[0].value_mean, rows[1].value_mean) + 0.2
    assert "mean return" in study_table(rows, "K")


def test_the_grid_values_settle_from_100_to_800_points():
    rows = grid_study(MODEL, [100, 200, 400, 800], Settings(beliefs=30, iterations=30, runs=20))
    means = [r.value_mean for r in rows]
    assert abs(means[1] - means[0]) > 0.01  # 100 points (spacing 0.4) is too coarse
    assert abs(means[2] - means[1]) < 1e-3 and abs(means[3] - means[2]) < 1e-3  # 200 on: settled


def test_the_grid_model_is_a_valid_discrete_pomdp_whose_walls_keep_the_robot_in():
    pomdp = grid_model(MODEL, 100)
    assert pomdp.T.shape == (3, 100, 100)
    left = MODEL.actions.index("left")
    assert pomdp.T[left, 0, 0] > 0.99  # at the left wall, moving left stays there


def test_vectorised_backups_are_the_primer_s_point_backups():
    model = tiger()
    beliefs = two_state_beliefs(np.linspace(0, 1, 7))
    alphas = pbvi(model, beliefs, 3)
    vectors, roots = _backups_at(model, alphas, beliefs)
    expected, expected_roots = point_backup(model, alphas, beliefs)
    for v, r in zip(vectors, roots):
        match = np.flatnonzero(np.all(np.isclose(expected, v, atol=1e-9), axis=1))
        assert match.size and expected_roots[match[0]] == r


def test_perseus_on_tiger_reaches_pbvi_s_value_and_never_loses_value():
    model = tiger()
    beliefs = two_state_beliefs(np.linspace(0, 1, 11))
    stages = []
    alphas, actions = perseus(model, beliefs, 300, seed=3, progress=lambda n, total: stages.append(n))
    assert stages[-1] == 300 and len(actions) == len(alphas)
    reference = value(pbvi(model, beliefs, 300), beliefs)  # both within 0.95**300 * 2000 < 1e-3 of their limit
    assert np.allclose(value(alphas, beliefs), reference, atol=0.01)
    short, _ = perseus(model, beliefs, 20, seed=3)
    assert np.all(value(alphas, beliefs) >= value(short, beliefs) - 1e-9)


def test_the_open_grid_without_margin_or_leak_is_the_walled_grid():
    s, pomdp = open_grid_model(MODEL, 0.0, 100)
    walled = grid_model(MODEL, 100)
    assert np.allclose(s, grid(MODEL, 100))
    assert np.allclose(pomdp.T[:, :100, :100], walled.T) and np.allclose(pomdp.T[:, :100, 100], 0)
    assert np.allclose(pomdp.Z[:, :100], walled.Z) and np.allclose(pomdp.R[:100], walled.R)


def test_the_leaky_open_grid_loses_mass_where_the_observations_do_not_cover():
    s, pomdp = open_grid_model(MODEL, 10.0, 601, leak=True)
    assert np.allclose(pomdp.T.sum(axis=2), 1)
    left, i = MODEL.actions.index("left"), int(np.argmin(np.abs(s + 21)))  # from -21 to about -23
    j = int(np.argmin(np.abs(s + 23)))
    lost = pomdp.T[left, i, -1]
    assert np.isclose(lost, 1 - observation_coverage(MODEL, s[j:j + 1])[0], atol=0.05) and lost > 0.1
    assert np.allclose(pomdp.T[:, -1, -1], 1) and np.allclose(pomdp.R[-1], 0)
