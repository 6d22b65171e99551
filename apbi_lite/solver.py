"""The two entry points, ``solve`` and ``study``, and the only place that dispatches on
the method.

Methods of ``solve``: ``"uniform"``, APBI on uniformly drawn samples as the paper runs it
(section 4.3); ``"dense"``, APBI on a grid (the paper's "fine discretization");
``"closed-form"``, the continuous optimum the sampled algorithm converges to;
``"fusion"``, not APBI but the Bayesian answer beside it (the product of all the sensors'
Gaussians, :func:`apbi_lite.exact.fusion`), with how far APBI's optimum sits from it;
``"adaptive"``, a fixed budget of evaluations per axis placed by an adaptive scheme
(:mod:`apbi_lite.adaptive`). Each returns a :class:`~apbi_lite.results.Solution` whose
``policy`` maps each axis to millimetres. ``study`` runs ``"uniform"`` or ``"adaptive"``
over many seeds and returns a :class:`~apbi_lite.results.Study`, as do the non-adaptive
baselines ``"stratified"``, ``"lattice"`` and ``"sobol"`` (:mod:`apbi_lite.adaptive.designs`,
scored on the same limit objective as the adaptive schemes).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from .adaptive import DEFAULT_BUDGET, DEFAULT_SCHEME, DESIGNS, solve_adaptive, study_adaptive, study_design
from .algorithm import Picks, apbi
from .convergence.study import uniform_study
from .errors import InputError
from .exact import closed_form, dense_grid, fusion
from .paper import TABLE2_SAMPLES
from .readings import DEFAULT, Reading
from .results import Solution, Study
from .sampling import check_sample_count, check_seed, uniform_samples
from .task import Task, paper_task

METHODS = ("uniform", "dense", "closed-form", "fusion", "adaptive")
STUDY_METHODS = ("uniform", "adaptive", *DESIGNS)


def solve(task: Task | None = None, n_samples: int = 300, seed: int = 0, method: str = "uniform",
          reading: Reading = DEFAULT, step: float = 1.0, scheme: str | None = None,
          budget: int | None = None) -> Solution:
    """Find the policy for ``task`` (default: the paper's Table 1) with ``method``.

    ``n_samples`` applies to uniform sampling, ``step`` (mm) to the grid, ``scheme`` and
    ``budget`` (evaluations per axis) to the adaptive method, ``seed`` to both random ones.
    """
    task = task or paper_task()
    if method == "uniform":
        n_samples, seed = check_sample_count(n_samples), check_seed(seed)
        samples = uniform_samples(task, n_samples, seed, reading)
        return _from_picks(task, method, reading, samples, apbi(task, samples, reading), n_samples=n_samples, seed=seed)
    if method == "dense":
        grids, picks = dense_grid(task, step, reading)
        return _from_picks(task, method, reading, grids, picks, step=step)
    if method == "closed-form":
        optimum = closed_form(task, reading)
        return Solution(task, dict(zip(task.axes, map(float, optimum))), method, reading)
    if method == "fusion":
        return _fusion(task, reading)
    if method == "adaptive":
        return solve_adaptive(task, scheme or DEFAULT_SCHEME, DEFAULT_BUDGET if budget is None else budget, seed,
                              reading)
    raise InputError("method", f"unknown method {method!r}; choose from {', '.join(METHODS)}")


def study(task: Task | None = None, samples: Iterable[int] = TABLE2_SAMPLES, seeds: int | Iterable[int] = 1000,
          reading: Reading = DEFAULT, method: str = "uniform", scheme: str | None = None) -> Study:
    """Run a method for every sample count and seed (``seeds``: a count K for 0..K-1, or
    a list): the Table 2 study over seeds (:mod:`apbi_lite.convergence.study`). With
    ``method="adaptive"`` the counts are budgets of evaluations per axis for ``scheme``;
    with a design (``"stratified"``, ``"lattice"``, ``"sobol"``) they are its points per axis."""
    task = task or paper_task()
    if method == "uniform":
        return uniform_study(task, samples, seeds, reading)
    if method == "adaptive":
        return study_adaptive(task, samples, seeds, scheme or DEFAULT_SCHEME, reading)
    if method in DESIGNS:
        return study_design(task, samples, seeds, method, reading)
    raise InputError("method", f"unknown method {method!r}; choose from {', '.join(STUDY_METHODS)}")


def _fusion(task: Task, reading: Reading) -> Solution:
    """The fused belief's mean as the policy, and APBI's continuous optimum against it."""
    mean, sd = fusion(task, reading)
    offset = closed_form(task, reading) - mean

    def per_axis(values: np.ndarray) -> dict[str, float]:
        return dict(zip(task.axes, map(float, values)))

    comparison = {"fused_sd_mm": per_axis(sd), "apbi_optimum_mm": per_axis(mean + offset),
                  "apbi_minus_fusion_mm": per_axis(offset), "apbi_minus_fusion_sd": per_axis(offset / sd)}
    return Solution(task, per_axis(mean), "fusion", reading, comparison=comparison)


def _from_picks(task: Task, method: str, reading: Reading, samples: Sequence[np.ndarray], picks: Picks,
                n_samples: int | None = None, seed: int | None = None, step: float | None = None) -> Solution:
    return Solution(
        task, dict(zip(task.axes, map(float, picks.policy))), method, reading, n_samples=n_samples, seed=seed,
        step=step, samples=dict(zip(task.axes, samples)), values=dict(zip(task.axes, picks.values)),
    )
