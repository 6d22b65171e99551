"""The exact references: the closed form against a dense grid and a brute-force search."""

import numpy as np
import pytest
from scipy import optimize

from apbi_lite.exact import axis_objectives, closed_form, dense_grid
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
