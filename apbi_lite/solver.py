"""One entry point for a policy: ``solve(task, method=...)``.

Methods: ``"uniform"``, APBI on uniformly drawn samples as the paper runs it (section
4.3); ``"dense"``, APBI on a grid (the paper's "fine discretization"); ``"closed-form"``,
the continuous optimum the sampled algorithm converges to; ``"adaptive"``, a fixed budget
of evaluations per axis placed by an adaptive scheme (:mod:`apbi_lite.adaptive`). All return a
:class:`Solution` whose ``policy`` maps each axis to millimetres.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .algorithm import apbi
from .errors import InputError
from .readings import DEFAULT, Reading
from .references import closed_form, dense_grid
from .sampling import check_sample_count, check_seed, uniform_samples
from .task import Task, paper_task

METHODS = ("uniform", "dense", "closed-form", "adaptive")


@dataclass(frozen=True)
class Solution:
    """A policy and how it was found; ``samples`` and ``values`` (per axis, the samples
    APBI saw and V at each) are empty for the closed form."""

    task: Task
    policy: dict[str, float]
    method: str
    reading: Reading
    n_samples: int | None = None  # the samples drawn, or the adaptive budget per axis
    seed: int | None = None
    scheme: str | None = None  # the adaptive scheme
    step: float | None = None
    samples: dict[str, np.ndarray] = field(default_factory=dict)
    values: dict[str, np.ndarray] = field(default_factory=dict)

    def as_array(self) -> np.ndarray:
        """The policy as an (axes,) array in the task's axis order."""
        return np.array([self.policy[a] for a in self.task.axes])

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready summary (what ``apbi-lite solve --json`` prints)."""
        return {
            "policy": dict(self.policy),
            "method": self.method,
            "samples": self.n_samples,
            "seed": self.seed,
            "step_mm": self.step,
            "scheme": self.scheme,
            "reading": self.reading.to_dict(),
        }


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
    if method == "adaptive":
        from .adaptive import DEFAULT_BUDGET, DEFAULT_SCHEME, solve_adaptive  # lazy: adaptive imports this module

        return solve_adaptive(task, scheme or DEFAULT_SCHEME, DEFAULT_BUDGET if budget is None else budget, seed, reading)
    raise InputError("method", f"unknown method {method!r}; choose from {', '.join(METHODS)}")


def _from_picks(task: Task, method: str, reading: Reading, samples, picks, **how) -> Solution:
    return Solution(
        task,
        dict(zip(task.axes, map(float, picks.policy))),
        method,
        reading,
        samples=dict(zip(task.axes, samples)),
        values=dict(zip(task.axes, picks.values)),
        **how,
    )

