"""Checks for the exercises of notebooks 02 (belief, reward, backup) and 03 (APBI step by
step). Each compares the student's answer with the package's own functions and, when it
is wrong, names the mistake it matches (wrong mean, sd from the wrong sigma rule, forgot
gamma, the mean instead of the sum, ...)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from .. import gaussian
from ..algorithm import SensorGaussians, apbi, combine, observer_values
from ..exact import closed_form
from ..readings import DEFAULT, SIGMA_DIVISORS
from ..task import Task, paper_task, task_from_dict
from .checking import Feedback, diagnose, run_check

#: Notebook 03, exercise 1: the shared sample set whose picks the student predicts (mm).
#: Chosen so that every shortcut in :data:`_PICK_RULES` (the main sensor alone, the
#: observers alone, the fused mean, the dense-limit optimum) misses on at least one axis.
PREDICTION_SAMPLES = (36.0, 38.0, 40.0, 41.0, 43.0)


def _close(a, b, rtol: float = 1e-9) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=rtol, atol=1e-300))


# ----------------------------------------------------------------- notebook 02, exercise 1
BeliefAnswer = Callable[[np.ndarray, float, float, str], np.ndarray]

#: The intervals (mm) and sigma rules a belief answer is tried on: every rule once, so a
#: spread that is wrong the same way on all of them can be told from another rule's.
_BELIEF_CASES = [(35.0, 44.0, "2-sigma"), (40.0, 44.0, "1-sigma"), (31.0, 47.0, "uniform-variance"),
                 (38.0, 45.0, "3-sigma"), (33.0, 40.0, "1.5-sigma")]

NOT_AN_ARRAY = ("it must take the whole array u at once and return an array of the same shape, one density per "
                "point: use np.exp, not math.exp (the exercise asks for a function of NumPy arrays)")
A_LIST = ("it returned a list: the values may be right, but return a NumPy array, computed on the whole array u at "
          "once (np.exp of an array, no loop), so that it can be used in further array arithmetic")
LOW_PRECISION = ("your densities are right to {digits} digits only: your array is {dtype}; compute in float64, "
                 "NumPy's default (do not cast u or the result to {dtype})")

#: Where a belief answer may have centred its curve instead of the midpoint (lo, hi -> mm).
_MEAN_MISTAKES: list[tuple[Callable[[float, float], float], str]] = [
    (lambda lo, hi: lo, "at P_min: the mean is the midpoint (P_min + P_max) / 2"),
    (lambda lo, hi: hi, "at P_max: the mean is the midpoint (P_min + P_max) / 2"),
    (lambda lo, hi: (hi - lo) / 2, "at (P_max - P_min) / 2, half the width: the midpoint is (P_min + P_max) / 2"),
    (lambda lo, hi: hi - lo, "at the width P_max - P_min: the mean is the midpoint (P_min + P_max) / 2"),
]

#: Spreads a belief answer may have used instead of sigma = width / divisor (width, divisor -> mm).
_SPREAD_MISTAKES: list[tuple[Callable[[float, float], float], str]] = [
    (lambda w, d: math.sqrt(w / d), "you used width / divisor as the variance sigma^2: it is the standard "
                                    "deviation sigma itself, and the exponent divides by 2 sigma^2"),
    (lambda w, d: (w / d) ** 2, "your sd is sigma^2: use sigma itself in the exponent, (u - mu)^2 / (2 sigma^2)"),
    (lambda w, d: w / d / math.sqrt(2), "your sd is sigma / sqrt(2): the exponent is -(u - mu)^2 / (2 sigma^2), "
                                        "you left out the 2"),
    (lambda w, d: w / d * math.sqrt(2), "your sd is sigma sqrt(2): the exponent is -(u - mu)^2 / (2 sigma^2), "
                                        "not / (4 sigma^2)"),
    (lambda w, d: w, "your sd is the whole width: divide the width by the rule's divisor"),
    (lambda w, d: w * d, "you multiplied the width by the divisor: sd = width / divisor"),
    (lambda w, d: w / d / 2, "your sd is half the rule's: the divisor already covers the whole width, "
                             "do not halve it again"),
    (lambda w, d: 2 * w / d, "your sd is twice the rule's: divide the whole width (P_max - P_min) by the divisor"),
]

OTHER_RULE = "your sd is width / {divisor:.4g}, the {other} rule's: use the rule you are given"

#: Factors in front of the exponential a belief answer may have used (sigma -> factor).
_FRONT_MISTAKES: list[tuple[Callable[[float], float], str]] = [
    (lambda s: 1.0, "its peak is 1: the factor 1 / (sigma sqrt(2 pi)) in front is missing (Definition 4)"),
    (lambda s: 1 / (s * s * math.sqrt(2 * math.pi)), "the factor in front is 1 / (sigma^2 sqrt(2 pi)): "
                                                     "it should be 1 / (sigma sqrt(2 pi))"),
    (lambda s: 1 / math.sqrt(2 * math.pi), "the factor in front is 1 / sqrt(2 pi): divide by sigma too"),
    (lambda s: 1 / (2 * math.pi * s), "the factor in front is 1 / (2 pi sigma): it is 1 / (sigma sqrt(2 pi))"),
]


@dataclass(frozen=True)
class _Curve:
    """A belief answer's curve on one case, with its total, mean and sd measured (mm)."""

    lo: float
    hi: float
    rule: str
    u: np.ndarray
    f: np.ndarray

    @property
    def width(self) -> float:
        return self.hi - self.lo

    @property
    def divisor(self) -> float:
        return SIGMA_DIVISORS[self.rule]

    @property
    def sd(self) -> float:
        return self.width / self.divisor

    def moments(self) -> tuple[float, float, float]:
        """Total mass, mean and standard deviation of the curve (mass 0: no mean or sd)."""
        du = self.u[1] - self.u[0]
        total = float(self.f.sum() * du)
        if total <= 0:
            return total, math.nan, math.nan
        m = float((self.u * self.f).sum() * du / total)
        return total, m, math.sqrt(max(float(((self.u - m) ** 2 * self.f).sum() * du / total), 0.0))


def check_belief(answer: BeliefAnswer) -> Feedback:
    """Check ``answer(u, lo, hi, rule)``: the Gaussian density of Definition 4 for the
    sensor interval [lo, hi] (Definition 3) under the sigma rule ``rule`` (a name of
    ``readings.SIGMA_DIVISORS``), evaluated at the array of points ``u`` in one call."""

    def compare() -> list[str]:
        curves = []
        for lo, hi, rule in _BELIEF_CASES:
            name = f"[{lo:g}, {hi:g}] with the {rule} rule"
            mean = (lo + hi) / 2
            u = np.linspace(mean - 12 * (hi - lo), mean + 12 * (hi - lo), 24001)
            try:
                got = answer(u.copy(), lo, hi, rule)
            except TypeError as exc:
                return [f"{name}: your function raised TypeError on an array ({exc}): {NOT_AN_ARRAY}"]
            if isinstance(got, list) and len(got) == u.shape[0]:
                return [f"{name}: {A_LIST}"]
            if not isinstance(got, np.ndarray) or got.shape != u.shape or not np.issubdtype(got.dtype, np.number):
                what = f"an array of shape {got.shape}" if isinstance(got, np.ndarray) else type(got).__name__
                return [f"{name}: it returned {what} for {u.shape[0]} points: {NOT_AN_ARRAY}"]
            if np.issubdtype(got.dtype, np.floating) and np.finfo(got.dtype).bits < 64:
                right = gaussian.pdf(u, mean, (hi - lo) / SIGMA_DIVISORS[rule])
                eps = float(np.finfo(got.dtype).eps)
                if np.allclose(got, right, rtol=10 * eps, atol=10 * eps * right.max()):
                    return [f"{name}: " + LOW_PRECISION.format(digits=np.finfo(got.dtype).precision, dtype=got.dtype)]
            got = got.astype(float)
            if not np.all(np.isfinite(got)) or np.any(got < 0):
                return [f"{name}: a density is finite and never negative, yours is not"]
            curves.append(_Curve(lo, hi, rule, u, got))
        wrong = [c for c in curves if not _close(c.f, gaussian.pdf(c.u, (c.lo + c.hi) / 2, c.sd))]
        if not wrong:
            return []
        first = wrong[0]
        name = f"[{first.lo:g}, {first.hi:g}] with the {first.rule} rule"
        return [f"{name}: {p}" for p in _diagnose_gaussian(first, _spread_on_every_case(curves))]

    return run_check("belief function", compare,
                     "mean at the midpoint, sd = width / the rule's divisor, integrates to 1: Definition 4")


def _spread_on_every_case(curves: Sequence[_Curve]) -> str | None:
    """The one spread mistake that explains the curves' sd on every case, if there is one:
    a mistake in how sigma comes from width and divisor, or one other rule used for all."""
    spreads = [c.moments()[2] for c in curves]
    if not all(math.isfinite(s) and s > 0 for s in spreads):
        return None

    def everywhere(sd_of: Callable[[float, float], float]) -> bool:
        return all(abs(s / sd_of(c.width, c.divisor) - 1) < 1e-3 for s, c in zip(spreads, curves))

    for mistake, message in _SPREAD_MISTAKES:
        if everywhere(mistake):
            return message
    for other, divisor in SIGMA_DIVISORS.items():
        if everywhere(partial(_fixed_rule, divisor)):
            return OTHER_RULE.format(divisor=divisor, other=other) + " on every interval"
    return None


def _fixed_rule(divisor: float, width: float, _given_divisor: float) -> float:
    """The sd of one rule (``divisor``) whatever rule was given."""
    return width / divisor


def _diagnose_gaussian(curve: _Curve, spread: str | None) -> list[str]:
    """Name what is off in ``curve``, meant to be N(midpoint, sd^2): its mean, spread
    (``spread``: the mistake it makes on every case, if one does), normalisation."""
    total, m, s = curve.moments()
    if total <= 0:
        return ["your function is 0 everywhere"]
    mean, sd, width = (curve.lo + curve.hi) / 2, curve.sd, curve.width
    problems = []
    tol = 1e-3 * width
    if abs(m - mean) > tol:
        message = next((message for where, message in _MEAN_MISTAKES if abs(m - where(curve.lo, curve.hi)) <= tol),
                       None)
        problems.append(f"your curve is centred {message} = {mean:g}" if message
                        else f"your curve is centred at {m:.4g}, the midpoint is {mean:g}")
    want = f"the {curve.rule} rule gives sd = width / {curve.divisor:.4g} = {sd:.4g}"
    if abs(s / sd - 1) > 1e-3:
        problems.append(f"{spread or _name_spread(s, curve)}; {want}")
    peak, want_peak = float(curve.f.max()), 1 / (sd * math.sqrt(2 * math.pi))
    if abs(total - 1) > 1e-3 and abs(peak / want_peak - 1) > 1e-3 and abs(peak * s * math.sqrt(2 * math.pi) - 1) > 1e-3:
        # the factor in front is neither the right one nor the one that fits its own spread
        problems.append(next((message for front, message in _FRONT_MISTAKES if abs(peak / front(sd) - 1) < 1e-3),
                             f"it integrates to {total:.4g} with its peak at {peak:.4g}: a density integrates to "
                             f"1, and this one peaks at 1 / (sigma sqrt(2 pi)) = {want_peak:.4g}"))
    if not problems:
        problems.append("the mean, spread and total are right but the shape is not a Gaussian: "
                        "exp(-(u - mu)^2 / (2 sigma^2)) / (sigma sqrt(2 pi))")
    return problems


def _name_spread(s: float, curve: _Curve) -> str:
    """What the sd ``s`` of a curve on this one case matches (when no mistake explains every case)."""
    for mistake, message in _SPREAD_MISTAKES:
        if abs(s / mistake(curve.width, curve.divisor) - 1) < 1e-3:
            return message
    for other, divisor in SIGMA_DIVISORS.items():
        if other != curve.rule and abs(s / (curve.width / divisor) - 1) < 1e-3:
            return OTHER_RULE.format(divisor=divisor, other=other)
    return f"your curve's sd is {s:.4g}"


# ----------------------------------------------------------------- notebook 02, exercise 2
CalcValAnswer = Callable[..., float]


def _calc_val_cases() -> list[tuple[str, float, Callable, float, np.ndarray, Callable, Callable]]:
    """Cases on Table 1 (x's alpha from y's samples, y's from z's) with sample sets of
    different sizes and two gammas, so that each named mistake gives a different number."""
    g = SensorGaussians.of(paper_task())

    def main(a):
        return lambda v: gaussian.pdf(v, g.main_mean[a], g.main_sd[a])

    def observer(a, o):
        return lambda v: gaussian.pdf(v, g.obs_mean[o, a], g.obs_sd[o, a])

    return [
        ("x at u = 38 mm, y samples (41, 42.5, 44, 39), observer 1, gamma 0.95",
         38.0, main(0), 0.95, np.array([41.0, 42.5, 44.0, 39.0]), main(1), observer(1, 0)),
        ("x at u = 36 mm, y samples (43, 42, 40, 41.5, 42.5, 45), observer 3, gamma 0.5",
         36.0, main(0), 0.5, np.array([43.0, 42.0, 40.0, 41.5, 42.5, 45.0]), main(1), observer(1, 2)),
        ("y at u = 42 mm, z samples (39, 40, 41), observer 2, gamma 0.9",
         42.0, main(1), 0.9, np.array([39.0, 40.0, 41.0]), main(2), observer(2, 1)),
    ]


#: Mistakes in Algorithms 3-4 worth naming: what the answer would be, and what to say.
_CALC_VAL_MISTAKES: list[tuple[Callable, str]] = [
    (lambda u, R, gamma, U, Rn, Zn: R(u) + np.sum(Rn(U) * Zn(U)),
     "it matches R(u) + alpha': you forgot gamma (Algorithm 3, line 3: alpha = R + gamma x alpha')"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.mean(Rn(U) * Zn(U)),
     "it matches the mean over the next samples: Algorithm 4 adds every term, alpha' <- ... + alpha', "
     "a sum (which is why it grows with n)"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.max(Rn(U) * Zn(U)),
     "it matches the largest term alone: Algorithm 4's 'max_u' is read here as accumulating every term "
     "(alpha' <- ... + alpha' over all u), a sum"),
    (lambda u, R, gamma, U, Rn, Zn: gamma * np.sum(Rn(U) * Zn(U)),
     "it matches gamma x alpha' alone: add the current sample's reward R(u) (Algorithm 3, line 3)"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) * gamma * np.sum(Rn(U) * Zn(U)),
     "it matches R(u) x gamma x alpha': alpha = R(u) + gamma alpha', a sum, not a product"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Rn(U)) * np.sum(Zn(U)),
     "it matches (sum of R') x (sum of Z'): the backup sums the products R(u') T Z(u') term by term"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(R(U) * Zn(U)),
     "it matches a backup with this horizon's reward R in place of R_next: each term is R(h-1, u') x T x "
     "Z(h-1, u'), the next horizon's reward at the next horizon's sample"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Rn(U) + Zn(U)),
     "it matches a backup of R_next(u') + Z_next(u'): each term is the product R(h-1, u') x T x Z(h-1, u')"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Rn(U)),
     "it matches a backup of the rewards alone: each term is R(h-1, u') x T x Z(h-1, u'), weight it by Z"),
    (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * np.sum(Zn(U)),
     "it matches a backup of the observation function alone: each term is R(h-1, u') x T x Z(h-1, u')"),
    *[(wrong, "it matches R_next and Z_next evaluated at the current sample u: the backup sums "
              "R_next(u') Z_next(u') over the next horizon's samples u', and does not depend on u")
      for wrong in (lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * Rn(u) * Zn(u),
                    lambda u, R, gamma, U, Rn, Zn: R(u) + gamma * len(U) * Rn(u) * Zn(u))],
]


def check_calc_val(answer: CalcValAnswer) -> Feedback:
    """Check ``answer(u, R, gamma, next_samples, R_next, Z_next)``: Algorithm 3's alpha(u)
    = R(u) + gamma alpha', with Algorithm 4's alpha' = sum over the next horizon's
    samples u' of R_next(u') T Z_next(u') and T = 1 (section 4.2)."""

    def compare() -> list[str]:
        for name, u, R, gamma, U, Rn, Zn in _calc_val_cases():
            expected = R(u) + gamma * float(np.sum(Rn(U) * Zn(U)))
            got = answer(u, R, gamma, U.copy(), Rn, Zn)
            if np.ndim(got) != 0:
                return [f"{name}: return one number, alpha(u); yours has shape {np.shape(got)}"]
            why = diagnose(got, expected, _close, _CALC_VAL_MISTAKES, (u, R, gamma, U, Rn, Zn),
                           f"expected alpha(u) = {expected:.6g}, got {float(got):.6g}")
            if why:
                return [f"{name}: {why}"]
        return []

    return run_check("calcVal and its backup", compare,
                     "alpha(u) = R(u) + gamma sum_u' R(u') Z(u'): the same backup for every current sample")


# ----------------------------------------------------------------- notebook 03, exercise 1
#: Rules a wrong prediction may have followed: (the sample it picks on axis a, what to say).
_PICK_RULES: list[tuple[Callable[[SensorGaussians, int, np.ndarray], float], str]] = [
    (lambda g, a, u: u[np.argmin(np.abs(u - _fused_mean(g, a)))],
     "the sample nearest the four sensors' fused mean (the Bayesian answer, notebook 02 section 7): APBI does not "
     "fuse; it multiplies the main sensor's Gaussian by each observer's and adds the products, so each observer "
     "counts by how well it agrees with the main sensor, not by its precision alone"),
    (lambda g, a, u: u[np.argmax(g.reward(a, u))],
     "the sample where the main sensor's reward R is largest: V also weighs every observer's belief, "
     "V = sum_o b_o (R + gamma alpha'_o)"),
    (lambda g, a, u: u[np.argmax(g.belief(a, u).sum(axis=0))],
     "the sample where the observers' beliefs add up highest: V multiplies them by R + gamma alpha', "
     "the main sensor counts"),
    (lambda g, a, u: u[np.argmax(g.belief(a, u).max(axis=0))],
     "the peak of one observer's belief: V sums all observers (Definition 6), each times R + gamma alpha'"),
    (lambda g, a, u: u[np.argmin(np.abs(u - _dense_optimum(a)))],
     "the sample nearest the dense-limit optimum (notebook 02 section 6): that is where V peaks when the backup "
     "is summed over very many samples; here it sums five terms, and the reward term still decides"),
]
NOT_A_SAMPLE = "not one of the samples: APBI only ever picks a sample (Algorithm 2, line 7)"
NOT_THE_BEST = ("not the best sample: weigh, at each sample, the main sensor's Gaussian times each observer's "
                "(how far it is from each midpoint, in that sensor's sd)")


def _fused_mean(g: SensorGaussians, a: int) -> float:
    """The precision-weighted mean of axis a's four sensors (the Bayesian fusion)."""
    return float(gaussian.fuse(np.r_[g.main_mean[a], g.obs_mean[:, a]], np.r_[g.main_sd[a], g.obs_sd[:, a]])[0])


def _dense_optimum(a: int) -> float:
    """Table 1's continuous optimum in the dense limit under the default reading (mm)."""
    return float(closed_form(paper_task())[a])


def check_pick_prediction(answer: Callable[[], Mapping[str, float] | Sequence[float]]) -> Feedback:
    """Check ``answer()``: the sample APBI picks on each axis (a dict by axis, or x, y, z)
    when every horizon gets the shared samples ``PREDICTION_SAMPLES`` (Table 1, default
    reading). A wrong axis is explained by the rule it follows instead."""
    task = paper_task()
    u = np.array(PREDICTION_SAMPLES)
    samples = [u] * len(task.axes)
    g = SensorGaussians.of(task)
    right = apbi(task, samples).policy
    values = [combine(v) for v in observer_values(task, samples)]

    def compare() -> list[str]:
        got = answer()
        picks = [got[a] for a in task.axes] if isinstance(got, Mapping) else list(got)
        if len(picks) != len(task.axes):
            return [f"give one sample per axis ({', '.join(task.axes)}), got {len(picks)}"]
        problems = []
        for a, (axis, pick) in enumerate(zip(task.axes, picks)):
            if pick == right[a]:
                continue
            if pick not in PREDICTION_SAMPLES:
                problems.append(f"{axis}: {pick:g} is {NOT_A_SAMPLE}; the samples are "
                                f"{', '.join(f'{v:g}' for v in PREDICTION_SAMPLES)} mm")
                continue
            share = values[a][list(PREDICTION_SAMPLES).index(pick)] / values[a].max()
            matched = [message for rule, message in _PICK_RULES if pick == rule(g, a, u)]
            why = (NOT_THE_BEST if not matched else matched[0] if len(matched) == 1
                   else "what more than one shortcut gives: " + "; or ".join(matched))
            problems.append(f"{axis}: {pick:g} is {why}; its V is {100 * share:.2g}% of the best sample's on {axis}")
        return problems

    return run_check("predict the pick", compare, "APBI picks these on Table 1")


# ----------------------------------------------------------------- notebook 03, exercise 2
AxisValueAnswer = Callable[[SensorGaussians, int, np.ndarray, "np.ndarray | None", float], np.ndarray]


def _other_task() -> Task:
    """Table 1 with other intervals on x and y, so that an answer fitted to Table 1 shows."""
    d = paper_task().to_dict()
    d["main"]["x"], d["main"]["y"] = [30.0, 38.0], [50.0, 56.0]
    d["observers"][0]["x"], d["observers"][2]["y"] = [28.0, 34.0], [52.0, 60.0]
    d["gamma"] = 0.6
    return task_from_dict(d)


#: Slips in V_a(u) = sum_o b_o(u) (R(u) + gamma alpha'_o): what each would return from
#: (b, R, gamma, alpha' per observer, the next axis's terms, a backup of the current axis,
#: one of axis a - 1 at the next axis's samples); None where the slip does not apply.
_AXIS_VALUE_MISTAKES: list[tuple[Callable[..., np.ndarray | None], str]] = [
    (lambda b, R, gamma, alpha, terms, own, previous: (b * (R + alpha)).sum(axis=0),
     "you forgot gamma: V_o = b_o (R + gamma alpha'_o) (Algorithm 3)"),
    (lambda b, R, gamma, alpha, terms, own, previous: (b * (R + gamma * alpha)).max(axis=0),
     "you took the best observer (the max reading of Algorithms 1-2): Definition 6 sums over observations"),
    (lambda b, R, gamma, alpha, terms, own, previous: (b * (R + gamma * terms.mean(axis=-1)[:, None])).sum(axis=0),
     "your backup is the mean over the next samples: Algorithm 4 sums them"),
    (lambda b, R, gamma, alpha, terms, own, previous: (b * R + gamma * alpha).sum(axis=0),
     "you added gamma alpha' outside the belief: Algorithm 2, line 4 multiplies b by the whole alpha, "
     "V = b (R + gamma alpha')"),
    (lambda b, R, gamma, alpha, terms, own, previous: (b * R).sum(axis=0),
     "you left out the backup gamma alpha'_o (Algorithms 3-4)"),
    (lambda b, R, gamma, alpha, terms, own, previous: (b * (R + gamma * alpha.sum())).sum(axis=0),
     "you used one alpha' summed over all observers: each observer o has its own, with Z_o on the next axis"),
    (lambda b, R, gamma, alpha, terms, own, previous: (b * (R + gamma * own)).sum(axis=0),
     "your backup reads the current axis a: it sums over the next horizon's samples, axis a + 1"),
    (lambda b, R, gamma, alpha, terms, own, previous: None if previous is None
     else (b * (R + gamma * previous)).sum(axis=0),
     "your backup reads axis a - 1 (the paper's h - 1): here the axes count up, a = 0 is x and the axis decided "
     "next is a + 1, the one u_next belongs to; the paper's horizons count down, so its h - 1 is our a + 1"),
    (lambda b, R, gamma, alpha, terms, own, previous: b * (R + gamma * alpha),
     "you returned V per observer: sum them over the observers (Definition 6)"),
]
LAST_AXIS_CRASH = ("where u_next is None: the last horizon has nothing after it, so its alpha' is 0")
SHAPES = ("the shapes do not fit: b = g.belief(a, u) is (observers, n) = {b}, R = g.reward(a, u) is (n,) = {r}, "
          "and alpha' is one number per observer, shape (observers, 1) = ({o}, 1) (sum the next axis's terms "
          "over axis 1 with keepdims=True), so that b * (R + gamma * alpha') is (observers, n) and its sum over "
          "axis 0 one value per sample")


def _axis_value_mistakes(g: SensorGaussians, a: int, u: np.ndarray, u_next,
                         gamma: float) -> list[tuple[np.ndarray | None, str]]:
    """What each slip of :data:`_AXIS_VALUE_MISTAKES` returns on this case, with its message."""
    b, R = g.belief(a, u), g.reward(a, u)
    if u_next is None:
        terms = np.zeros((b.shape[0], 1))
    else:
        terms = g.reward(a + 1, u_next) * g.belief(a + 1, u_next)  # (observers, n_next)
    alpha = terms.sum(axis=-1)[:, None]
    own = (g.reward(a, u) * g.belief(a, u)).sum(axis=-1)[:, None]  # a backup from the current axis
    previous = (None if u_next is None  # axis a - 1 at the next axis's samples (on x, Python's -1: the last)
                else (g.reward(a - 1, u_next) * g.belief(a - 1, u_next)).sum(axis=-1)[:, None])
    return [(mistake(b, R, gamma, alpha, terms, own, previous), message)
            for mistake, message in _AXIS_VALUE_MISTAKES]


def check_axis_value(answer: AxisValueAnswer) -> Feedback:
    """Check ``answer(g, a, u, u_next, gamma)``: V of axis a at its samples u, combined
    over observers as Definition 6 sums them, with the backup from the next axis's
    samples ``u_next`` (``None`` on the last axis), against
    :func:`apbi_lite.algorithm.observer_values`."""
    rng = np.random.default_rng(3)
    paper, other = paper_task(), _other_task()
    cases = []
    for task, label in ((paper, "Table 1"), (other, "a changed task")):
        samples = [np.sort(rng.uniform(25, 62, size=k)) for k in (7, 9, 8)]
        for a in range(len(task.axes)):
            cases.append((f"{label}, axis {task.axes[a]}", task, samples, a))

    def compare() -> list[str]:
        for name, task, samples, a in cases:
            g = SensorGaussians.of(task, DEFAULT)
            u = samples[a]
            u_next = samples[a + 1] if a + 1 < len(samples) else None
            expected = combine(observer_values(task, samples, DEFAULT, g)[a])
            try:
                got = answer(g, a, u.copy(), None if u_next is None else u_next.copy(), task.gamma)
            except NotImplementedError:
                raise
            except Exception as exc:
                if u_next is None:
                    return [f"{name}: your code raised {type(exc).__name__} on the last axis, {LAST_AXIS_CRASH}"]
                if isinstance(exc, ValueError) and "broadcast" in str(exc):
                    b = g.belief(a, u)
                    return [f"{name}: your code raised ValueError ({exc}): "
                            + SHAPES.format(b=b.shape, r=u.shape, o=b.shape[0])]
                raise
            got = np.asarray(got, dtype=float)
            if _close(got, expected):
                continue
            for wrong, message in _axis_value_mistakes(g, a, u, u_next, task.gamma):
                if wrong is not None and _close(got, wrong):
                    return [f"{name}: {message}"]
            if got.shape != expected.shape:
                return [f"{name}: your V has shape {got.shape}, expected one value per sample, {expected.shape}"]
            return [f"{name}: V differs from Algorithms 2-4 (largest relative gap "
                    f"{np.max(np.abs(got - expected) / np.maximum(np.abs(expected), 1e-300)):.3g})"]
        return []

    return run_check("V for one axis", compare,
                     "matches observer_values summed over observers, on Table 1 and on a changed task, every axis")


#: What each check recognises, as it says it: the messages of its mistake tables (the
#: teacher's guide lists them).
MISTAKES: dict[str, list[str]] = {
    "check_belief": [NOT_AN_ARRAY, A_LIST, LOW_PRECISION.format(digits=6, dtype="float32"),
                     *(f"centred {m}" for _, m in _MEAN_MISTAKES), *(m for _, m in _SPREAD_MISTAKES),
                     OTHER_RULE.format(divisor=4, other="2-sigma") + " (or any other rule than the one given)",
                     *(m for _, m in _FRONT_MISTAKES)],
    "check_calc_val": list(dict.fromkeys(m for _, m in _CALC_VAL_MISTAKES)),
    "check_pick_prediction": [NOT_A_SAMPLE, *(m for _, m in _PICK_RULES)],
    "check_axis_value": [LAST_AXIS_CRASH, SHAPES.format(b="(3, n)", r="(n,)", o=3),
                         *(m for _, m in _AXIS_VALUE_MISTAKES)],
}
