"""The stored outcome rows notebook 07 prints are what the package computes today: the
policies are the solver's, and every row's clearance, ballistic share and MuJoCo count
is recomputed (5-20 s a row, one test a row so that the workers share them; the default
pour's row by the command line's test, tests/robot/test_scene.py)."""

import mujoco
import pytest

import apbi_lite
from apbi_lite.robot.tables import format_outcomes, outcome_rows, stored_outcomes

ROWS = stored_outcomes()
#: The row the command line's default pour is (tests/robot/test_scene.py recomputes it there).
DEFAULT_ROW = "300 samples (seed 0)"


def test_the_stored_policies_are_the_solvers():
    task = apbi_lite.paper_task()
    by_name = {row["name"]: row["policy"] for row in ROWS}
    for n in (20, 54, 300):
        assert by_name[f"{n} samples (seed 0)"] == apbi_lite.solve(task, n_samples=n, seed=0).policy
    assert by_name["closed form"] == pytest.approx(apbi_lite.solve(task, method="closed-form").policy)
    default = by_name["300 samples (seed 0)"]
    assert by_name["300, moved 50 mm in -y"] == {**default, "y": default["y"] - 50}
    assert by_name["300, moved 40 mm in -x"] == {**default, "x": default["x"] - 40}
    assert by_name["300, moved 40 mm in +x"] == {**default, "x": default["x"] + 40}


def test_the_rows_were_counted_by_the_locked_mujoco():
    """The lock pins MuJoCo, and the rows are re-made when it moves (a release's solver
    changes which few of the chaotic spheres land: 4.0.1 and 4.1.0 differ by 4 on the
    default pour), so under it every count is exact."""
    assert {row["mujoco"] for row in ROWS if "refused" not in row} == {mujoco.__version__}


@pytest.mark.slow
@pytest.mark.physics
@pytest.mark.parametrize("stored", [r for r in ROWS if r["name"] != DEFAULT_ROW],
                         ids=[r["name"] for r in ROWS if r["name"] != DEFAULT_ROW])
def test_every_stored_row_is_recomputed(stored):
    (now,) = outcome_rows({stored["name"]: stored["policy"]})
    if "refused" in stored:  # the planner refuses it today, for the same reason
        assert now == stored
        return
    assert (now["name"], now["mujoco"], now["particles"]) == (stored["name"], stored["mujoco"], stored["particles"])
    assert (now["in_target"], now["in_source"]) == (stored["in_target"], stored["in_source"])
    # stored rounded to 1 um and 1e-6: what the rounding leaves, not a tolerance for change
    assert now["min_clearance_mm"] == pytest.approx(stored["min_clearance_mm"], abs=1e-3)
    assert now["landed_share"] == pytest.approx(stored["landed_share"], abs=1e-6)


def test_the_table_shows_both_verdicts():
    text = format_outcomes(ROWS, optimum=ROWS[0]["policy"]).splitlines()
    assert len(text) == len(ROWS) + 1 and "ballistic" in text[0] and "physics" in text[0]
    refused = [line for line, row in zip(text[1:], ROWS) if "refused" in row]
    assert all("refused: the pour cannot be made collision-free" in line for line in refused)
