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
from apbi_lite.primer.model import tiger, two_state_beliefs, value
from apbi_lite.primer.point_based import _backups_at, pbvi, perseus, perseus_run, point_backup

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
        if isinstance(DEFAULT_RUN[key], (int, str)):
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
def test_both_solvers_converge_at_the_defaults_and_their_curves_end_at_their_values(comparison):
    d = comparison.to_dict()
    assert d["converged"] and d["discrete_converged"]
    assert d["last_change"] < d["tolerance"] and d["discrete_last_change"] < d["tolerance"]
    assert len(d["value_curve"]) == d["stages"] + 1 and len(d["discrete_rejected"]) == d["discrete_stages"]
    assert np.isclose(d["value_curve"][-1], d["value_mean"]) and np.isclose(d["discrete_value_curve"][-1],
                                                                             d["discrete_value_mean"])
    # the keep rule: no stage lowers the mean value (beyond the ties' tolerance)
    assert np.all(np.diff(d["value_curve"]) > -1e-9) and np.all(np.diff(d["discrete_value_curve"]) > -1e-9)


@pytest.mark.slow
def test_no_value_at_the_start_belief_exceeds_what_its_policy_earns_from_there(comparison):
    # A point-based value is a lower bound on its own policy's return; the long runs
    # (gamma^150 < 5e-4) estimate that return. The discrete bound is tight enough that
    # a uniform bias upwards of the size the issue found (about 1.0) would break the
    # check (the negative control); the compressed one is looser by more than that.
    d = comparison.to_dict()
    for side in ("", "discrete_"):
        assert d[f"{side}value_start"] <= d[f"{side}long_return_ci"][1], side
    assert d["discrete_value_start"] + 1.0 > d["discrete_long_return_ci"][1]
    assert d["value_start"] + 1.0 < d["long_return_ci"][0]
    assert d["discount_at_steps"] < 0.25  # why 30 steps are not a value


@pytest.mark.slow
def test_both_policies_return_alike_and_far_above_the_random_policy(comparison):
    d = comparison.to_dict()
    assert d["discrete_return_ci"][0] <= d["return_mean"] <= d["discrete_return_ci"][1]
    assert min(d["return_ci"][0], d["discrete_return_ci"][0]) > d["random_return_ci"][1] + 1.0
    assert len(comparison.returns.returns) == 100 and comparison.returns.states.shape == (100, 151)


@pytest.mark.slow
def test_every_policy_meets_the_same_start_states(comparison):
    assert np.array_equal(comparison.returns.states[:, 0], comparison.random_returns.states[:, 0])
    assert np.array_equal(comparison.returns.states[:, 0], comparison.discrete_returns.states[:, 0])


def test_twenty_components_value_the_beliefs_above_five_and_nine():
    rows = components_study(MODEL, [5, 9, 20], Settings(beliefs=60, max_stages=40, runs=20, long_steps=30))
    assert [r.setting for r in rows] == [5, 9, 20]
    assert rows[2].value_mean > max(rows[0].value_mean, rows[1].value_mean) + 0.2
    assert "mean return" in study_table(rows, "K")


def test_the_grid_values_settle_from_100_to_800_points():
    rows = grid_study(MODEL, [100, 200, 400, 800], Settings(beliefs=30, max_stages=30, runs=20, long_steps=30))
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


def test_perseus_stops_at_the_tolerance_near_where_it_would_go_on_to():
    model = tiger()
    beliefs = two_state_beliefs(np.linspace(0, 1, 11))
    alphas, _, record = perseus_run(model, beliefs, 300, tolerance=0.01, seed=3)
    assert record.converged and record.last_change < 0.01 and record.stages < 300
    assert len(record.mean_values) == record.stages + 1 and np.all(record.rejected >= 0)
    longer, _ = perseus(model, beliefs, 300, seed=3)
    # a stage moving no value by more than 0.01 leaves at most 0.01 gamma / (1 - gamma) to go
    # for exact Perseus; stopped runs are no higher than the long run
    gap = value(longer, beliefs) - value(alphas, beliefs)
    assert np.all(gap > -1e-9) and np.all(gap < 0.01 * 0.95 / 0.05 + 1e-9)
    _, _, fixed = perseus_run(model, beliefs, 12, tolerance=None, seed=3)
    assert fixed.stages == 12 and not fixed.converged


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
