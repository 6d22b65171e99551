"""The stored outcome rows notebook 07 prints are what the package computes today: the
policies are the solver's, and every row's clearance, ballistic share and MuJoCo count
is recomputed (15-20 s a row)."""

import pytest

import apbi_lite
from apbi_lite.robot.tables import format_outcomes, outcome_rows, stored_outcomes


@pytest.fixture(scope="module")
def rows():
    return stored_outcomes()


def test_the_stored_policies_are_the_solvers(rows):
    task = apbi_lite.paper_task()
    by_name = {row["name"]: row["policy"] for row in rows}
    for n in (20, 54, 300):
        assert by_name[f"{n} samples (seed 0)"] == apbi_lite.solve(task, n_samples=n, seed=0).policy
    assert by_name["closed form"] == pytest.approx(apbi_lite.solve(task, method="closed-form").policy)
    default = by_name["300 samples (seed 0)"]
    assert by_name["300, moved 50 mm in -y"] == {**default, "y": default["y"] - 50}
    assert by_name["300, moved 40 mm in -x"] == {**default, "x": default["x"] - 40}
    assert by_name["300, moved 40 mm in +x"] == {**default, "x": default["x"] + 40}


#: How far MuJoCo's count of 150 spheres may move between its releases: the spheres'
#: contacts are chaotic, so another release's solver changes which few of them land
#: (4.0.1 and 4.1.0 differ by 4 on the default pour); under one release it is exact.
COUNT_ACROSS_RELEASES = 8


def test_every_stored_row_is_recomputed(rows):
    fresh = outcome_rows({row["name"]: row["policy"] for row in rows})
    for stored, now in zip(rows, fresh):
        assert now["name"] == stored["name"]
        if now["mujoco"] == stored["mujoco"]:
            assert (now["in_target"], now["in_source"]) == (stored["in_target"], stored["in_source"])
        else:
            assert abs(now["in_target"] - stored["in_target"]) <= COUNT_ACROSS_RELEASES
            assert abs(now["in_source"] - stored["in_source"]) <= COUNT_ACROSS_RELEASES
        assert now["min_clearance_mm"] == pytest.approx(stored["min_clearance_mm"], abs=0.01)
        assert now["landed_share"] == pytest.approx(stored["landed_share"], abs=1e-4)


def test_the_table_shows_both_verdicts(rows):
    text = format_outcomes(rows, optimum=rows[0]["policy"]).splitlines()
    assert len(text) == len(rows) + 1 and "ballistic" in text[0] and "physics" in text[0]
