"""The default reading against the paper's reported numbers (section 5.2, Table 2)."""

import numpy as np

from apbi_lite import REPORTED_OPTIMUM, TABLE2, paper_task, solve, study
from apbi_lite.exact import dense_grid
from apbi_lite.readings import DEFAULT

PAPER_OPTIMUM = np.array(REPORTED_OPTIMUM)


def round_half_up(v):
    return np.floor(np.asarray(v) + 0.5)


def test_table_1_transcription():
    task = paper_task()
    assert task.main == {"x": (35, 44), "y": (40, 44), "z": (36, 42)}
    assert task.observers[1] == {"x": (31, 47), "y": (37, 41), "z": (38, 45)}
    assert task.ranges["y"] == (0, 300) and task.gamma == 0.95


def test_table_2_and_the_reported_optimum_transcription():
    assert REPORTED_OPTIMUM == (37, 43, 40)
    assert list(TABLE2) == [20, 40, 50, 54, 60, 80, 100, 150, 300]
    assert TABLE2[54] == (39, 41, 40) and TABLE2[300] == (37, 43, 40) and TABLE2[20] == (32, 32, 32)


def test_the_continuous_optimum_rounds_to_the_papers_optimum():
    optimum = solve(method="closed-form").as_array()
    np.testing.assert_array_equal(round_half_up(optimum), PAPER_OPTIMUM)


def test_300_sample_picks_are_within_15_mm_of_it_for_95_percent_of_seeds():
    picks = study(paper_task(), samples=[300], seeds=1000).rows[0].picks
    share = np.mean(np.all(np.abs(picks - PAPER_OPTIMUM) <= 1.5, axis=1))
    assert share >= 0.95, share


def test_the_1mm_fine_discretization_gives_y_42_not_43():
    """The summed backup at 1 sample per mm weighs the reward (main sensor, y 40..44,
    midpoint 42) more than the limit does, so the 1 mm grid picks y = 42."""
    _, picks = dense_grid(paper_task(), 1.0, DEFAULT)
    np.testing.assert_array_equal(picks.policy, [37, 42, 40])
