"""The study engine: vectorised over seeds, it must give each seed's own solve."""

import numpy as np
import pytest

from apbi_lite import paper_task, solve, study
from apbi_lite.errors import InputError
from apbi_lite.readings import DEFAULT


@pytest.mark.parametrize("reading", [DEFAULT, DEFAULT.with_(sample_sets="per-axis", rounding="none")])
def test_each_seeds_row_is_that_seeds_solve(reading):
    result = study(paper_task(), samples=[20, 54], seeds=[0, 5, 9], reading=reading)
    for row in result.rows:
        for i, seed in enumerate(result.seeds):
            expected = solve(paper_task(), n_samples=row.samples, seed=int(seed), reading=reading).as_array()
            np.testing.assert_array_equal(row.picks[i], expected)


def test_statistics_are_computed_from_the_errors():
    row = study(samples=[54], seeds=200).rows[0]
    optimum = solve(method="closed-form").as_array()
    dist = np.linalg.norm(row.picks - optimum, axis=1)
    assert row.median_error_mm == pytest.approx(np.median(dist))
    assert row.p95_error_mm == pytest.approx(np.percentile(dist, 95))
    assert row.within(2.0) == pytest.approx(np.mean(np.abs(row.picks - optimum).max(axis=1) <= 2.0))
    assert 0 < row.within(1.0) < row.within(2.0) < 1


def test_records_and_csv_hold_every_count():
    result = study(samples=[20, 300], seeds=50)
    records = result.records()
    assert [r["samples"] for r in records] == [20, 300]
    assert set(records[0]) >= {"samples", "median_error_mm", "p95_error_mm", "within_1mm", "within_2mm"}
    assert records[1]["median_error_mm"] < records[0]["median_error_mm"]
    assert result.csv().splitlines()[0].startswith("samples,median_error_mm")
    assert len(result.csv().splitlines()) == 3


def test_settled_share_compares_with_the_largest_count():
    result = study(samples=[54, 300], seeds=100)
    last = result.row(300).picks
    expected = np.mean(np.abs(result.row(54).picks - last).max(axis=1) <= 2)
    assert result.settled_share(54) == pytest.approx(expected)
    assert result.settled_share(300) == 1.0


def test_seeds_beyond_one_block_are_all_used(monkeypatch):
    import apbi_lite.convergence.study as study_module

    monkeypatch.setattr(study_module, "SEED_BLOCK", 7)
    blocked = study(samples=[40], seeds=20).rows[0].picks
    monkeypatch.undo()
    np.testing.assert_array_equal(blocked, study(samples=[40], seeds=20).rows[0].picks)


@pytest.mark.parametrize("kwargs, field", [({"seeds": 0}, "seeds"), ({"seeds": [-1]}, "seed"),
                                            ({"samples": []}, "samples"), ({"samples": [0]}, "samples")])
def test_bad_study_arguments(kwargs, field):
    with pytest.raises(InputError, match=f"^{field}:"):
        study(**kwargs)
