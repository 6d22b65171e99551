"""Shares over seeds and their intervals, against hand-worked values and a peer library."""

import numpy as np
import pytest
from scipy.stats import binomtest

from apbi_lite import share_within
from apbi_lite.results import CountStats, wilson_interval


def test_wilson_interval_by_hand_for_75_of_1000():
    # p = 0.075, z = 1.959964, z^2/n = 0.0038415; centre = (0.075 + 0.0019207) / 1.0038415 = 0.0766264,
    # half = 1.959964 / 1.0038415 * sqrt(0.075 * 0.925 / 1000 + 0.0038415 / 4000) = 0.0163746
    low, high = wilson_interval(75, 1000)
    assert low == pytest.approx(0.0766264 - 0.0163746, abs=2e-6)
    assert high == pytest.approx(0.0766264 + 0.0163746, abs=2e-6)


@pytest.mark.parametrize("k, n", [(0, 10), (1, 10), (81, 263), (75, 1000), (999, 1000), (1000, 1000)])
def test_wilson_interval_matches_scipy(k, n):
    peer = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    np.testing.assert_allclose(wilson_interval(k, n), (peer.low, peer.high), atol=1e-12)


def test_newcombes_published_example():
    # Newcombe (1998), Statistics in Medicine 17, 857-872: 81/263 -> 0.2553 to 0.3662
    low, high = wilson_interval(81, 263)
    assert (round(low, 4), round(high, 4)) == (0.2553, 0.3662)


@pytest.mark.parametrize("k, n", [(-1, 10), (11, 10), (0, 0)])
def test_wilson_interval_rejects_impossible_counts(k, n):
    with pytest.raises(ValueError):
        wilson_interval(k, n)


def test_a_rows_interval_is_the_wilson_interval_of_its_share():
    errors = np.array([[0.5, 0.2], [1.5, 0.0], [0.0, 1.0], [3.0, 3.0]])
    row = CountStats(10, None, errors, errors, np.zeros(2), 0.0)
    assert row.within(1.0) == 0.5 == share_within(errors, 1.0)
    assert row.within_interval(1.0) == wilson_interval(2, 4)


def test_a_study_s_json_and_csv_carry_each_share_s_wilson_interval():
    from scipy.stats import binomtest

    from apbi_lite.solver import study

    result = study(samples=[54], seeds=200)
    (record,) = result.records()
    row = result.rows[0]
    for mm in (1, 2):
        k = int(np.sum(np.all(np.abs(row.errors) <= mm + 1e-9, axis=1)))
        peer = binomtest(k, 200).proportion_ci(confidence_level=0.95, method="wilson")
        assert record[f"within_{mm}mm"] == pytest.approx(k / 200, abs=1e-4)
        assert record[f"within_{mm}mm_ci"] == pytest.approx([peer.low, peer.high], abs=1e-4)
    header, values = result.csv().splitlines()
    csv_row = dict(zip(header.split(","), map(float, values.split(","))))
    assert [csv_row["within_1mm_ci_low"], csv_row["within_1mm_ci_high"]] == record["within_1mm_ci"]
    assert row.within_text(1) in result.table()


def test_share_text_formats_like_the_notebooks():
    from apbi_lite.results import share_text

    assert share_text(0.075, wilson_interval(75, 1000)) == "7.5% [6.0, 9.3]"
