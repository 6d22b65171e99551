"""The checks of notebooks 04 and 05: the reference answer passes, an unfinished stub is
"not done yet", and each named mistake gets its own message."""

import math

import numpy as np
import pytest

from apbi_lite import exercises
from apbi_lite.exercises.study import Y_CHANGES, hit_probability, true_direction

SIGMA_DIVISOR = {"1-sigma": 2, "1.5-sigma": 3, "2-sigma": 4, "3-sigma": 6, "uniform-variance": math.sqrt(12)}


def stub(*args, **kwargs):
    raise NotImplementedError


# --- 04: sigma ---------------------------------------------------------------------

def test_sigma_reference_passes():
    fb = exercises.check_sigma(lambda lo, hi, rule: (hi - lo) / SIGMA_DIVISOR[rule])
    assert fb.done and fb.passed


@pytest.mark.parametrize("wrong, says", [
    (lambda lo, hi, rule: (hi - lo) / {"1-sigma": 1, "1.5-sigma": 1.5, "2-sigma": 2, "3-sigma": 3,
                                       "uniform-variance": math.sqrt(12)}[rule], "divide the width by 2k"),
    (lambda lo, hi, rule: (hi - lo) / SIGMA_DIVISOR[rule] if rule != "uniform-variance" else (hi - lo) ** 2 / 12,
     "width^2 / 12 is the uniform's variance"),
    (lambda lo, hi, rule: ((hi - lo) / SIGMA_DIVISOR[rule]) ** 2, "that is the variance"),
    (lambda lo, hi, rule: (lo + hi) / 2, "that is the mean"),
    (lambda lo, hi, rule: 1.0, "expected"),
])
def test_sigma_mistakes_are_named(wrong, says):
    fb = exercises.check_sigma(wrong)
    assert fb.done and not fb.passed
    assert says in fb.messages[0]


def test_sigma_stub_and_crash():
    assert str(exercises.check_sigma(stub)).startswith("sigma rule: not done yet")
    fb = exercises.check_sigma(lambda lo, hi, rule: {}[rule])
    assert fb.done and not fb.passed and "raised KeyError" in fb.messages[0]


# --- 04: which way y moves ------------------------------------------------------------

#: Worked out by hand from the objective (notebook 04, section 4), not from the check.
EXPECTED = {
    "backup mean instead of sum": "down",
    "1 sample per mm instead of the dense limit": "down",
    "10 samples per mm instead of 1": "up",
    "gamma 0.5 instead of 0.95, dense limit": "same",
    "gamma 0.5 instead of 0.95, 1 sample per mm": "down",
    "observations max instead of sum": "down",
    "per-axis sample sets instead of shared, 300 samples": "same",
}


def test_true_directions_are_the_ones_worked_out_by_hand():
    assert set(Y_CHANGES) == set(EXPECTED)
    assert {c: true_direction(c)[0] for c in Y_CHANGES} == EXPECTED


def test_y_direction_reference_passes_and_a_wrong_one_is_explained():
    assert exercises.check_y_direction(lambda c: EXPECTED[c].upper()).passed
    wrong = dict(EXPECTED, **{"gamma 0.5 instead of 0.95, dense limit": "down"})
    fb = exercises.check_y_direction(lambda c: wrong[c])
    assert not fb.passed and len(fb.messages) == 1
    assert "you said down; y goes same, 42.534 -> 42.534 mm" in fb.messages[0] and "cancels" in fb.messages[0]


def test_y_direction_rejects_other_words():
    fb = exercises.check_y_direction(lambda c: "higher")
    assert not fb.passed and "answer 'up', 'down' or 'same'" in fb.messages[0]
    assert not exercises.check_y_direction(stub).done


# --- 05: share within -------------------------------------------------------------------

def test_share_within_reference_passes():
    fb = exercises.check_share_within(lambda p, o, mm: np.mean(np.all(np.abs(p - o) <= mm, axis=1)))
    assert fb.passed and "38.5% of 1000 seeds" in fb.messages[0]


@pytest.mark.parametrize("wrong, says", [
    (lambda p, o, mm: np.mean(np.any(np.abs(p - o) <= mm, axis=1)), "ANY axis"),
    (lambda p, o, mm: np.mean(np.linalg.norm(p - o, axis=1) <= mm), "Euclidean"),
    (lambda p, o, mm: np.mean(np.abs(p - o) <= mm), "single coordinates"),
    (lambda p, o, mm: np.mean(np.all(p - o <= mm, axis=1)), "absolute error"),
    (lambda p, o, mm: np.mean(np.all(np.abs(p - o) < mm, axis=1)), "strict '<'"),
    (lambda p, o, mm: 100 * np.mean(np.all(np.abs(p - o) <= mm, axis=1)), "percentage"),
    (lambda p, o, mm: 0.5, "expected 0.3850, got 0.5000"),
])
def test_share_within_mistakes_are_named(wrong, says):
    fb = exercises.check_share_within(wrong)
    assert fb.done and not fb.passed and says in fb.messages[0]


def test_share_within_stub():
    assert not exercises.check_share_within(stub).done


# --- 05: a sample within 1 mm -------------------------------------------------------

def test_hit_probability_closed_form():
    assert hit_probability(1) == pytest.approx(2 / 150)
    assert hit_probability(54) == pytest.approx(0.5156, abs=1e-4)
    # against counting: P(none of n) on a 150-point lattice where 2 points are within 1 mm
    assert hit_probability(3) == pytest.approx(1 - (148 / 150) ** 3)


def test_hit_probability_reference_passes_and_quotes_the_study():
    fb = exercises.check_hit_probability(lambda n, mm=1.0, width=150.0: 1 - (1 - 2 * mm / width) ** n)
    assert fb.passed and "n = 54: 0.516 vs" in fb.messages[0]


@pytest.mark.parametrize("wrong, says", [
    (lambda n, mm=1.0, width=150.0: 1 - (1 - mm / width) ** n, "one side only"),
    (lambda n, mm=1.0, width=150.0: (1 - 2 * mm / width) ** n, "NO sample"),
    (lambda n, mm=1.0, width=150.0: (2 * mm / width) ** n, "EVERY sample"),
    (lambda n, mm=1.0, width=150.0: min(1.0, n * 2 * mm / width), "counts overlaps twice"),
    (lambda n, mm=1.0, width=150.0: 1 - (1 - 2 * mm / 300) ** n, "or a width of 300 mm"),  # the same number
])
def test_hit_probability_mistakes_are_named(wrong, says):
    fb = exercises.check_hit_probability(wrong)
    assert fb.done and not fb.passed and says in fb.messages[0]
