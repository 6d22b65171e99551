"""The checks of notebooks 04 and 05: the reference answer passes, an unfinished stub is
"not done yet", and each named mistake gets its own message."""

import math

import numpy as np
import pytest

from apbi_lite import exercises
from apbi_lite.exercises.study import Y_CHANGES, Y_HINTS, hit_probability, true_direction


def stub(*args, **kwargs):
    raise NotImplementedError


# --- 04: the expected summed backup --------------------------------------------------

def reference_backup(n, reward, observation, interval):
    """By hand: n / width x N(m1; m2, s1^2 + s2^2) x the product Gaussian's mass on [lo, hi]."""
    (m1, s1), (m2, s2), (lo, hi) = reward, observation, interval
    v = s1**2 * s2**2 / (s1**2 + s2**2)
    m = v * (m1 / s1**2 + m2 / s2**2)
    scale = math.exp(-((m1 - m2) ** 2) / (2 * (s1**2 + s2**2))) / math.sqrt(2 * math.pi * (s1**2 + s2**2))
    phi = lambda t: 0.5 * (1 + math.erf(t / math.sqrt(2)))  # noqa: E731
    return n / (hi - lo) * scale * (phi((hi - m) / math.sqrt(v)) - phi((lo - m) / math.sqrt(v)))


def test_expected_backup_reference_passes():
    fb = exercises.check_expected_backup(reference_backup)
    assert fb.passed, str(fb)


def test_expected_backup_agrees_with_a_monte_carlo_sum():
    """The reference itself, against the average of Algorithm 4's sum over many draws."""
    rng = np.random.default_rng(0)
    u = rng.uniform(0, 150, size=(20_000, 54))
    pdf = lambda x, m, s: np.exp(-0.5 * ((x - m) / s) ** 2) / (s * math.sqrt(2 * math.pi))  # noqa: E731
    sums = (pdf(u, 42, 1) * pdf(u, 42.5, 0.75)).sum(axis=1)
    assert sums.mean() == pytest.approx(reference_backup(54, (42, 1), (42.5, 0.75), (0, 150)), rel=0.02)


@pytest.mark.parametrize("wrong, says", [
    (lambda n, r, z, iv: reference_backup(n, r, z, iv) * (iv[1] - iv[0]), "density 1 / (hi - lo)"),
    (lambda n, r, z, iv: reference_backup(1, r, z, iv), "the mean backup"),
    (lambda n, r, z, iv: reference_backup(n, r, z, (-1e9, 1e9)) * 2e9 / (iv[1] - iv[0]), "whole line"),
    (lambda n, r, z, iv: reference_backup(n, r, z, iv) / (reference_backup(1, r, z, (-1e9, 1e9)) * 2e9),
     "left out the product's scale"),
    (lambda n, r, z, iv: reference_backup(n, r, z, iv) / (reference_backup(1, r, z, (-1e9, 1e9)) * 2e9)
     * math.exp(-((r[0] - z[0]) ** 2) / (2 * (r[1] + z[1]) ** 2)) / (math.sqrt(2 * math.pi) * (r[1] + z[1])),
     "you added the sds, not the variances"),
])
def test_expected_backup_mistakes_are_named(wrong, says):
    fb = exercises.check_expected_backup(wrong)
    assert not fb.passed and says in fb.messages[0], str(fb)


def test_expected_backup_by_a_numerical_integral_passes_and_a_near_miss_is_told_how_near():
    """np.trapezoid on a fine grid is right to about 1e-8: it passes. An answer 0.1% off
    is told the relative difference, not two numbers that print alike."""
    def trapezoid(n, reward, observation, interval):
        u = np.linspace(*interval, 300_001)
        pdf = lambda x, m, s: np.exp(-0.5 * ((x - m) / s) ** 2) / (s * math.sqrt(2 * math.pi))  # noqa: E731
        return n / (interval[1] - interval[0]) * np.trapezoid(pdf(u, *reward) * pdf(u, *observation), u)
    assert exercises.check_expected_backup(trapezoid).passed
    fb = exercises.check_expected_backup(lambda n, r, z, iv: 1.001 * reference_backup(n, r, z, iv))
    assert not fb.passed and "relative difference 0.001" in fb.messages[0], str(fb)


def test_expected_backup_that_does_not_grow_is_told_so():
    fb = exercises.check_expected_backup(lambda n, r, z, iv: 0.01)
    assert not fb.passed and "grow linearly in n" in fb.messages[0]
    assert str(exercises.check_expected_backup(stub)).startswith("expected summed backup: not done yet")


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


def test_y_direction_reference_passes_and_a_wrong_one_gets_a_hint_not_the_answer():
    right = exercises.check_y_direction(lambda c: EXPECTED[c].upper())
    assert right.passed
    # all right: the numbers and the reason for each change, as the exercise promises
    assert len(right.messages) == 1 + len(Y_CHANGES), str(right)
    assert any("'backup mean instead of sum': right, 42.534 -> 42.324 mm" in m for m in right.messages)
    change = "gamma 0.5 instead of 0.95, dense limit"
    wrong = dict(EXPECTED, **{change: "down"})
    fb = exercises.check_y_direction(lambda c: wrong[c])
    assert not fb.passed
    about_it = [m for m in fb.messages if change in m]
    assert about_it == [f"'{change}': not down; think again: {Y_HINTS[change]}"]
    assert "same" not in about_it[0] and "42.534" not in about_it[0] and "cancels" not in about_it[0]
    assert "6 of 7 right" in fb.messages
    assert any("'backup mean instead of sum': right, 42.534 -> 42.324 mm" in m for m in fb.messages)


def test_y_direction_reveals_no_answer_the_student_has_not_got_right():
    """All wrong: no message holds a direction word other than the one the student gave,
    nor any explanation of the right one."""
    opposite = {"up": "down", "down": "up", "same": "up"}
    fb = exercises.check_y_direction(lambda c: opposite[EXPECTED[c]])
    text = str(fb)
    assert "0 of 7 right" in text and "right," not in text
    for change, (_, _, _, why) in Y_CHANGES.items():
        line = next(m for m in fb.messages if m.startswith(f"'{change}'"))
        assert f"not {opposite[EXPECTED[change]]};" in line and why not in line and " -> " not in line
        assert EXPECTED[change] not in line.replace(Y_HINTS[change], "").split(";")[0].replace("not ", "", 1)


def test_every_change_has_a_hint_that_names_no_direction():
    assert set(Y_HINTS) == set(Y_CHANGES)
    for hint in Y_HINTS.values():
        assert not {"up", "down", "same", "higher", "lower"} & set(hint.replace("?", " ").replace(",", " ").split())


def test_y_direction_rejects_other_words():
    fb = exercises.check_y_direction(lambda c: "higher")
    assert not fb.passed and "answer 'up', 'down' or 'same'" in fb.messages[0]
    assert not exercises.check_y_direction(stub).done


# --- 05: share within -------------------------------------------------------------------

def test_share_within_reference_passes():
    fb = exercises.check_share_within(lambda p, o, mm: np.mean(np.all(np.abs(p - o) <= mm, axis=1)))
    assert fb.passed and "38.5% [35.5, 41.6] of 1000 seeds" in fb.messages[0]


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
