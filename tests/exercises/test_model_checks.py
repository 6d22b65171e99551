"""The checks of notebooks 02-03's exercises: a right answer passes, an unfinished stub is
"not done yet", and each common mistake is named for what it is."""

import math

import numpy as np
import pytest

from apbi_lite.exercises import model as ex
from apbi_lite.readings import SIGMA_DIVISORS


def stub(*args):
    raise NotImplementedError


def _gaussian(mean_of, sd_of, two=2.0, front=None):
    """A belief answer built from how it computes the mean, the sd and the front factor."""
    def belief(u, lo, hi, rule):
        m, s = mean_of(lo, hi), sd_of(lo, hi, rule)
        factor = 1 / (s * np.sqrt(2 * np.pi)) if front is None else front(s)
        return factor * np.exp(-((u - m) ** 2) / (two * s * s))
    return belief


def midpoint(lo, hi):
    return (lo + hi) / 2


def rule_sd(lo, hi, rule):
    return (hi - lo) / SIGMA_DIVISORS[rule]


def test_belief_check_passes_the_right_answer_and_waits_for_a_stub():
    good = ex.check_belief(_gaussian(midpoint, rule_sd))
    assert good.passed and "correct" in str(good)
    assert not ex.check_belief(stub).done


def test_belief_check_wants_a_function_of_arrays():
    """The exercise asks for a function of NumPy arrays: one built on math.exp is not
    correct, nor one that returns a number; a loop that returns a list of the right
    values is told to return an array, not to use np.exp."""
    def scalar(u, lo, hi, rule):
        m, s = midpoint(lo, hi), rule_sd(lo, hi, rule)
        return math.exp(-((u - m) ** 2) / (2 * s * s)) / (s * math.sqrt(2 * math.pi))
    for answer in (scalar, lambda u, lo, hi, rule: 0.1):
        feedback = ex.check_belief(answer)
        assert feedback.done and not feedback.passed
        assert "use np.exp, not math.exp" in str(feedback), str(feedback)

    def loop(u, lo, hi, rule):
        return [scalar(v, lo, hi, rule) for v in u]
    feedback = str(ex.check_belief(loop))
    assert "it returned a list" in feedback and "math.exp" not in feedback, feedback


def test_belief_check_tells_a_float32_density_its_precision_not_its_shape():
    """Right to float32's digits is a precision slip, not 'not a Gaussian'."""
    def single(u, lo, hi, rule):
        return _gaussian(midpoint, rule_sd)(u.astype(np.float32), lo, hi, rule).astype(np.float32)
    feedback = str(ex.check_belief(single))
    assert "your array is float32; compute in float64" in feedback and "not a Gaussian" not in feedback, feedback
    wrong_single = str(ex.check_belief(lambda u, lo, hi, rule: single(u, lo, lo + 2 * (hi - lo), rule)))
    assert "float32" not in wrong_single, wrong_single   # a wrong float32 answer is told what is wrong


def test_belief_check_names_a_variance_of_width_over_divisor_not_another_rule():
    """sqrt(9 / 4) = 1.5 = 9 / 6: on [35, 44] alone the variance mistake looks like the
    3-sigma rule's sd; on every case together it is the variance mistake."""
    feedback = str(ex.check_belief(_gaussian(midpoint, lambda lo, hi, rule: math.sqrt(rule_sd(lo, hi, rule)))))
    assert "you used width / divisor as the variance sigma^2" in feedback, feedback
    assert "rule's:" not in feedback


def test_belief_check_names_one_other_rule_used_for_every_interval():
    feedback = str(ex.check_belief(_gaussian(midpoint, lambda lo, hi, rule: (hi - lo) / 6)))
    assert "the 3-sigma rule's: use the rule you are given on every interval" in feedback, feedback


@pytest.mark.parametrize("answer, says", [
    (_gaussian(lambda lo, hi: lo, rule_sd), "centred at P_min"),
    (_gaussian(lambda lo, hi: hi, rule_sd), "centred at P_max"),
    (_gaussian(lambda lo, hi: (hi - lo) / 2, rule_sd), "half the width"),
    (_gaussian(lambda lo, hi: 41.0, rule_sd), "centred at 41"),
    (_gaussian(midpoint, lambda lo, hi, rule: (hi - lo) / 4), "the 2-sigma rule's"),
    (_gaussian(midpoint, lambda lo, hi, rule: (hi - lo) / 2), "the 1-sigma rule's"),
    (_gaussian(midpoint, lambda lo, hi, rule: rule_sd(lo, hi, rule) ** 2), "sigma^2"),
    (_gaussian(midpoint, lambda lo, hi, rule: hi - lo), "the whole width"),
    (_gaussian(midpoint, rule_sd, two=1.0), "you left out the 2"),
    (_gaussian(midpoint, rule_sd, front=lambda s: 1.0), "peak is 1"),
    (_gaussian(midpoint, rule_sd, front=lambda s: 1 / (s * s * np.sqrt(2 * np.pi))), "1 / (sigma^2 sqrt(2 pi))"),
    (_gaussian(midpoint, rule_sd, front=lambda s: 1 / np.sqrt(2 * np.pi)), "divide by sigma too"),
    (lambda u, lo, hi, rule: -_gaussian(midpoint, rule_sd)(u, lo, hi, rule), "never negative"),
    (lambda u, lo, hi, rule: np.zeros_like(u), "0 everywhere"),
])
def test_belief_check_names_the_mistake(answer, says):
    feedback = ex.check_belief(answer)
    assert feedback.done and not feedback.passed
    assert says in str(feedback), str(feedback)


def calc_val(u, R, gamma, next_samples, R_next, Z_next):
    return R(u) + gamma * sum(R_next(v) * 1.0 * Z_next(v) for v in next_samples)


def test_calc_val_check_passes_the_right_answer_and_waits_for_a_stub():
    assert ex.check_calc_val(calc_val).passed
    assert ex.check_calc_val(lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Rn(U) * Zn(U))).passed
    assert not ex.check_calc_val(stub).done


@pytest.mark.parametrize("answer, says", [
    (lambda u, R, gamma, U, Rn, Zn: R(u) + np.sum(Rn(U) * Zn(U)), "forgot gamma"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.mean(Rn(U) * Zn(U)), "the mean over the next samples"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.max(Rn(U) * Zn(U)), "the largest term alone"),
    (lambda u, R, gamma, U, Rn, Zn: gamma * np.sum(Rn(U) * Zn(U)), "add the current sample's reward"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) * gamma * np.sum(Rn(U) * Zn(U)), "not a product"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Rn(U)) * np.sum(Zn(U)), "term by term"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Rn(U)), "the rewards alone"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(R(U) * Zn(U)), "this horizon's reward R in place of R_next"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Rn(U) + Zn(U)), "a backup of R_next(u') + Z_next(u')"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Zn(U)), "the observation function alone"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * Rn(u) * Zn(u), "does not depend on u"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * len(U) * Rn(u) * Zn(u), "evaluated at the current sample u"),
    (lambda u, R, gamma, U, Rn, Zn: np.array([1.0, 2.0]), "return one number"),
    (lambda u, R, gamma, U, Rn, Zn: 0.25, "expected alpha(u)"),
])
def test_calc_val_check_names_the_mistake(answer, says):
    feedback = ex.check_calc_val(answer)
    assert feedback.done and not feedback.passed
    assert says in str(feedback), str(feedback)


def test_pick_prediction_check():
    assert ex.check_pick_prediction(lambda: {"x": 38, "y": 43, "z": 40}).passed
    assert ex.check_pick_prediction(lambda: (38.0, 43.0, 40.0)).passed
    assert not ex.check_pick_prediction(stub).done
    reward_only = str(ex.check_pick_prediction(lambda: {"x": 40, "y": 43, "z": 40}))
    assert "x: 40 is the sample where the main sensor's reward R is largest" in reward_only and "z:" not in reward_only
    beliefs_only = str(ex.check_pick_prediction(lambda: {"x": 38, "y": 43, "z": 41}))
    assert "z: 41 is the sample where the observers' beliefs add up highest" in beliefs_only
    assert "not one of the samples" in str(ex.check_pick_prediction(lambda: (37, 43, 40)))
    assert "give one sample per axis" in str(ex.check_pick_prediction(lambda: (38, 43)))
    other = str(ex.check_pick_prediction(lambda: (38, 38, 40)))
    assert "y: 38 is not the best sample" in other and "% of the best" in other
    assert "compute V" not in other   # the exercise says: without running apbi


def test_pick_prediction_samples_separate_the_shortcuts_from_apbi():
    """On PREDICTION_SAMPLES each shortcut a student may reason by (nearest the fused
    mean, nearest the dense-limit optimum, the main sensor alone, the observers alone)
    misses APBI's pick on some axis, and is told so by name."""
    fused = {"x": 38, "y": 41, "z": 40}      # nearest (37.61, 41.60, 39.80): notebook 02's fusion
    dense = {"x": 36, "y": 43, "z": 40}      # nearest (36.59, 42.53, 39.90): the dense limit
    assert "y: 41 is what more than one shortcut gives: the sample nearest the four sensors' fused mean" in \
        str(ex.check_pick_prediction(lambda: fused))
    assert "the sample nearest the dense-limit optimum" in str(ex.check_pick_prediction(lambda: dense))
    assert "x: 36" in str(ex.check_pick_prediction(lambda: dense))


def axis_value(g, a, u, u_next, gamma):
    b, R = g.belief(a, u), g.reward(a, u)
    alpha = 0.0 if u_next is None else (g.reward(a + 1, u_next) * g.belief(a + 1, u_next)).sum(axis=1)[:, None]
    return (b * (R + gamma * alpha)).sum(axis=0)


def _variant(**how):
    """An axis_value answer with one slip in it."""
    def answer(g, a, u, u_next, gamma):
        b, R = g.belief(a, u), g.reward(a, u)
        if u_next is None:
            terms = np.zeros((b.shape[0], 1))
        elif how.get("current_axis"):
            terms = g.reward(a, u) * g.belief(a, u)
        elif how.get("previous_axis"):
            terms = g.reward(a - 1, u_next) * g.belief(a - 1, u_next)
        else:
            terms = g.reward(a + 1, u_next) * g.belief(a + 1, u_next)
        alpha = (terms.mean(axis=1) if how.get("mean") else terms.sum(axis=1))[:, None]
        if how.get("shared"):
            alpha = alpha.sum()
        gam = 1.0 if how.get("no_gamma") else gamma
        v = b * R + gam * alpha if how.get("outside") else b * (R + gam * alpha)
        if how.get("per_observer"):
            return v
        return v.max(axis=0) if how.get("max") else v.sum(axis=0)
    return answer


def test_axis_value_check_passes_the_right_answer_and_waits_for_a_stub():
    assert ex.check_axis_value(axis_value).passed
    assert ex.check_axis_value(_variant()).passed
    assert not ex.check_axis_value(stub).done


@pytest.mark.parametrize("how, says", [
    ({"no_gamma": True}, "you forgot gamma"),
    ({"max": True}, "the best observer"),
    ({"mean": True}, "the mean over the next samples"),
    ({"outside": True}, "outside the belief"),
    ({"shared": True}, "one alpha' summed over all observers"),
    ({"current_axis": True}, "reads the current axis"),
    ({"previous_axis": True}, "your backup reads axis a - 1 (the paper's h - 1)"),
    ({"per_observer": True}, "per observer"),
])
def test_axis_value_check_names_the_mistake(how, says):
    feedback = ex.check_axis_value(_variant(**how))
    assert feedback.done and not feedback.passed
    assert says in str(feedback), str(feedback)


def test_axis_value_check_explains_a_crash_on_the_last_axis_and_catches_a_left_out_backup():
    def no_last_case(g, a, u, u_next, gamma):
        alpha = (g.reward(a + 1, u_next) * g.belief(a + 1, u_next)).sum(axis=1)[:, None]
        return (g.belief(a, u) * (g.reward(a, u) + gamma * alpha)).sum(axis=0)
    assert "where u_next is None" in str(ex.check_axis_value(no_last_case))
    reward_only = str(ex.check_axis_value(lambda g, a, u, u_next, gamma: (g.belief(a, u) * g.reward(a, u)).sum(axis=0)))
    assert "left out the backup" in reward_only
    hard_coded = str(ex.check_axis_value(lambda g, a, u, u_next, gamma: axis_value(g, a, u, u_next, 0.95)))
    assert "a changed task" in hard_coded


def test_axis_value_check_names_the_shapes_when_alpha_does_not_broadcast():
    """alpha' summed without keepdims is (observers,): adding it to R of shape (n,) fails,
    and the check says which shapes fit instead of passing NumPy's error on alone."""
    def flat(g, a, u, u_next, gamma):
        b, R = g.belief(a, u), g.reward(a, u)
        alpha = 0.0 if u_next is None else (g.reward(a + 1, u_next) * g.belief(a + 1, u_next)).sum(axis=1)
        return (b * (R + gamma * alpha)).sum(axis=0)
    feedback = str(ex.check_axis_value(flat))
    assert "could not be broadcast" in feedback and "shape (observers, 1) = (3, 1)" in feedback, feedback
    assert "(observers, n) = (3, 7)" in feedback, feedback
