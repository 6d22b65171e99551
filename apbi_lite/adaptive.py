"""Adaptive point selection for APBI: where to spend a fixed budget of evaluations.

The paper's title says "adaptive", but section 4.3 samples uniformly ("uniform sampling
was employed, which will be improved in future works") and the conclusion (section 6)
leaves "sampling optimization using MonteCarlo Method" for later. This module is that
later: three schemes that choose their points as they go, behind one interface, each
spending exactly ``budget`` value-function evaluations per horizon (axis) and returning
the best point it evaluated.

**One objective for every method.** Under the default reading the backup of Algorithm 4
is a sum over the next horizon's samples, so the function APBI maximises depends on the
samples themselves (it moves with their density; :mod:`apbi_lite.study_engine` calls
that "drift"). A scheme that picks its own points would then maximise a function of its
own choosing, and errors would not compare. So every method here, uniform sampling
included, evaluates the value function of the continuous limit,
:func:`apbi_lite.references.axis_objectives` with ``density=None``: per axis a Gaussian
mixture whose optimum is the closed form's (:func:`apbi_lite.references.closed_form`).
Under readings whose backup does not grow with the samples (``mean``, ``max``) the
limit is the reading's own value with the backup taken exactly over the interval.
Errors are measured against that optimum. Uniform sampling as this module scores it
(:func:`uniform_limit_picks`) is the paper's samples evaluated with the same function;
APBI as the paper runs it (its sampled objective) is :func:`apbi_lite.study`.

**Counting.** Each axis's objective is wrapped in a :class:`CountedObjective` that counts
every point it is asked about; :func:`run` checks that each scheme spent exactly its
budget. Values are computed as log V (a log-sum-exp of the mixture), so a point a
hundred standard deviations from every peak still ranks against another instead of
both underflowing to 0; the ranking is the same as V's.

**Randomness.** Seed s draws all its random numbers up front from
``numpy.random.default_rng(s)`` (two uniforms per evaluation per axis) and the schemes
turn them into points by inverse CDFs, so seeds vectorise (one array row per seed) and a
seed's result does not depend on which other seeds run beside it. Points are drawn
inside the axis's sampling interval (``references.Mixture.lo``/``hi``, Definition 1)
by construction: truncated normals by inverse CDF, windows clipped to the interval.
The points are continuous: the reading's ``rounding`` applies to the paper's uniform
draws (so uniform sampling's error cannot fall below the optimum's distance to the
nearest whole millimetre), not to the schemes.

The schemes (:data:`SCHEME_INFO` holds each one's idea and assumptions):

``belief``
    Importance sampling from the belief, then population Monte Carlo. Uses the task's
    sensor intervals: the observers' Gaussians of Definition 4. Several peaks.
``refine``
    Successive refinement: a stratified sweep of the interval, then ever smaller windows
    around the best point. Knows nothing of the sensors. One peak: the one that looks
    best at the sweep's spacing.
``cem``
    The cross-entropy method: one Gaussian refitted to the best points each round.
    Knows nothing of the sensors. One peak.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping, Sequence

import numpy as np
from scipy.special import ndtr, ndtri

from .algorithm import SensorGaussians
from .errors import InputError
from .readings import DEFAULT, Reading
from .references import Mixture, axis_objectives, closed_form
from .sampling import check_sample_count, check_seed, seed_list, uniform_samples
from .solver import Solution
from .study_engine import CountStats, Study, study
from .task import Task, paper_task, task_from_dict

#: The adaptive schemes, by name (``solve(..., method="adaptive", scheme=NAME)``).
SCHEMES = ("belief", "refine", "cem")
#: The scheme used when none is named: the best on Table 1 and on the two-peak and edge
#: tasks (it fails on the apart task; see the benchmark).
DEFAULT_SCHEME = "belief"
#: Evaluations per horizon when no budget is given (the target: within 1 mm on every axis in 95% of seeds).
DEFAULT_BUDGET = 30
#: Random numbers drawn per evaluation (a scheme may use fewer).
UNIFORMS_PER_EVALUATION = 2
#: Seeds per block in studies: bounds memory (block x budget x components doubles).
SEED_BLOCK = 2000

_LOG_SQRT_2PI = 0.5 * math.log(2.0 * math.pi)


# --------------------------------------------------------------------------- objective

class CountedObjective:
    """One axis's continuous-limit value function, counting its evaluations.

    ``objective(u)`` takes points of shape (..., k) (leading dimensions, e.g. seeds, are
    independent searches) and returns log V at each; every call adds k to ``count``
    (evaluations per search) and u.size to ``total``. Under the ``max`` observations
    reading V is the best of the observers' mixtures, as in Algorithms 1-2.
    """

    def __init__(self, mixtures: Sequence[Mixture]):
        self.mixtures = list(mixtures)
        self.lo = float(self.mixtures[0].lo)
        self.hi = float(self.mixtures[0].hi)
        self._terms = []
        for mix in self.mixtures:
            keep = mix.weights > 0
            self._terms.append((np.log(mix.weights[keep]) - np.log(mix.sds[keep]) - _LOG_SQRT_2PI,
                                mix.means[keep], mix.sds[keep]))
        self.count = 0
        self.total = 0

    def __call__(self, u) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        self.count += u.shape[-1] if u.ndim else 1
        self.total += u.size
        return self.log_value(u)

    def log_value(self, u) -> np.ndarray:
        """log V without counting (for drawing the curve and for checks)."""
        u = np.asarray(u, dtype=float)
        best = np.full(u.shape, -np.inf)
        for log_w, m, s in self._terms:
            if log_w.size == 0:
                continue
            z = (u[..., None] - m) / s
            terms = log_w - 0.5 * z * z
            top = terms.max(axis=-1)
            with np.errstate(invalid="ignore"):
                lse = top + np.log(np.exp(terms - top[..., None]).sum(axis=-1))
            best = np.maximum(best, np.where(np.isfinite(top), lse, -np.inf))
        return best

    def value(self, u) -> np.ndarray:
        """V itself (uncounted)."""
        return np.exp(self.log_value(u))

    def peaks(self, step: float = 0.001) -> tuple[np.ndarray, np.ndarray]:
        """The local maxima of V on a grid of ``step`` mm over the interval (uncounted):
        their positions (mm) and heights relative to the tallest, in position order."""
        u = np.arange(self.lo, self.hi + step / 2, step)
        v = self.log_value(u)
        i = np.flatnonzero((v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])) + 1
        return u[i], np.exp(v[i] - v.max())

    def mode(self) -> float:
        """The closed-form optimum of this axis (what every method is measured against)."""
        modes = [mix.mode() for mix in self.mixtures]
        return float(modes[int(np.argmax([self.log_value(m) for m in modes]))])


@dataclass(frozen=True)
class AxisProblem:
    """One horizon to search: its counted objective, its interval, and the observers'
    Gaussians on it (the belief of Definition 4, used only by schemes that say so)."""

    objective: CountedObjective
    belief_means: np.ndarray  # (observers,)
    belief_sds: np.ndarray  # (observers,)

    @property
    def lo(self) -> float:
        return self.objective.lo

    @property
    def hi(self) -> float:
        return self.objective.hi


def axis_problems(task: Task, reading: Reading = DEFAULT) -> list[AxisProblem]:
    """Per axis, the continuous-limit objective (fresh counters) and the belief."""
    g = SensorGaussians.of(task, reading)
    return [AxisProblem(CountedObjective(mixtures), g.obs_mean[:, a], g.obs_sd[:, a])
            for a, mixtures in enumerate(axis_objectives(task, reading, density=None))]


# --------------------------------------------------------------------------- drawing

def truncated_normal(u: np.ndarray, mean, sd, lo: float, hi: float) -> np.ndarray:
    """Inverse-CDF draw from N(mean, sd^2) restricted to [lo, hi] (u uniform in [0, 1)).

    Intervals wholly above the mean are reflected into the lower tail, where ``ndtr``
    keeps its relative precision, so even a peak far outside the interval draws inside.
    """
    mean, sd = np.broadcast_arrays(np.asarray(mean, float), np.asarray(sd, float))
    a, b = (lo - mean) / sd, (hi - mean) / sd
    flip = a > 0
    a2, b2 = np.where(flip, -b, a), np.where(flip, -a, b)
    fa, fb = ndtr(a2), ndtr(b2)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = ndtri(fa + u * (fb - fa))
    z = np.where(flip, -z, z)
    x = mean + sd * z
    x = np.where(np.isfinite(x), x, np.where(flip, hi, lo))
    return np.clip(x, lo, hi)


def draw_mixture(u_pick: np.ndarray, u_draw: np.ndarray, weights: np.ndarray, means: np.ndarray,
                 sds: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Draw from sum_j w_j N(m_j, s_j^2) truncated component-wise to [lo, hi].

    ``weights``, ``means``, ``sds``: (..., J), normalised weights; ``u_pick``,
    ``u_draw``: (..., k). Returns (..., k).
    """
    shape = u_pick.shape[:-1] + (np.shape(weights)[-1],)
    weights, means, sds = (np.broadcast_to(np.asarray(v, float), shape) for v in (weights, means, sds))
    cum = np.cumsum(weights, axis=-1)
    cum = cum / cum[..., -1:]
    j = (u_pick[..., :, None] >= cum[..., None, :]).sum(axis=-1)
    j = np.minimum(j, weights.shape[-1] - 1)
    m = np.take_along_axis(means, j, axis=-1)
    s = np.take_along_axis(sds, j, axis=-1)
    return truncated_normal(u_draw, m, s, lo, hi)


def mixture_log_density(x: np.ndarray, weights: np.ndarray, means: np.ndarray, sds: np.ndarray,
                        lo: float, hi: float) -> np.ndarray:
    """log of the density ``draw_mixture`` samples from, at x (..., k)."""
    z = (x[..., :, None] - means[..., None, :]) / sds[..., None, :]
    mass = ndtr((hi - means) / sds) - ndtr((lo - means) / sds)
    with np.errstate(divide="ignore"):
        log_terms = (np.log(weights) - np.log(sds) - np.log(np.maximum(mass, 1e-300)) - _LOG_SQRT_2PI)[..., None, :] \
            - 0.5 * z * z
    top = log_terms.max(axis=-1)
    return top + np.log(np.exp(log_terms - top[..., None]).sum(axis=-1))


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
    go to the earlier point (a stable sort of the negated values)."""
    return np.argsort(-values, axis=-1, kind="stable")[..., :m]


# --------------------------------------------------------------------------- the schemes

@dataclass
class Trace:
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
    """Collects a scheme's rounds so that the points it evaluates are the trace."""

    def __init__(self, problem: AxisProblem, seeds: int):
        self.problem, self.points, self.log_values, self.rounds = problem, [], [], []
        self.seeds = seeds

    def evaluate(self, x: np.ndarray) -> np.ndarray:
        x = np.clip(x, self.problem.lo, self.problem.hi)
        v = self.problem.objective(x)
        self.rounds.append(np.full(x.shape[-1], len(self.points)))
        self.points.append(x)
        self.log_values.append(v)
        return v

    def so_far(self) -> tuple[np.ndarray, np.ndarray]:
        return np.concatenate(self.points, axis=-1), np.concatenate(self.log_values, axis=-1)

    def trace(self) -> Trace:
        x, v = self.so_far()
        return Trace(x, v, np.concatenate(self.rounds))


def _uniform_sweep(u: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """k points stratified over [lo, hi]: one uniform draw in each of k equal strata."""
    k = u.shape[-1]
    return lo + (np.arange(k) + u) * (hi - lo) / k


def search_belief(problem: AxisProblem, budget: int, uniforms: np.ndarray, kernels: int = 10) -> Trace:
    """Importance sampling from the belief, then population Monte Carlo.

    Round 0 spends half the budget on draws from the observers' belief mixture
    (Definition 4, equal weight per observer, truncated to the interval). Each later
    round draws from Gaussian kernels at the ``kernels`` points so far with the largest
    importance weights V/q (q: the density a point was drawn from), each kernel weighted
    by its point's weight, as wide as the narrowest observer's sd in round 1 and halving
    each round after.
    """
    rec = _Recorder(problem, uniforms.shape[0])
    sizes = round_sizes(budget, math.ceil(budget / 2), 5)
    lo, hi = problem.lo, problem.hi
    means, sds = problem.belief_means, problem.belief_sds
    w0 = np.full(means.size, 1.0 / means.size)
    k = sizes[0]
    x = draw_mixture(uniforms[:, :k, 0], uniforms[:, :k, 1], w0, means, sds, lo, hi)
    log_q = [mixture_log_density(x, w0, means, sds, lo, hi)]
    rec.evaluate(x)
    start, width = k, 2.0 * float(sds.min())
    for k in sizes[1:]:
        width /= 2.0
        pts, log_v = rec.so_far()
        log_w = log_v - np.concatenate(log_q, axis=-1)
        heaviest = _top(log_w, min(kernels, log_w.shape[-1]))
        pts, log_w = np.take_along_axis(pts, heaviest, axis=-1), np.take_along_axis(log_w, heaviest, axis=-1)
        top = log_w.max(axis=-1, keepdims=True)
        w = np.exp(log_w - np.where(np.isfinite(top), top, 0.0))
        w = np.where(w.sum(axis=-1, keepdims=True) > 0, w, 1.0)  # every value underflowed: weigh all alike
        w = w / w.sum(axis=-1, keepdims=True)
        kernel = np.full(pts.shape, width)
        u = uniforms[:, start:start + k]
        x = draw_mixture(u[..., 0], u[..., 1], w, pts, kernel, lo, hi)
        log_q.append(mixture_log_density(x, w, pts, kernel, lo, hi))
        rec.evaluate(x)
        start += k
    return rec.trace()


def search_refine(problem: AxisProblem, budget: int, uniforms: np.ndarray) -> Trace:
    """Successive refinement: a stratified sweep, then a window zooming in on the best.

    Round 0 spends a third of the budget on one random point in each of equal strata of
    the interval. Each later round puts its k points one per stratum of a window around
    the best point so far (clipped to the interval); the first window reaches one sweep
    stratum either side, and each next one reaches one stratum of the last window.
    """
    rec = _Recorder(problem, uniforms.shape[0])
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
               smoothing: float = 0.5, min_sd: float = 0.05) -> Trace:
    """The cross-entropy method with one Gaussian.

    Round 0 spends a third of the budget on a stratified sweep (the uniform start, drawn
    one point per stratum), and the first Gaussian is the mean and sd of its elite (the
    best ``elite_share`` of it). After each later round the Gaussian moves to the mean
    and sd of that round's elite plus the best point so far, averaged with the previous
    Gaussian (weight ``smoothing`` on the new fit); each round draws from the Gaussian
    truncated to the interval. ``elite_share`` and ``smoothing`` were chosen on Table 1
    from a small grid (0.3 or 0.5; 0.5, 0.7 or 1).
    """
    rec = _Recorder(problem, uniforms.shape[0])
    sizes = round_sizes(budget, math.ceil(budget / 3), 5)
    lo, hi = problem.lo, problem.hi
    k = sizes[0]
    x = _uniform_sweep(uniforms[:, :k, 0], lo, hi)
    v = rec.evaluate(x)
    start, mean, sd = k, None, None
    for k in sizes[1:]:
        n_elite = max(1, math.ceil(elite_share * x.shape[-1]))
        elite = np.take_along_axis(x, _top(v, n_elite), axis=-1)
        if mean is None:
            mean, sd = elite.mean(axis=-1), np.maximum(elite.std(axis=-1), min_sd)
        else:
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
    search: Callable[[AxisProblem, int, np.ndarray], Trace]
    idea: str  # two sentences
    assumes: str
    peaks: str  # "one" or "several"
    uses_sensors: bool


SCHEME_INFO: dict[str, Scheme] = {
    "belief": Scheme(
        "belief", search_belief,
        "Spend half the budget where the observers believe the demonstrator is (their Gaussians, Definition 4), "
        "weighting each point by its value over the density it was drawn from (importance sampling). Then redraw "
        "around the ten heaviest points with kernels that halve in width each round (population Monte Carlo).",
        "every peak of the value lies where some observer's belief puts mass; it reads the task's sensor intervals. "
        "Several peaks are fine: each observer seeds its own",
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


# --------------------------------------------------------------------------- running

def check_scheme(scheme) -> str:
    if scheme not in SCHEMES:
        raise InputError("scheme", f"unknown scheme {scheme!r}; choose from {', '.join(SCHEMES)}")
    return scheme


def seed_uniforms(seeds: Iterable[int], n_axes: int, budget: int) -> np.ndarray:
    """Every random number the searches use: (seeds, axes, budget, 2), seed s's rows
    from ``default_rng(s)`` alone."""
    return np.stack([np.random.default_rng(int(s)).random((n_axes, budget, UNIFORMS_PER_EVALUATION))
                     for s in seeds])


@dataclass
class Run:
    """A scheme on a task over seeds: per axis the trace, and per axis the evaluations
    the counted objective saw per seed (each equals ``budget``)."""

    task: Task
    reading: Reading
    scheme: str
    budget: int
    seeds: np.ndarray
    traces: list[Trace]
    evaluations: list[int]
    optimum: np.ndarray  # the continuous optimum (axes,)

    @property
    def picks(self) -> np.ndarray:
        """(seeds, axes) mm: the best point each seed evaluated on each axis."""
        return np.stack([t.best() for t in self.traces], axis=-1)

    @property
    def errors(self) -> np.ndarray:
        return self.picks - self.optimum


def run(task: Task | None = None, scheme: str = DEFAULT_SCHEME, budget: int = DEFAULT_BUDGET,
        seeds: int | Iterable[int] = 1, reading: Reading = DEFAULT) -> Run:
    """Run ``scheme`` with ``budget`` evaluations per axis for every seed (vectorised
    over seeds; a seed's result is the same whichever seeds run beside it)."""
    task = task or paper_task()
    scheme, budget, seeds_ = check_scheme(scheme), check_sample_count(budget, "budget"), seed_list(seeds)
    problems = axis_problems(task, reading)
    search = SCHEME_INFO[scheme].search
    parts: list[list[Trace]] = [[] for _ in problems]
    evaluations = [0] * len(problems)
    for start in range(0, len(seeds_), SEED_BLOCK):
        uniforms = seed_uniforms(seeds_[start:start + SEED_BLOCK], len(problems), budget)
        for a, problem in enumerate(problems):
            before = problem.objective.count
            parts[a].append(search(problem, budget, uniforms[:, a]))
            evaluations[a] = problem.objective.count - before
            if evaluations[a] != budget:  # a scheme that over- or underspends is a bug, not bad input
                raise AssertionError(f"scheme {scheme} spent {evaluations[a]} evaluations on axis {task.axes[a]}, "
                                     f"budget {budget}")
    traces = [Trace(np.concatenate([t.points for t in p]), np.concatenate([t.log_values for t in p]), p[0].rounds)
              for p in parts]
    optimum = np.array([p.objective.mode() for p in problems])
    return Run(task, reading, scheme, budget, seeds_, traces, evaluations, optimum)


def solve_adaptive(task: Task | None = None, scheme: str = DEFAULT_SCHEME, budget: int = DEFAULT_BUDGET,
                   seed: int = 0, reading: Reading = DEFAULT) -> Solution:
    """What ``solve(task, method="adaptive", scheme=..., budget=..., seed=...)`` returns:
    one seed's policy; ``samples``/``values`` per axis hold the evaluated points (in the
    order evaluated) and V at each; ``n_samples`` is the budget."""
    task = task or paper_task()
    seed = check_seed(seed)
    result = run(task, scheme, budget, [seed], reading)
    return Solution(
        task, dict(zip(task.axes, map(float, result.picks[0]))), "adaptive", reading, n_samples=result.budget,
        seed=seed, scheme=scheme,
        samples={a: t.points[0].copy() for a, t in zip(task.axes, result.traces)},
        values={a: np.exp(t.log_values[0]) for a, t in zip(task.axes, result.traces)},
    )


def _study(task: Task, reading: Reading, seeds_: np.ndarray, optimum: np.ndarray,
           picks: dict[int, np.ndarray], method: str, scheme: str | None = None) -> Study:
    rows = [CountStats(n, p, p - optimum, optimum.copy(), 0.0) for n, p in sorted(picks.items())]
    return Study(task, reading, seeds_, optimum, rows, method=method, scheme=scheme)


def study_adaptive(task: Task | None = None, budgets: Iterable[int] = (DEFAULT_BUDGET,),
                   seeds: int | Iterable[int] = 1000, scheme: str = DEFAULT_SCHEME,
                   reading: Reading = DEFAULT) -> Study:
    """The study over seeds for an adaptive scheme: one row per budget (a row's
    ``samples`` is the budget) with the uniform study's statistics, against the
    continuous optimum. The objective is the continuous limit at every budget, so each
    row's ``target`` is that optimum and its ``drift_mm`` is 0."""
    task = task or paper_task()
    scheme = check_scheme(scheme)
    counts = sorted({check_sample_count(b, "budget") for b in budgets})
    if not counts:
        raise InputError("budget", "needs at least one budget")
    seeds_ = seed_list(seeds)
    optimum = closed_form(task, reading)
    return _study(task, reading, seeds_, optimum, {b: run(task, scheme, b, seeds_, reading).picks for b in counts},
                  "adaptive", scheme)


# --------------------------------------------------------------------------- uniform, same objective

def uniform_limit_picks(task: Task, n_max: int, seeds: int | Iterable[int], reading: Reading = DEFAULT) -> np.ndarray:
    """Uniform sampling as the paper draws it (:func:`apbi_lite.sampling.uniform_samples`:
    the reading's rounding and shared set, nested in n) but scored with the
    continuous-limit value function like the adaptive schemes: (seeds, n_max, axes), the
    pick of each seed's first n samples at [:, n - 1]."""
    n_max, seeds_ = check_sample_count(n_max), seed_list(seeds)
    problems = axis_problems(task, reading)
    blocks = []
    for start in range(0, len(seeds_), SEED_BLOCK):
        samples = uniform_samples(task, n_max, seeds_[start:start + SEED_BLOCK], reading)
        per_axis = []
        for problem, u in zip(problems, samples):
            v = problem.objective.log_value(u)
            previous = np.concatenate([np.full(v.shape[:-1] + (1,), -np.inf),
                                       np.maximum.accumulate(v, axis=-1)[..., :-1]], axis=-1)
            improves = v > previous
            improves[..., 0] = True
            # the running argmax: the last sample that beat every earlier one (ties keep the first)
            index = np.maximum.accumulate(np.where(improves, np.arange(v.shape[-1]), 0), axis=-1)
            per_axis.append(np.take_along_axis(np.asarray(u, float), index, axis=-1))
        blocks.append(np.stack(per_axis, axis=-1))
    return np.concatenate(blocks)


def study_uniform_limit(task: Task | None = None, samples: Iterable[int] = (DEFAULT_BUDGET,),
                        seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT) -> Study:
    """The uniform baseline on the adaptive schemes' objective, as a :class:`Study`."""

    task = task or paper_task()
    counts = sorted({check_sample_count(n) for n in samples})
    if not counts:
        raise InputError("samples", "needs at least one sample count")
    seeds_ = seed_list(seeds)
    picks = uniform_limit_picks(task, counts[-1], seeds_, reading)
    return _study(task, reading, seeds_, closed_form(task, reading), {n: picks[:, n - 1] for n in counts},
                  "uniform (scored on the limit objective)")


def within_every_axis(errors: np.ndarray, mm: float = 1.0) -> np.ndarray | float:
    """Share of seeds (axis 0) whose pick is within ``mm`` of the optimum on every axis
    (the last axis of ``errors``)."""
    share = np.mean(np.all(np.abs(errors) <= mm + 1e-9, axis=-1), axis=0)
    return float(share) if np.ndim(share) == 0 else share


def first_budget_holding(budgets: Sequence[int], shares: Sequence[float], share: float = 0.95) -> int | None:
    """The smallest of ``budgets`` (ascending) from which the share stays at or above
    ``share`` for every larger budget listed; None if the largest misses it."""
    ok = [s >= share - 1e-12 for s in shares]
    if not ok or not ok[-1]:
        return None
    i = len(ok) - 1
    while i > 0 and ok[i - 1]:
        i -= 1
    return int(budgets[i])


def evaluations_to(study: Study, mm: float = 1.0, share: float = 0.95) -> int | None:
    """From a study's rows: the evaluations (budget or sample count) from which at least
    ``share`` of seeds are within ``mm`` on every axis (None: not by its largest row)."""
    return first_budget_holding([r.samples for r in study.rows], [r.within(mm) for r in study.rows], share)


def uniform_evaluations_to(task: Task, seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT,
                           mm: float = 1.0, share: float = 0.95, n_max: int = 1000) -> int | None:
    """Uniform sampling on the limit objective, every n from 1 to ``n_max``: the exact
    sample count from which ``share`` of seeds are within ``mm`` on every axis."""
    picks = uniform_limit_picks(task, n_max, seeds, reading)
    shares = within_every_axis(picks - closed_form(task, reading), mm)
    return first_budget_holding(list(range(1, n_max + 1)), list(shares), share)


def compare(task: Task | None = None, budgets: Iterable[int] = (10, 20, 30, 50, 100), seeds: int | Iterable[int] = 1000,
            reading: Reading = DEFAULT, schemes: Sequence[str] = SCHEMES, progress: bool = False) -> dict[str, Study]:
    """Uniform sampling (on the same limit objective) and each scheme at the same
    budgets: method name -> :class:`Study`, rows per budget. ``progress`` prints one
    line per method as it finishes, with its wall time."""
    budgets = sorted(set(budgets))
    n_seeds = len(seed_list(seeds))
    runs = [("uniform", lambda: study_uniform_limit(task, budgets, seeds, reading))]
    runs += [(s, lambda s=s: study_adaptive(task, budgets, seeds, s, reading)) for s in schemes]
    out = {}
    for name, make in runs:
        start = time.perf_counter()
        out[name] = make()
        if progress:
            print(f"{name}: {len(budgets)} budgets x {n_seeds} seeds in {time.perf_counter() - start:.1f} s", flush=True)
    return out


def format_compare(studies: Mapping[str, Study], budgets: Sequence[int] = (10, 20, 30, 50, 100),
                   title: str = "Table 1") -> str:
    """:func:`compare`'s studies as text: per method and listed budget, the median and
    95th percentile of the distance to the optimum (mm) and the shares of seeds within 1
    and 2 mm on every axis."""
    seeds = len(next(iter(studies.values())).seeds)
    lines = [f"{title}, {seeds} seeds: distance to the optimum (mm) and share of seeds within 1 / 2 mm on every axis",
             f"{'method':<8} {'budget':>6} {'median':>8} {'p95':>8} {'1 mm':>7} {'2 mm':>7}"]
    for name, result in studies.items():
        for row in result.rows:
            if row.samples in budgets:
                lines.append(f"{name:<8} {row.samples:>6} {row.median_error_mm:>8.3f} {row.p95_error_mm:>8.3f} "
                             f"{row.within(1):>7.1%} {row.within(2):>7.1%}")
    return "\n".join(lines)


def axis_within(errors: np.ndarray, mm: float = 1.0) -> np.ndarray:
    """Per axis (the last axis of ``errors``), the share of seeds (axis 0) within ``mm``."""
    return np.mean(np.abs(errors) <= mm + 1e-9, axis=0)


def runs_at(budget: int = DEFAULT_BUDGET, seeds: int | Iterable[int] = 1000,
            tasks: Mapping[str, Callable[[], Task]] | None = None, schemes: Sequence[str] = SCHEMES,
            reading: Reading = DEFAULT) -> dict[str, dict[str, Run]]:
    """Every scheme on every task (default :data:`TASKS`) at one budget: task -> scheme -> :class:`Run`."""
    tasks = TASKS if tasks is None else tasks
    return {name: {s: run(make(), s, budget, seeds, reading) for s in schemes} for name, make in tasks.items()}


def format_runs_at(runs: Mapping[str, Mapping[str, Run]], mm: float = 1.0) -> str:
    """:func:`runs_at` as text: per task and scheme, the share of seeds within ``mm`` on
    every axis and, in brackets, per axis (%)."""
    schemes = list(next(iter(runs.values())))
    lines = [f"{'task':<9}" + "".join(f"{s:>24}" for s in schemes)]
    for name, by_scheme in runs.items():
        cells = []
        for result in by_scheme.values():
            per_axis = "/".join(f"{100 * v:.0f}" for v in axis_within(result.errors, mm))
            cells.append(f"{within_every_axis(result.errors, mm):.1%} ({per_axis})")
        lines.append(f"{name:<9}" + "".join(f"{c:>24}" for c in cells))
    return "\n".join(lines)


def failures(runs: Mapping[str, Mapping[str, Run]], mm: float = 1.0, share: float = 0.95) -> dict[str, list[str]]:
    """Where each scheme fails in :func:`runs_at`'s runs: scheme -> ["task (axes)", ...]
    for every task with an axis on which fewer than ``share`` of seeds are within ``mm``."""
    out: dict[str, list[str]] = {}
    for name, by_scheme in runs.items():
        for s, result in by_scheme.items():
            axes = [a for a, v in zip(result.task.axes, axis_within(result.errors, mm)) if v < share - 1e-12]
            out.setdefault(s, [])
            if axes:
                out[s].append(f"{name} ({', '.join(axes)})")
    return out


# --------------------------------------------------------------------------- evaluations to 1 mm

#: The budgets at which the schemes are tried when counting evaluations to 1 mm.
BUDGETS = (5, 10, 15, 20, 25, 30, 40, 50, 60, 80, 100, 150, 200, 300)
#: The sample counts at which APBI as the paper runs it (its sampled objective) is tried.
PAPER_COUNTS = (20, 30, 40, 54, 60, 80, 100, 150, 200, 250, 300, 400, 500, 600, 800, 1000)
#: Uniform sampling on the limit objective is tried at every n from 1 to this.
UNIFORM_N_MAX = 1000
#: The columns of :func:`evaluations_needed`, in order, and the largest count each tries.
EVALUATION_METHODS = {"uniform, paper": PAPER_COUNTS[-1], "uniform, limit": UNIFORM_N_MAX,
                      **{s: BUDGETS[-1] for s in SCHEMES}}


def evaluations_needed(task: Task, seeds: int | Iterable[int] = 1000, reading: Reading = DEFAULT,
                       mm: float = 1.0, share: float = 0.95) -> dict[str, int | None]:
    """Per method, the evaluations per axis from which ``share`` of seeds are within
    ``mm`` of the continuous optimum on every axis (None: not by the largest tried):
    "uniform, paper" is APBI as the paper runs it (:func:`apbi_lite.study`, at
    :data:`PAPER_COUNTS`), "uniform, limit" the paper's samples on the limit objective
    (every n to :data:`UNIFORM_N_MAX`), then each scheme (at :data:`BUDGETS`). About
    9 s per task for 1,000 seeds."""
    out = {"uniform, paper": evaluations_to(study(task, PAPER_COUNTS, seeds, reading), mm, share),
           "uniform, limit": uniform_evaluations_to(task, seeds, reading, mm, share, UNIFORM_N_MAX)}
    for scheme in SCHEMES:
        out[scheme] = evaluations_to(study_adaptive(task, BUDGETS, seeds, scheme, reading), mm, share)
    return out


def format_evaluations(table: Mapping[str, Mapping[str, int | None]]) -> str:
    """task -> :func:`evaluations_needed` as text; "> N" where a method never holds up to N."""
    lines = [f"{'task':<9}" + "".join(f"{m:>16}" for m in EVALUATION_METHODS)]
    for name, needed in table.items():
        lines.append(f"{name:<9}" + "".join(
            f"{needed[m] if needed[m] is not None else f'> {largest}':>16}" for m, largest in EVALUATION_METHODS.items()))
    return "\n".join(lines)


#: :func:`evaluations_needed` on each of :data:`TASKS` for seeds 0..999, as recorded from
#: ``python -m benchmarks adaptive``. Recomputing takes about 35 s, too long for notebook
#: 06, which prints this record; ``tests/test_adaptive.py`` recomputes it and fails if the
#: package no longer gives these numbers.
RECORDED_EVALUATIONS: dict[str, dict[str, int | None]] = {
    "paper": {"uniform, paper": 400, "uniform, limit": 306, "belief": 20, "refine": 300, "cem": 50},
    "two-peak": {"uniform, paper": 400, "uniform, limit": 451, "belief": 25, "refine": 300, "cem": 300},
    "edge": {"uniform, paper": None, "uniform, limit": 289, "belief": 15, "refine": 25, "cem": 100},
    "apart": {"uniform, paper": None, "uniform, limit": 309, "belief": None, "refine": 25, "cem": 50},
}
#: The seeds :data:`RECORDED_EVALUATIONS` was computed over.
RECORDED_SEEDS = 1000


# --------------------------------------------------------------------------- harder tasks

def two_peak_task() -> Task:
    """Observers that disagree on x: two broad ones (16 mm intervals) say 34-36 mm, a
    narrow one (4 mm) says 61 mm, 25 mm away; the main sensor (50-62 mm) is between,
    nearer the lone one. On y and z everyone roughly agrees (Table 1's main y and z).

    In the continuous limit x's value is the observers' beliefs weighted by how well
    each agrees with the main sensor on the next axis (the reward term vanishes against
    the backup, :mod:`apbi_lite.references`), so it has two peaks: the narrow one at
    61 mm, the taller, and the broad pair's at about 35 mm, 0.62 of its height but
    four times as wide, so that from a distance it looks the better."""
    return task_from_dict({
        "range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
        "main": {"x": [50, 62], "y": [40, 44], "z": [36, 42]},
        "observers": [
            {"x": [26, 42], "y": [40, 44], "z": [37, 41]},
            {"x": [28, 44], "y": [40, 44], "z": [37, 41]},
            {"x": [59, 63], "y": [41, 45], "z": [38, 42]},
        ],
    })


def edge_task() -> Task:
    """A narrow peak near the edge of the range: on x every sensor lies within 4 mm of 0,
    on z within 5 mm of 150, with 2-3 mm intervals; y is ordinary."""
    return task_from_dict({
        "range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
        "main": {"x": [1, 4], "y": [60, 66], "z": [146, 149]},
        "observers": [
            {"x": [0, 2], "y": [58, 64], "z": [147, 149]},
            {"x": [2, 4], "y": [62, 68], "z": [145, 148]},
            {"x": [1, 3], "y": [59, 67], "z": [148, 150]},
        ],
    })


def apart_task() -> Task:
    """The main sensor disagrees with every observer on the last axis (z): the value there
    is b times R (nothing after the last horizon), whose peak lies between the observers
    (around 47 mm) and the main sensor (63 mm), in the tail of the observers' belief."""
    return task_from_dict({
        "range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
        "main": {"x": [35, 44], "y": [40, 44], "z": [60, 66]},
        "observers": [
            {"x": [33, 40], "y": [41, 44], "z": [44, 50]},
            {"x": [31, 47], "y": [37, 41], "z": [43, 51]},
            {"x": [32, 42], "y": [40, 47], "z": [45, 49]},
        ],
    })


#: The tasks the benchmark and the notebook measure every method on.
TASKS: dict[str, Callable[[], Task]] = {"paper": paper_task, "two-peak": two_peak_task, "edge": edge_task, "apart": apart_task}
