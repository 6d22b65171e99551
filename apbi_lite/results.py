"""What every method returns: a :class:`Solution` for one policy, a :class:`Study` over
seeds with one :class:`CountStats` row per sample count or budget, and
:func:`share_within`, the one definition of "within mm on every axis".

A uniform run is counted in ``samples`` (the paper's n, Definition 2); an adaptive one in
``budget`` (value-function evaluations per axis). Each result sets the one that applies
and leaves the other None; ``evaluations`` is whichever is set, what a plot's x-axis shows.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.special import ndtri

from .paper import TABLE2
from .readings import Reading
from .task import Task, paper_task

#: Picks on a whole-mm lattice sit exactly 1 or 2 mm from whole-mm references; this
#: keeps float round-off from moving them across the line.
WITHIN_TOLERANCE = 1e-9


def share_within(errors: np.ndarray, mm: float, per_axis: bool = False) -> Any:
    """The share of seeds (axis 0 of ``errors``, pick minus reference, mm) whose error is
    at most ``mm`` on every axis (the last axis); ``per_axis``: one share per axis.

    Returns a float for (seeds, axes) errors, an array when ``errors`` has more
    dimensions (e.g. (seeds, counts, axes) gives one share per count)."""
    close = np.abs(np.asarray(errors, dtype=float)) <= mm + WITHIN_TOLERANCE
    share = np.mean(close if per_axis else np.all(close, axis=-1), axis=0)
    return float(share) if np.ndim(share) == 0 else share


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson score interval for a share of ``successes`` out of ``n`` (as fractions):
    unlike p +- z sqrt(p (1 - p) / n) it stays inside [0, 1] and keeps its coverage near
    0 and 1, where the shares of seeds within 1 mm often are (Wilson, 1927)."""
    if n < 1:
        raise ValueError(f"a share needs at least one trial, got n = {n}")
    if not 0 <= successes <= n:
        raise ValueError(f"successes must be between 0 and n = {n}, got {successes}")
    z = float(ndtri(0.5 + confidence / 2))
    p, z2 = successes / n, z * z / n
    centre = (p + z2 / 2) / (1 + z2)
    half = z / (1 + z2) * math.sqrt(p * (1 - p) / n + z2 / (4 * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def share_text(share: float, interval: tuple[float, float]) -> str:
    """A share with its interval, in percent: "7.5% [6.0, 9.3]"."""
    return f"{100 * share:.1f}% [{100 * interval[0]:.1f}, {100 * interval[1]:.1f}]"


def seeds_share(share: float, seeds: int) -> str:
    """A share of ``seeds`` seeds with its 95% Wilson interval: "7.5% [6.0, 9.3]"."""
    return share_text(share, wilson_interval(round(share * seeds), seeds))


@dataclass(frozen=True)
class Solution:
    """A policy and how it was found. ``samples`` and ``values`` hold, per axis, the
    points the method evaluated and V at each (empty for the closed form)."""

    task: Task
    policy: dict[str, float]
    method: str
    reading: Reading
    n_samples: int | None = None  # uniform: the samples drawn per axis
    budget: int | None = None  # adaptive: the evaluations per axis
    seed: int | None = None
    scheme: str | None = None  # adaptive: the scheme
    step: float | None = None  # dense: the grid step, mm
    samples: dict[str, np.ndarray] = field(default_factory=dict)
    values: dict[str, np.ndarray] = field(default_factory=dict)
    #: fusion: per entry (fused_sd_mm, apbi_optimum_mm, apbi_minus_fusion_mm,
    #: apbi_minus_fusion_sd), a value per axis
    comparison: dict[str, dict[str, float]] = field(default_factory=dict)

    def as_array(self) -> np.ndarray:
        """The policy as an (axes,) array in the task's axis order."""
        return np.array([self.policy[a] for a in self.task.axes])

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready summary (what ``apbi-lite solve --json`` prints)."""
        return {
            "policy": dict(self.policy),
            "method": self.method,
            "samples": self.n_samples,
            "budget": self.budget,
            "seed": self.seed,
            "step_mm": self.step,
            "scheme": self.scheme,
            "reading": self.reading.to_dict(),
            **({"comparison": self.comparison} if self.comparison else {}),
        }


@dataclass(frozen=True)
class CountStats:
    """One sample count (or budget): every seed's pick and its error against the
    continuous optimum, in mm."""

    samples: int | None  # uniform sampling: n
    budget: int | None  # adaptive: evaluations per axis
    picks: np.ndarray  # (seeds, axes)
    errors: np.ndarray  # (seeds, axes), pick - continuous optimum
    target: np.ndarray  # (axes,), the optimum of the objective at this sample density
    drift_mm: float  # distance from the target to the continuous optimum

    @property
    def evaluations(self) -> int:
        """Value-function evaluations per axis: the samples, or the budget."""
        count = self.samples if self.samples is not None else self.budget
        assert count is not None, "a row counts samples or a budget"
        return count

    @property
    def distance(self) -> np.ndarray:
        """Euclidean error per seed (mm)."""
        return np.sqrt(np.square(self.errors).sum(axis=1))

    @property
    def median_error_mm(self) -> float:
        return float(np.median(self.distance))

    @property
    def p95_error_mm(self) -> float:
        return float(np.percentile(self.distance, 95))

    def within(self, mm: float) -> float:
        """The share of seeds whose pick is within ``mm`` of the optimum on every axis."""
        return float(share_within(self.errors, mm))

    def within_interval(self, mm: float, confidence: float = 0.95) -> tuple[float, float]:
        """The Wilson interval of :meth:`within` over the row's seeds."""
        seeds = len(self.errors)
        return wilson_interval(round(self.within(mm) * seeds), seeds, confidence)

    def within_text(self, mm: float) -> str:
        """:meth:`within` with its 95% Wilson interval, as the notebooks quote it."""
        return share_text(self.within(mm), self.within_interval(mm))

    def to_dict(self, axes: Sequence[str]) -> dict[str, Any]:
        count = {"samples": self.samples} if self.samples is not None else {"budget": self.budget}
        return {
            **count,
            "median_error_mm": round(self.median_error_mm, 4),
            "p95_error_mm": round(self.p95_error_mm, 4),
            "within_1mm": round(self.within(1.0), 4),
            "within_1mm_ci": [round(v, 4) for v in self.within_interval(1.0)],
            "within_2mm": round(self.within(2.0), 4),
            "within_2mm_ci": [round(v, 4) for v in self.within_interval(2.0)],
            "median_abs_error_mm": {a: round(float(v), 4)
                                    for a, v in zip(axes, np.median(np.abs(self.errors), axis=0))},
            "target_mm": {a: round(float(v), 4) for a, v in zip(axes, self.target)},
            "drift_mm": round(self.drift_mm, 4),
        }


@dataclass(frozen=True)
class Study:
    """A study's rows (one per sample count or budget) with what they were measured against."""

    task: Task
    reading: Reading
    seeds: np.ndarray
    optimum: np.ndarray  # the continuous optimum (axes,)
    rows: list[CountStats]
    method: str = "uniform"  # or "adaptive": rows then count budgets
    scheme: str | None = None  # the adaptive scheme

    def row(self, n: int) -> CountStats:
        """The row of n samples (or a budget of n)."""
        for r in self.rows:
            if r.evaluations == n:
                return r
        raise KeyError(n)

    def settled_share(self, n: int, mm: float = 2.0) -> float:
        """The paper's sense of "converged by n samples": the share of seeds whose pick at
        n is within ``mm`` on every axis of their own pick at the study's largest count
        (section 5.2 compares 54 samples with 300: "only differs 2mm")."""
        return float(share_within(self.row(n).picks - self.rows[-1].picks, mm))

    def records(self) -> list[dict[str, Any]]:
        """One JSON-ready dict per row (``apbi-lite study --json``)."""
        return [r.to_dict(self.task.axes) for r in self.rows]

    @property
    def counts_budgets(self) -> bool:
        return self.method == "adaptive"

    def table(self, seed_index: int = 0) -> str:
        """Text shaped like Table 2 (one seed's picks) plus the statistics over seeds."""
        axes = self.task.axes
        adaptive = self.counts_budgets
        paper = (self.method == "uniform" and self.task == paper_task()
                 and {r.evaluations for r in self.rows} <= set(TABLE2))
        whole_mm = self.method == "uniform" and self.reading.rounding == "1mm"  # only APBI's own draws are rounded
        places = 0 if whole_mm else 2
        seed = int(self.seeds[seed_index])
        title = {"uniform": "APBI sample-count study", "adaptive": f"adaptive sampling ({self.scheme}) study"}.get(
            self.method, f"{self.method} study")
        lines = [
            f"{title}: {len(self.seeds)} seeds, reading {self.reading.label()}",
            "continuous optimum (closed form): "
            + "  ".join(f"{a} {v:.2f}" for a, v in zip(axes, self.optimum)) + " mm",
            "",
        ]
        head = f"{'' if adaptive else '# of':>7}  {'Output, seed ' + str(seed) + ' (mm)':<{7 * len(axes)}}"
        sub = f"{'Budget' if adaptive else 'Samples':>7}  " + "".join(f"{a:>7}" for a in axes)
        if paper:
            head += f"  {'Paper (mm)':<{5 * len(axes)}}"
            sub += "  " + "".join(f"{a:>5}" for a in axes)
        head += f"  {'Error over seeds (mm)':<22}  {'Share within (95% Wilson interval)':<38}  Drift"
        sub += f"  {'median':>10}{'p95':>12}  {'1 mm':>19} {'2 mm':>19}  {'(mm)':>5}"
        lines += [head, sub]
        for r in self.rows:
            line = f"{r.evaluations:>7}  " + "".join(f"{v:>7.{places}f}" for v in r.picks[seed_index])
            if paper:
                line += "  " + "".join(f"{v:>5d}" for v in TABLE2[r.evaluations])
            line += (f"  {r.median_error_mm:>10.2f}{r.p95_error_mm:>12.2f}  {r.within_text(1):>19}"
                     f" {r.within_text(2):>19}  {r.drift_mm:>5.2f}")
            lines.append(line)
        return "\n".join(lines)

    def csv(self) -> str:
        """The records as CSV, one row per sample count (or budget)."""
        count = "budget" if self.counts_budgets else "samples"
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        shares = [f"within_{mm}mm{end}" for mm in (1, 2) for end in ("", "_ci_low", "_ci_high")]
        writer.writerow([count, "median_error_mm", "p95_error_mm", *shares, "drift_mm",
                         *(f"target_{a}_mm" for a in self.task.axes)])
        for rec in self.records():
            share_values = [v for mm in (1, 2) for v in (rec[f"within_{mm}mm"], *rec[f"within_{mm}mm_ci"])]
            writer.writerow([rec[count], rec["median_error_mm"], rec["p95_error_mm"], *share_values,
                             rec["drift_mm"], *rec["target_mm"].values()])
        return out.getvalue()
