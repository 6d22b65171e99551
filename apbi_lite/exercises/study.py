"""Checks for the exercises of notebooks 04 (reading the paper) and 05 (the sample-count study)."""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial

import numpy as np

from ..convergence.study import uniform_study
from ..exact import closed_form
from ..gaussian import pdf, product
from ..readings import DEFAULT
from ..sampling import uniform_samples
from ..task import paper_task, with_gamma
from .checking import Feedback, diagnose, first_mistake, run_check

# --- Notebook 04, exercise 1: the summed backup's expectation grows linearly in n ----

#: (reward R = (mean, sd), observation Z = (mean, sd), sampling interval) to try, in mm:
#: Table 1's y (main, observer 1) on 0..150, and a pair near the interval's end, where
#: part of the product's mass falls outside the samples' reach.
_BACKUP_CASES = [((42.0, 1.0), (42.5, 0.75), (0.0, 150.0)), ((148.0, 2.0), (149.0, 3.0), (0.0, 150.0))]
_BACKUP_COUNTS = (1, 54, 300)


def _product_integral(reward, observation, interval) -> tuple[float, float]:
    """The integral of R Z over the interval (by scipy's quad: independent of the closed
    form the student derives), and over the whole line."""
    from scipy.integrate import quad

    def integrand(u: float) -> float:
        return float(pdf(u, *reward) * pdf(u, *observation))

    scale, peak = (float(v) for v in product(reward[0], reward[1], observation[0], observation[1])[:2])
    inside = quad(integrand, *interval, points=[min(max(peak, interval[0]), interval[1])], limit=200)[0]
    return inside, scale


_BACKUP_MISTAKES: list[tuple[Callable[..., float | None], str]] = [
    (lambda n, r, z, iv, inside, line: n * inside,
     "you multiplied the integral by n: each sample is uniform on [lo, hi], so one term's expectation is the "
     "integral times the density 1 / (hi - lo)"),
    (lambda n, r, z, iv, inside, line: inside / (iv[1] - iv[0]),
     "that is one term's expectation (the mean backup); Algorithm 4 adds n of them"),
    (lambda n, r, z, iv, inside, line: n / (iv[1] - iv[0]) * line,
     "you integrated over the whole line; the samples, and so the sum, only cover [lo, hi]: use the product "
     "Gaussian's mass there"),
    (lambda n, r, z, iv, inside, line: n / (iv[1] - iv[0]) * inside / line,
     "you left out the product's scale N(m1; m2, s1^2 + s2^2): R Z is that scale times a normalised Gaussian"),
    (lambda n, r, z, iv, inside, line: n / (iv[1] - iv[0]) * inside / line * float(pdf(r[0], z[0], r[1] + z[1])),
     "your scale is N(m1; m2, (s1 + s2)^2): you added the sds, not the variances; the scale of a product of "
     "Gaussians is N(m1; m2, s1^2 + s2^2)"),
]


NOT_LINEAR = "it should grow linearly in n (300 samples: 300 times one sample's)"


def check_expected_backup(answer: Callable[[int, tuple, tuple, tuple], float]) -> Feedback:
    """Check ``answer(n, reward, observation, interval)``: the expectation of Algorithm 4's
    summed backup, sum over n uniform samples u' on the interval of R(u') Z(u'), with R
    and Z Gaussians given as (mean, sd)."""

    def compare() -> list[str]:
        for reward, observation, interval in _BACKUP_CASES:
            inside, line = _product_integral(reward, observation, interval)
            got = {n: float(answer(n, reward, observation, interval)) for n in _BACKUP_COUNTS}
            for n in _BACKUP_COUNTS:
                expected = n / (interval[1] - interval[0]) * inside
                args = (n, reward, observation, interval, inside, line)
                if _same(got[n], expected):
                    continue
                why = (first_mistake(got[n], _BACKUP_MISTAKES, args, partial(_near_wrong, expected))
                       or f"expected {expected:.10g}, got {got[n]:.10g} (relative difference "
                          f"{abs(got[n] - expected) / abs(expected):.2g}; within {SAME_REL:g} counts as right)")
                if not math.isclose(got[_BACKUP_COUNTS[-1]], _BACKUP_COUNTS[-1] * got[1], rel_tol=1e-6):
                    why += f"; and {NOT_LINEAR}"
                return [f"R = N{reward}, Z = N{observation} on {list(interval)}, n = {n}: {why}"]
        return []

    return run_check("expected summed backup", compare,
                     "n / (hi - lo) x scale x mass: linear in n, so the backup outgrows the reward term")


#: How close an expected backup must be (relative): a numerical integral (np.trapezoid on a
#: fine grid, scipy's quad) is right to about 1e-8 and should pass; a slip is off by far more.
SAME_REL = 1e-6


def _same(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=SAME_REL)


def _near_wrong(expected: float, got: float, wrong: float) -> bool:
    """Like :func:`_wrong_and_same`, to the precision of a numerical integral."""
    return not math.isclose(wrong, expected, rel_tol=SAME_REL) and math.isclose(got, wrong, rel_tol=SAME_REL)


def _wrong_and_same(expected: float, got: float, wrong: float) -> bool:
    """``got`` is the mistake's answer, and that answer is not (by chance) the right one."""
    return not math.isclose(wrong, expected, abs_tol=1e-12) and math.isclose(got, wrong, abs_tol=1e-12)


# --- Notebook 04, exercise 2: which way does y move? ---------------------------------

def _y(task=None, reading=DEFAULT, density=None) -> float:
    return float(closed_form(task or paper_task(), reading, density)[1])


#: Each change: (what it compares, y before, y after, why). Computed when checked.
Y_CHANGES: dict[str, tuple[str, Callable[[], float], Callable[[], float], str]] = {
    "backup mean instead of sum": (
        "dense limit, default reading vs backup='mean'", lambda: _y(), lambda: _y(reading=DEFAULT.with_(backup="mean")),
        "the mean backup does not grow with n, so the reward (the main sensor's y, midpoint 42 mm) keeps "
        "its pull on y"),
    "1 sample per mm instead of the dense limit": (
        "default reading, the limit vs density 1/mm", lambda: _y(), lambda: _y(density=1.0),
        "at a finite density the summed backup is finite, so the reward (midpoint 42 mm) still counts"),
    "10 samples per mm instead of 1": (
        "default reading, density 1/mm vs 10/mm", lambda: _y(density=1.0), lambda: _y(density=10.0),
        "more samples make the summed backup larger, so the reward counts less and y goes toward the limit"),
    "gamma 0.5 instead of 0.95, dense limit": (
        "dense limit, gamma 0.95 vs 0.5", lambda: _y(), lambda: _y(with_gamma(paper_task(), 0.5)),
        "in the limit the reward term vanishes on every axis with a next one, and gamma scales every "
        "backup term alike, so it cancels in the argmax"),
    "gamma 0.5 instead of 0.95, 1 sample per mm": (
        "density 1/mm, gamma 0.95 vs 0.5", lambda: _y(density=1.0),
        lambda: _y(with_gamma(paper_task(), 0.5), density=1.0),
        "at a finite density only gamma x density matters: halving gamma is like halving the samples"),
    "observations max instead of sum": (
        "dense limit, observations 'sum' vs 'max'", lambda: _y(), lambda: _y(reading=DEFAULT.with_(observations="max")),
        "the max keeps one observer's belief: observer 1's y (41..44 mm) peaks at its midpoint 42.5, "
        "below the sum's 42.53"),
    "per-axis sample sets instead of shared, 300 samples": (
        "300 samples, sample_sets 'shared' vs 'per-axis'",
        lambda: _y(density=300 / 150),
        lambda: _y(reading=DEFAULT.with_(sample_sets="per-axis"), density=[2.0, 1.0, 2.0]),
        "y's objective backs up from z's samples, and z's are still 300 on 0..150 mm; spreading y's own "
        "samples over 0..300 mm changes the density x backs up from, not y"),
}

_DIRECTIONS = ("up", "down", "same")


def true_direction(change: str) -> tuple[str, float, float]:
    """Which way the y optimum moves under ``change`` (a key of :data:`Y_CHANGES`), with
    the values before and after (mm); "same" when it moves less than 1e-6 mm."""
    _, before, after, _ = Y_CHANGES[change]
    b, a = before(), after()
    return ("same" if abs(a - b) < 1e-6 else "up" if a > b else "down"), b, a


#: For each change of :data:`Y_CHANGES`, what to think about when the prediction is wrong:
#: a pointer to the reasoning that does not give the direction away.
Y_HINTS: dict[str, str] = {
    "backup mean instead of sum": "does the mean backup grow with n as the sum does? Then how much does the "
                                  "reward R_y, midpoint 42 mm, weigh against it?",
    "1 sample per mm instead of the dense limit": "in the limit the summed backup outweighs the reward; at 1 sample "
                                                  "per mm it is finite: where does the reward then pull y?",
    "10 samples per mm instead of 1": "what do ten times as many samples do to the summed backup, and so to the "
                                      "weight of the reward against it?",
    "gamma 0.5 instead of 0.95, dense limit": "in the dense limit, what is left of y's objective once the reward "
                                              "term has vanished, and what does gamma multiply?",
    "gamma 0.5 instead of 0.95, 1 sample per mm": "at a finite density gamma enters only through gamma x "
                                                  "density (section 4): what else would scale that product "
                                                  "as halving gamma does?",
    "observations max instead of sum": "the max keeps the single best observer's belief: which observer is that on y, "
                                       "and where is its interval's midpoint?",
    "per-axis sample sets instead of shared, 300 samples": "y's backup is summed over the next axis's samples: "
                                                           "does their density change when each axis has its own set?",
}

#: An answer that is not one of the three words.
NOT_A_DIRECTION = "answer 'up', 'down' or 'same'"


def check_y_direction(answer: Callable[[str], str]) -> Feedback:
    """Check ``answer(change)``: "up", "down" or "same" for the y optimum under each
    change in :data:`Y_CHANGES`, against the closed form. A wrong prediction gets its
    hint (:data:`Y_HINTS`), not the answer; a right one, the numbers and why."""

    right: list[str] = []

    def compare() -> list[str]:
        wrong = []
        right.clear()
        for change, (what, _, _, why) in Y_CHANGES.items():
            said = answer(change)
            if not isinstance(said, str) or said.strip().lower() not in _DIRECTIONS:
                return [f"'{change}': {NOT_A_DIRECTION}, got {said!r}"]
            truth, before, after = true_direction(change)
            if said.strip().lower() != truth:
                wrong.append(f"'{change}': not {said.strip().lower()}; think again: {Y_HINTS[change]}")
            else:
                right.append(f"'{change}': right, {before:.3f} -> {after:.3f} mm ({what}): {why}")
        if not wrong:
            return []
        return [*wrong, f"{len(right)} of {len(Y_CHANGES)} right", *right]

    feedback = run_check("which way y moves", compare,
                         f"all {len(Y_CHANGES)} right: under the summed backup the reward pulls y toward 42 mm, "
                         "less the more samples there are")
    if feedback.passed:
        feedback.messages.extend(right)
    return feedback


# --- Notebook 05, exercise 1: the share of seeds within 2 mm --------------------------

def _reference_share(picks: np.ndarray, optimum: np.ndarray, mm: float) -> float:
    return float(np.mean(np.all(np.abs(picks - optimum) <= mm + 1e-9, axis=1)))


#: Misreadings of "within mm of the optimum on every axis": (share they give, what to say).
_SHARE_MISTAKES: list[tuple[Callable[[np.ndarray, np.ndarray, float], float], str]] = [
    (lambda p, o, mm: float(np.mean(np.any(np.abs(p - o) <= mm, axis=1))),
     "it matches 'within on ANY axis': a seed counts only when every axis is within (np.all over axis 1)"),
    (lambda p, o, mm: float(np.mean(np.linalg.norm(p - o, axis=1) <= mm)),
     "it matches the Euclidean distance; the share asks for each axis within mm (the max norm)"),
    (lambda p, o, mm: float(np.mean(np.abs(p - o) <= mm)),
     "it matches the share of single coordinates within mm; count seeds, with all their axes within"),
    (lambda p, o, mm: float(np.mean(np.all(p - o <= mm, axis=1))),
     "it matches the signed error: a pick far below the optimum is not within; take the absolute error"),
    (lambda p, o, mm: float(np.mean(np.all(np.abs(p - o) < mm, axis=1))),
     "it matches a strict '<': a pick exactly mm away counts as within (use '<=')"),
    (lambda p, o, mm: 100 * float(np.mean(np.all(np.abs(p - o) <= mm, axis=1))),
     "it matches a percentage; return a fraction between 0 and 1"),
]


def check_share_within(answer: Callable[[np.ndarray, np.ndarray, float], float]) -> Feedback:
    """Check ``answer(picks, optimum, mm)``: the share of seeds (rows of ``picks``,
    (seeds, axes) mm) within ``mm`` of ``optimum`` on every axis, as
    :meth:`apbi_lite.results.CountStats.within` computes it."""
    result = uniform_study(paper_task(), samples=[54, 300], seeds=1000)
    whole = np.array([37.0, 43.0, 40.0])
    # errors (2, 0, 0), (1.5, 1.5, 0), (1.5, 1.5, 1.5), (3, 0, 0), (-3, 0, 0): each misreading counts differently
    edge = whole + np.array([[2.0, 0, 0], [1.5, 1.5, 0], [1.5, 1.5, 1.5], [3.0, 0, 0], [-3.0, 0, 0]])
    cases = [
        ("54-sample picks vs the closed form, 2 mm", result.row(54).picks, result.optimum, 2.0),
        ("300-sample picks vs the closed form, 1 mm", result.row(300).picks, result.optimum, 1.0),
        ("five picks vs (37, 43, 40), 2 mm (one is exactly 2 mm off on x)", edge, whole, 2.0),
    ]

    def compare() -> list[str]:
        for name, picks, optimum, mm in cases:
            expected = _reference_share(picks, optimum, mm)
            got = float(answer(picks.copy(), optimum.copy(), mm))
            if math.isclose(got, expected, abs_tol=1e-12):
                continue
            why = first_mistake(got, _SHARE_MISTAKES, (picks, optimum, mm), partial(_wrong_and_same, expected))
            if why:
                return [f"{name}: {why}"]
            return [f"{name}: expected {expected:.4f}, got {got:.4f}"]
        return []

    return run_check("share within 2 mm", compare,
                     f"matches the study: {result.row(54).within_text(2.0)} of 1000 seeds are within 2 mm on "
                     f"every axis at 54 samples, {result.row(300).within_text(2.0)} at 300")


# --- Notebook 05, exercise 2: a sample within 1 mm of the optimum --------------------

def hit_probability(n: int, mm: float = 1.0, width: float = 150.0) -> float:
    """The chance that at least one of n uniform samples on an interval of ``width`` mm
    falls within ``mm`` of a point at least ``mm`` inside it: 1 - (1 - 2 mm / width)^n."""
    return 1.0 - (1.0 - 2.0 * mm / width) ** n


_HIT_MISTAKES: list[tuple[Callable[[int, float, float], float], str]] = [
    (lambda n, mm, w: 1 - (1 - mm / w) ** n,
     "it matches 1 - (1 - mm / 150)^n: a window on one side only (within mm of the optimum is a window "
     "2 mm wide), or a width of 300 mm (y's range; Definition 1 samples every axis on [0, h_min] = [0, 150])"),
    (lambda n, mm, w: (1 - 2 * mm / w) ** n,
     "that is the chance that NO sample falls within; take 1 minus it"),
    (lambda n, mm, w: (2 * mm / w) ** n,
     "that is the chance that EVERY sample falls within; at least one is 1 - P(none)"),
    (lambda n, mm, w: min(1.0, n * 2 * mm / w),
     "it matches n x 2 mm / width, which counts overlaps twice (it passes 1 at n = 75); use 1 - P(none)"),
]


def check_hit_probability(answer: Callable[..., float]) -> Feedback:
    """Check ``answer(n, mm=1.0, width=150.0)`` against the closed form, and report how it
    compares with the share of 1000 seeds in which a sample lands within 1 mm of y's
    optimum (default reading: samples rounded to whole mm, which changes nothing here:
    42 and 43 are the whole mm within 1 mm of 42.53, each 1/150 likely)."""
    cases = [(1, 1.0), (20, 1.0), (54, 1.0), (150, 1.0), (300, 1.0), (54, 2.0)]
    task = paper_task()
    y = task.axes.index("y")
    optimum = closed_form(task, DEFAULT)[y]
    draws = uniform_samples(task, 300, np.arange(1000), DEFAULT)[y]

    def empirical(n: int) -> float:
        return float(np.mean(np.any(np.abs(draws[:, :n] - optimum) <= 1.0, axis=1)))

    def compare() -> list[str]:
        for n, mm in cases:
            expected = hit_probability(n, mm, 150.0)
            got = float(answer(n, mm=mm, width=150.0))
            why = diagnose(got, expected, _same, _HIT_MISTAKES, (n, mm, 150.0),
                           f"expected {expected:.4f}, got {got:.4f}")
            if why:
                return [f"n = {n}, within {mm:g} mm: {why}"]
        return []

    note = "matches the closed form; the study's 1000 seeds (y within 1 mm): " + ", ".join(
        f"n = {n}: {hit_probability(n):.3f} vs {empirical(n):.3f}" for n in (20, 54, 150, 300))
    return run_check("a sample within 1 mm", compare, note)


#: What each check recognises, as it says it: the messages of its mistake tables (the
#: teacher's guide lists them).
MISTAKES: dict[str, list[str]] = {
    "check_expected_backup": [*(m for _, m in _BACKUP_MISTAKES), NOT_LINEAR],
    "check_y_direction": [NOT_A_DIRECTION,
                          *(f"a wrong '{change}' gets the hint: {hint}" for change, hint in Y_HINTS.items())],
    "check_share_within": [m for _, m in _SHARE_MISTAKES],
    "check_hit_probability": [m for _, m in _HIT_MISTAKES],
}
