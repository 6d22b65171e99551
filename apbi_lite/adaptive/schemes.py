"""The adaptive schemes: each spends exactly ``budget`` evaluations of one axis's
objective and returns every point it evaluated (:class:`SearchTrace`).

:data:`SCHEME_INFO` holds each one's idea and what it assumes; :data:`SCHEMES` their
names. They draw their points from uniforms given up front (one row per seed), so seeds
vectorise and a seed's result does not depend on the seeds beside it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .objective import AxisProblem, draw_mixture, mixture_log_density, truncated_normal

#: The schemes, by name (``solve(..., method="adaptive", scheme=NAME)``): ``prior`` is
#: the ablation of ``belief`` (its first stage alone, with the whole budget, no adaptation).
SCHEMES = ("belief", "prior", "refine", "cem")


#: The scheme used when none is named. Within 1 mm in at least 95% of seeds at a budget of
#: 30 on Table 1 and the two-peak and edge tasks (it fails on the apart task); its
#: ablation ``prior`` does as well or better on all four (notebook 06, section 4.1).
DEFAULT_SCHEME = "belief"


def round_sizes(budget: int, first: int, step: int) -> list[int]:
    """Split ``budget`` evaluations into a first round of ``first`` and later rounds of
    about ``step`` each (the remainder spread over them): the sizes sum to ``budget``."""
    first = max(1, min(budget, first))
    rest = budget - first
    if rest == 0:
        return [first]
    n = max(1, math.ceil(rest / step))
    return [first] + [rest // n + (1 if i < rest % n else 0) for i in range(n)]


def _top(values: np.ndarray, m: int) -> np.ndarray:
    """Indices (..., m) of the m largest values along the last axis, best first; ties
    go to the earlier point: what a stable sort of the negated values gives, found by
    ``argmax`` or a partition (a full sort of every seed's points took most of a search's time)."""
    n = values.shape[-1]
    if m == 1:
        return np.argmax(values, axis=-1)[..., None]
    if m >= n:
        return np.argsort(-values, axis=-1, kind="stable")[..., :m]
    kth = -np.partition(-values, m - 1, axis=-1)[..., m - 1:m]  # the m-th largest value
    above, tied = values > kth, values == kth
    need = m - above.sum(axis=-1, keepdims=True)  # places left for the values tied at it
    chosen = above | tied
    crowded = (tied.sum(axis=-1, keepdims=True) > need)[..., 0]  # more ties than places: the earliest
    if crowded.any():
        chosen[crowded] = above[crowded] | (tied[crowded] & (np.cumsum(tied[crowded], axis=-1) <= need[crowded]))
    index = np.nonzero(chosen.reshape(-1, n))[1].reshape(*values.shape[:-1], m)  # m a row, in index order
    order = np.argsort(-np.take_along_axis(values, index, axis=-1), axis=-1, kind="stable")
    return np.take_along_axis(index, order, axis=-1)


@dataclass
class SearchTrace:
    """One axis's search over seeds: every evaluated point, its log V and its round."""

    points: np.ndarray  # (seeds, budget) mm
    log_values: np.ndarray  # (seeds, budget)
    rounds: np.ndarray  # (budget,) the round each evaluation belongs to

    def best_index(self) -> np.ndarray:
        return _top(self.log_values, 1)[..., 0]

    def best(self) -> np.ndarray:
        """The pick: the best point evaluated, per seed (seeds,)."""
        return np.take_along_axis(self.points, self.best_index()[..., None], axis=-1)[..., 0]


class _Recorder:
    """Collects a scheme's rounds so that the points it evaluates are the trace: written
    into arrays of the whole budget as they come (joining the rounds anew at every round
    cost a search more than its evaluations)."""

    def __init__(self, problem: AxisProblem, seeds: int, budget: int):
        self.problem = problem
        self.points, self.log_values = np.empty((seeds, budget)), np.empty((seeds, budget))
        self.rounds = np.empty(budget, dtype=int)
        self.spent, self.round = 0, 0

    def evaluate(self, x: np.ndarray) -> np.ndarray:
        x = np.clip(x, self.problem.lo, self.problem.hi)
        v = self.problem.objective(x)
        done = slice(self.spent, self.spent + x.shape[-1])
        self.points[:, done], self.log_values[:, done], self.rounds[done] = x, v, self.round
        self.spent, self.round = done.stop, self.round + 1
        return v

    def so_far(self) -> tuple[np.ndarray, np.ndarray]:
        """Every point evaluated so far and its log V (views: read, never written)."""
        return self.points[:, :self.spent], self.log_values[:, :self.spent]

    def trace(self) -> SearchTrace:
        x, v = self.so_far()
        return SearchTrace(x, v, self.rounds[:self.spent])


def _uniform_sweep(u: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """k points stratified over [lo, hi]: one uniform draw in each of k equal strata."""
    k = u.shape[-1]
    return lo + (np.arange(k) + u) * (hi - lo) / k


def _belief_points(problem: AxisProblem, uniforms: np.ndarray) -> np.ndarray:
    """Independent draws from the observers' belief on the axis (Definition 4's
    Gaussians, equal weight per observer, each truncated to the interval), one per row of
    ``uniforms`` (..., k, 2)."""
    means, sds = problem.belief_means, problem.belief_sds
    return draw_mixture(uniforms[..., 0], uniforms[..., 1], np.full(means.size, 1.0 / means.size), means, sds,
                        problem.lo, problem.hi)


def _belief_draws(problem: AxisProblem, uniforms: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_belief_points` and log q, the density they came from."""
    means, sds = problem.belief_means, problem.belief_sds
    x = _belief_points(problem, uniforms)
    return x, mixture_log_density(x, np.full(means.size, 1.0 / means.size), means, sds, problem.lo, problem.hi)


def search_prior(problem: AxisProblem, budget: int, uniforms: np.ndarray) -> SearchTrace:
    """The ablation: the whole budget drawn independently from the observers' belief
    (the first stage of :func:`search_belief`, with no adaptive stage after it), one
    round; the pick is the best point drawn. Its first k points are ``belief``'s first
    round at a budget of 2k (the same uniforms), so the two compare seed by seed."""
    rec = _Recorder(problem, len(uniforms), budget)
    rec.evaluate(_belief_points(problem, uniforms[:, :budget]))
    return rec.trace()


def search_belief(problem: AxisProblem, budget: int, uniforms: np.ndarray, kernels: int = 10) -> SearchTrace:
    """Belief-seeded kernel search: draws from the belief, then ever narrower Gaussian
    kernels around the most promising points. A stochastic search for the maximum; it
    estimates no integral (it borrows its ranking from importance sampling, nothing else).

    Round 0 spends half the budget on draws from the observers' belief mixture
    (Definition 4, equal weight per observer, truncated to the interval). Each later
    round draws from Gaussian kernels centred at the ``kernels`` points so far with the
    largest ratio V/q of value to the density q the point was drawn from (a ratio that
    favours good points the belief made unlikely), each kernel chosen with probability
    proportional to that ratio, as wide as the narrowest observer's sd in round 1 and
    halving each round after. The pick is the best point evaluated.
    """
    rec = _Recorder(problem, len(uniforms), budget)
    sizes = round_sizes(budget, math.ceil(budget / 2), 5)
    lo, hi = problem.lo, problem.hi
    k = sizes[0]
    seeds = len(uniforms)
    log_q = np.empty((seeds, budget))  # log q of each point evaluated, as rec holds them
    x, log_q[:, :k] = _belief_draws(problem, uniforms[:, :k])
    rec.evaluate(x)
    start, width = k, 2.0 * float(problem.belief_sds.min())
    # The points that can still be among the heaviest, in the order evaluated: the last
    # round's heaviest and the points drawn since. A point left out of the heaviest never
    # returns (``kernels`` earlier points outweigh it, or tie it and come first), so
    # ranking these alone gives the ranking of every point so far, ties included.
    contenders = np.broadcast_to(np.arange(k), (seeds, k))
    for k in sizes[1:]:
        width /= 2.0
        pts, log_v = rec.so_far()
        log_w = np.take_along_axis(log_v, contenders, axis=-1) - np.take_along_axis(log_q, contenders, axis=-1)
        ranked = _top(log_w, min(kernels, log_w.shape[-1]))
        heaviest, log_w = np.take_along_axis(contenders, ranked, axis=-1), np.take_along_axis(log_w, ranked, axis=-1)
        pts = np.take_along_axis(pts, heaviest, axis=-1)
        top = log_w.max(axis=-1, keepdims=True)
        w = np.exp(log_w - np.where(np.isfinite(top), top, 0.0))
        w = np.where(w.sum(axis=-1, keepdims=True) > 0, w, 1.0)  # every ratio underflowed: choose all alike
        w = w / w.sum(axis=-1, keepdims=True)
        kernel = np.full(pts.shape, width)
        u = uniforms[:, start:start + k]
        x = draw_mixture(u[..., 0], u[..., 1], w, pts, kernel, lo, hi)
        log_q[:, start:start + k] = mixture_log_density(x, w, pts, kernel, lo, hi)
        rec.evaluate(x)
        drawn = np.broadcast_to(np.arange(start, start + k), (seeds, k))
        contenders = np.concatenate([np.sort(heaviest, axis=-1), drawn], axis=-1)
        start += k
    return rec.trace()


def search_refine(problem: AxisProblem, budget: int, uniforms: np.ndarray) -> SearchTrace:
    """Successive refinement: a stratified sweep, then a window zooming in on the best.

    Round 0 spends a third of the budget on one random point in each of equal strata of
    the interval. Each later round puts its k points one per stratum of a window around
    the best point so far (clipped to the interval); the first window reaches one sweep
    stratum either side, and each next one reaches one stratum of the last window.
    """
    rec = _Recorder(problem, len(uniforms), budget)
    sizes = round_sizes(budget, math.ceil(budget / 3), 5)
    lo, hi = problem.lo, problem.hi
    k = sizes[0]
    rec.evaluate(_uniform_sweep(uniforms[:, :k, 0], lo, hi))
    start, half = k, (hi - lo) / k
    for k in sizes[1:]:
        pts, log_v = rec.so_far()
        centre = np.take_along_axis(pts, _top(log_v, 1), axis=-1)
        a, b = np.maximum(centre - half, lo), np.minimum(centre + half, hi)
        rec.evaluate(a + (np.arange(k) + uniforms[:, start:start + k, 0]) / k * (b - a))
        start += k
        half = 2.0 * half / k
    return rec.trace()


def cem_refit(points: np.ndarray, log_values: np.ndarray, n_elite: int) -> tuple[np.ndarray, np.ndarray]:
    """The cross-entropy update: mean and (population, ddof=0) sd of the ``n_elite``
    points with the highest values, along the last axis. Returns (mean, sd), each (...,)."""
    elite = np.take_along_axis(points, _top(log_values, n_elite), axis=-1)
    return elite.mean(axis=-1), elite.std(axis=-1)


def search_cem(problem: AxisProblem, budget: int, uniforms: np.ndarray, elite_share: float = 0.3,
               smoothing: float = 0.5, min_sd: float = 0.05) -> SearchTrace:
    """The cross-entropy method with one Gaussian.

    Round 0 spends a third of the budget on a stratified sweep (the uniform start, drawn
    one point per stratum), and the first Gaussian is the mean and sd of its elite (the
    best ``elite_share`` of it). After each later round the Gaussian moves to the mean
    and sd of that round's elite plus the best point so far, averaged with the previous
    Gaussian (weight ``smoothing`` on the new fit); each round draws from the Gaussian
    truncated to the interval. ``elite_share`` and ``smoothing`` were chosen on Table 1
    from a small grid (0.3 or 0.5; 0.5, 0.7 or 1).
    """
    rec = _Recorder(problem, len(uniforms), budget)
    sizes = round_sizes(budget, math.ceil(budget / 3), 5)
    lo, hi = problem.lo, problem.hi
    k = sizes[0]
    x = _uniform_sweep(uniforms[:, :k, 0], lo, hi)
    v = rec.evaluate(x)
    start = k
    mean: np.ndarray | None = None
    sd: np.ndarray | None = None
    for k in sizes[1:]:
        n_elite = max(1, math.ceil(elite_share * x.shape[-1]))
        if mean is None or sd is None:
            mean, sd = cem_refit(x, v, n_elite)
            sd = np.maximum(sd, min_sd)
        else:
            elite = np.take_along_axis(x, _top(v, n_elite), axis=-1)
            pts, log_v = rec.so_far()
            elite = np.concatenate([elite, np.take_along_axis(pts, _top(log_v, 1), axis=-1)], axis=-1)
            mean = smoothing * elite.mean(axis=-1) + (1 - smoothing) * mean
            sd = np.maximum(smoothing * elite.std(axis=-1) + (1 - smoothing) * sd, min_sd)
        x = truncated_normal(uniforms[:, start:start + k, 0], mean[:, None], sd[:, None], lo, hi)
        v = rec.evaluate(x)
        start += k
    return rec.trace()


@dataclass(frozen=True)
class Scheme:
    """A scheme: its search function and what a teacher should know about it."""

    name: str
    search: Callable[[AxisProblem, int, np.ndarray], SearchTrace]
    idea: str  # two sentences
    assumes: str
    peaks: str  # "one" or "several"
    uses_sensors: bool


SCHEME_INFO: dict[str, Scheme] = {
    "belief": Scheme(
        "belief", search_belief,
        "Spend half the budget on draws from the observers' belief (their Gaussians, Definition 4). Then draw "
        "around the ten points with the largest ratio of value to the density they were drawn from, with Gaussian "
        "kernels that halve in width each round: a search for the maximum seeded by the belief.",
        "every peak of the value lies where some observer's belief puts mass; it reads the task's sensor intervals. "
        "Several peaks are fine: each observer seeds its own",
        "several", True),
    "prior": Scheme(
        "prior", search_prior,
        "Spend the whole budget on independent draws from the observers' belief (their Gaussians, Definition 4) "
        "and keep the best point. The ablation of belief: its first stage alone, nothing adapts.",
        "the same as belief: every peak of the value lies where some observer's belief puts mass; it reads the "
        "task's sensor intervals",
        "several", True),
    "refine": Scheme(
        "refine", search_refine,
        "Sweep the interval with one random point per equal stratum (a third of the budget). Then put each round's "
        "points one per stratum of a window around the best point so far, the window shrinking to one stratum of "
        "the last.",
        "the peak that looks best at the sweep's spacing (15 mm for 10 strata over 150 mm) is the best peak: "
        "a narrow tall peak beside a broad lower one is missed",
        "one", False),
    "cem": Scheme(
        "cem", search_cem,
        "Sweep the interval (a third of the budget) and fit one Gaussian to its best 30%. Each round draws from the "
        "Gaussian and refits it to that round's best 30% and the best point so far, so the search contracts onto "
        "the peak its elite points share.",
        "one peak, seen from both sides: the Gaussian's mean moves only as far as its elite points, so it crawls "
        "towards a peak at the edge of the range and settles between two peaks or on the broader one",
        "one", False),
}


def check_scheme(scheme) -> str:
    if scheme not in SCHEMES:
        raise InputError("scheme", f"unknown scheme {scheme!r}; choose from {', '.join(SCHEMES)}")
    return scheme
