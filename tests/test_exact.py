"""The exact references: the closed form against a dense grid and a brute-force search."""

import numpy as np
import pytest
from scipy import optimize

from apbi_lite.exact import axis_objectives, closed_form, dense_grid, main_sensor_response
from apbi_lite.readings import DEFAULT, OPTIONS, Reading
from apbi_lite.task import paper_task, task_from_dict

TWO_PEAKS = task_from_dict({
    "range": {"x": [0, 150], "y": [0, 150], "z": [0, 150]},
    "main": {"x": [40, 60], "y": [50, 70], "z": [30, 50]},
    "observers": [{"x": [30, 40], "y": [40, 50], "z": [20, 30]},
                  {"x": [62, 70], "y": [72, 80], "z": [52, 58]}],
})


@pytest.mark.parametrize("task", [paper_task(), TWO_PEAKS], ids=["paper", "two-peaks"])
@pytest.mark.parametrize("sigma", OPTIONS["sigma"])
def test_closed_form_agrees_with_a_0001_mm_grid_to_001_mm(task, sigma):
    reading = DEFAULT.with_(sigma=sigma)
    _, picks = dense_grid(task, 0.001, reading)
    np.testing.assert_allclose(picks.policy, closed_form(task, reading), atol=0.01)


@pytest.mark.parametrize("observations", OPTIONS["observations"])
@pytest.mark.parametrize("backup", OPTIONS["backup"])
def test_closed_form_at_a_grid_density_is_that_grids_optimum(observations, backup):
    """At a finite density the closed form is the optimum of the grid's own objective."""
    reading = Reading(observations=observations, backup=backup)
    _, fine = dense_grid(paper_task(), 0.01, reading)
    np.testing.assert_allclose(fine.policy, closed_form(paper_task(), reading, density=100.0), atol=0.01)


def test_mixture_mode_is_the_global_maximum_by_brute_force():
    for mixtures in axis_objectives(TWO_PEAKS, DEFAULT, density=2.0):
        (mix,) = mixtures
        grid = np.linspace(mix.lo, mix.hi, 300_001)
        best = grid[np.argmax(mix(grid))]
        polished = optimize.minimize_scalar(lambda u, mix=mix: -mix(u), bounds=(best - 1e-3, best + 1e-3),
                                            method="bounded", options={"xatol": 1e-10}).x
        assert mix.mode() == pytest.approx(polished, abs=1e-6)


def test_the_summed_backup_moves_the_optimum_with_the_sample_density():
    """The default reading's objective depends on n: at 1 sample per mm y sits lower."""
    at_1mm = closed_form(paper_task(), DEFAULT, density=1.0)
    limit = closed_form(paper_task(), DEFAULT)
    assert at_1mm[1] < 42.5 < limit[1]
    mean_backup = DEFAULT.with_(backup="mean")
    np.testing.assert_allclose(closed_form(paper_task(), mean_backup, density=1.0),
                               closed_form(paper_task(), mean_backup), atol=1e-12)


@pytest.mark.parametrize("reading", DEFAULT.variations(), ids=lambda r: r.label())
@pytest.mark.parametrize("task", [paper_task(), TWO_PEAKS], ids=["paper", "two-peaks"])
def test_each_later_reading_s_closed_form_agrees_with_a_0001_mm_grid(task, reading):
    """The closed form of every later option (and the riemann backup), taken alone from
    the default, against APBI run on a grid of 150 001 points per axis."""
    _, picks = dense_grid(task, 0.001, reading)
    np.testing.assert_allclose(picks.policy, closed_form(task, reading), atol=0.01)


@pytest.mark.parametrize("reading", [DEFAULT.with_(next_value="shared", backup=b) for b in OPTIONS["backup"]]
                         + [DEFAULT.with_(reward_term="per-sample", backup=b) for b in OPTIONS["backup"]]
                         + [DEFAULT.with_(horizon_reset="no", observations="max")], ids=lambda r: r.label())
def test_later_readings_at_a_grid_density_are_that_grids_optimum(reading):
    _, fine = dense_grid(paper_task(), 0.01, reading)
    np.testing.assert_allclose(fine.policy, closed_form(paper_task(), reading, density=100.0), atol=0.01)


def test_the_riemann_backup_and_the_per_sample_reward_do_not_move_with_the_density():
    for reading in (DEFAULT.with_(backup="riemann"), DEFAULT.with_(reward_term="per-sample")):
        np.testing.assert_allclose(closed_form(paper_task(), reading, density=0.36),
                                   closed_form(paper_task(), reading), atol=1e-9)


def test_horizon_reset_no_is_the_first_observer_alone():
    """Algorithm 1 as printed runs the first observation only: the same as a task whose
    only observer is the first."""
    first_only = task_from_dict({**paper_task().to_dict(), "observers": paper_task().to_dict()["observers"][:1]})
    np.testing.assert_allclose(closed_form(paper_task(), DEFAULT.with_(horizon_reset="no")),
                               closed_form(first_only), atol=1e-12)


def test_in_the_dense_limit_the_main_sensor_has_no_weight_on_its_own_axis_but_the_last():
    """Default reading: moving the main sensor's x (or y) interval leaves the x (or y)
    optimum where it was; z, which has no next axis, follows its main sensor."""
    response = main_sensor_response(paper_task())
    assert response[0] == 0.0 and response[1] == 0.0 and response[2] > 0.5
    # the summed backup's weight grows with n: at a finite density the main sensor still counts
    assert main_sensor_response(paper_task(), density=1.0)[1] > 0.1
    for reading in (DEFAULT.with_(backup="riemann"), DEFAULT.with_(reward_term="per-sample"),
                    DEFAULT.with_(backup="mean")):
        assert abs(main_sensor_response(paper_task(), reading)[1]) > 0.1, reading.label()
    for reading in (DEFAULT.with_(next_value="shared"), DEFAULT.with_(horizon_reset="no")):
        assert np.all(main_sensor_response(paper_task(), reading)[:2] == 0.0), reading.label()


def test_main_sensor_response_against_a_moved_dense_grid():
    """The same finding without the closed form: APBI on a 0.01 mm grid, main x moved by 2 mm."""
    moved = paper_task().to_dict()
    moved["main"]["x"] = [37, 46]
    for r, follows in ((DEFAULT, False), (DEFAULT.with_(reward_term="per-sample"), True)):
        before = dense_grid(paper_task(), 0.01, r)[1].policy[0]
        after = dense_grid(task_from_dict(moved), 0.01, r)[1].policy[0]
        assert (abs(after - before) > 0.5) == follows
