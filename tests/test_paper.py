"""The default reading against the paper's reported numbers (section 5.2, Table 2)."""

import numpy as np

from apbi_lite import PAPER_TABLE2, paper_task, solve, study
from apbi_lite.readings import DEFAULT
from apbi_lite.references import dense_grid

PAPER_OPTIMUM = np.array([37, 43, 40])


def round_half_up(v):
    return np.floor(np.asarray(v) + 0.5)


def test_table_2_transcription():
    assert list(PAPER_TABLE2) == [20, 40, 50, 54, 60, 80, 100, 150, 300]
    assert PAPER_TABLE2[54] == (39, 41, 40) and PAPER_TABLE2[300] == (37, 43, 40) and PAPER_TABLE2[20] == (32, 32, 32)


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
