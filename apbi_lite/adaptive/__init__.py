"""Adaptive point selection for APBI: where to spend a fixed budget of evaluations.

The paper's title says "adaptive", but section 4.3 samples uniformly ("uniform sampling
was employed, which will be improved in future works") and the conclusion (section 6)
leaves "sampling optimization using MonteCarlo Method" for later. This package is that
later: schemes that choose their points as they go, behind one interface, each
spending exactly ``budget`` value-function evaluations per horizon (axis) and returning
the best point it evaluated.

**One objective for every method.** Under the default reading the backup of Algorithm 4
is a sum over the next horizon's samples, so the function APBI maximises depends on the
samples themselves (it moves with their density; :mod:`apbi_lite.convergence.study` calls
that "drift"). A scheme that picks its own points would then maximise a function of its
own choosing, and errors would not compare. So every method here, uniform sampling
included, evaluates the value function of the continuous limit,
:func:`apbi_lite.exact.axis_objectives` with ``density=None``: per axis a Gaussian
mixture whose optimum is the closed form's (:func:`apbi_lite.exact.closed_form`).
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
inside the axis's sampling interval (``exact.Mixture.lo``/``hi``, Definition 1)
by construction: truncated normals by inverse CDF, windows clipped to the interval.
The points are continuous: the reading's ``rounding`` applies to the paper's uniform
draws (so uniform sampling's error cannot fall below the optimum's distance to the
nearest whole millimetre), not to the schemes.

**A black-box exercise.** The limit objective has a closed-form argmax
(:func:`apbi_lite.exact.closed_form`, zero evaluations), so none of this is needed to
solve Table 1: the schemes are run as black-box optimisers, seeing only the values they
ask for, to learn where evaluations should go when no closed form is at hand.

The schemes (:data:`SCHEME_INFO` holds each one's idea and assumptions):

``belief``
    Belief-seeded kernel search: half the budget drawn from the observers' belief, then
    ever narrower Gaussian kernels around the most promising points. A search for the
    maximum; it estimates nothing. Uses the task's sensor intervals (Definition 4).
``prior``
    The ablation of ``belief``: the whole budget drawn from the belief, nothing adapted.
``refine``
    Successive refinement: a stratified sweep of the interval, then ever smaller windows
    around the best point. Knows nothing of the sensors. One peak: the one that looks
    best at the sweep's spacing.
``cem``
    The cross-entropy method: one Gaussian refitted to the best points each round.
    Knows nothing of the sensors. One peak.

The non-adaptive baselines (:mod:`apbi_lite.adaptive.designs`: ``stratified``,
``lattice``, ``sobol``) place all their points at once and are scored on the same
objective.

The modules: ``objective`` (one axis's counted objective and the draws), ``schemes``
(the searches), ``designs`` (the non-adaptive baselines), ``runs`` (over seeds, a seed's
solution, studies over budgets, the baselines' studies), ``tasks`` (harder tasks), ``comparison`` and ``tables`` (what
notebook 06 and the benchmark report), ``plots``. The names below are the ones the
notebook and the benchmark use.
"""

from .comparison import (
                         BUDGETS,
                         EVALUATION_METHODS,
                         PAPER_COUNTS,
                         RECORDED_EVALUATIONS,
                         RECORDED_SEEDS,
                         RESAMPLES,
                         UNIFORM_N_MAX,
                         Threshold,
                         compare,
                         distinct_at,
                         evaluations_needed,
                         failures,
                         first_budget_holding,
                         runs_at,
                         successes,
                         threshold,
)
from .designs import DESIGNS, distinct_points, unit_design
from .objective import AxisProblem, CountedObjective, axis_problems
from .runs import (
                         DEFAULT_BUDGET,
                         Run,
                         run,
                         solve_adaptive,
                         study_adaptive,
                         study_design,
                         study_uniform_limit,
                         uniform_limit_picks,
)
from .schemes import DEFAULT_SCHEME, SCHEME_INFO, SCHEMES, Scheme, SearchTrace, cem_refit, check_scheme
from .tables import format_ablation, format_compare, format_evaluations, format_runs_at, share_text
from .tasks import TASKS, apart_task, edge_task, two_peak_task

__all__ = [
    "BUDGETS", "EVALUATION_METHODS", "PAPER_COUNTS", "RECORDED_EVALUATIONS", "RECORDED_SEEDS", "RESAMPLES",
    "Threshold", "UNIFORM_N_MAX", "compare", "distinct_at", "format_ablation", "evaluations_needed",
    "failures", "first_budget_holding", "runs_at", "successes", "threshold",
    "DESIGNS", "distinct_points", "unit_design", "AxisProblem", "CountedObjective",
    "axis_problems", "DEFAULT_BUDGET", "Run", "run", "solve_adaptive", "study_adaptive", "study_design",
    "study_uniform_limit", "uniform_limit_picks", "DEFAULT_SCHEME", "SCHEME_INFO", "SCHEMES", "Scheme",
    "SearchTrace", "cem_refit", "check_scheme", "format_compare", "format_evaluations", "format_runs_at",
    "share_text", "TASKS", "apart_task", "edge_task", "two_peak_task",
]
