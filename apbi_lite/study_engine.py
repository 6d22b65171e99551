"""The sample-count study behind Table 2, over many seeds instead of one.

Table 2 reports one seed's pick per sample count. For each count and each of many
seeds, this runs APBI on that seed's first n samples (draws are nested, so a seed's
samples grow as n grows, as in a convergence study), and measures the pick's error
against the continuous optimum (:func:`apbi_lite.references.closed_form`).

With the summed backup (the default reading) the objective itself moves with n; the
``target`` of each row is the optimum of the objective at that sample density, and its
distance from the continuous optimum (``drift_mm``) is the part of the error that more
samples of the same objective would not remove.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from .algorithm import SensorGaussians, apbi
from .errors import InputError
from .readings import DEFAULT, Reading
from .references import closed_form, sample_density
from .sampling import check_sample_count, seed_list, uniform_samples
from .task import Task, paper_task

#: The sample counts of Table 2.
TABLE2_SAMPLES = (20, 40, 50, 54, 60, 80, 100, 150, 300)

#: Table 2 as published (section 5.2, "Seed = 1.98"): sample count -> (x, y, z) mm.
PAPER_TABLE2 = {
    20: (32, 32, 32), 40: (39, 39, 39), 50: (39, 40, 40), 54: (39, 41, 40), 60: (39, 41, 40),
    80: (39, 41, 40), 100: (39, 41, 40), 150: (37, 43, 40), 300: (37, 43, 40),
}

#: Seeds per block: bounds memory (block x samples x observers doubles per array).
SEED_BLOCK = 2000


@dataclass(frozen=True)
class CountStats:
    """One sample count: every seed's pick and its error against the optimum, in mm."""

    samples: int
    picks: np.ndarray  # (seeds, axes)
    errors: np.ndarray  # (seeds, axes), pick - continuous optimum
    target: np.ndarray  # (axes,), the optimum of the objective at this sample density
    drift_mm: float  # distance from the target to the continuous optimum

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
        return float(np.mean(np.all(np.abs(self.errors) <= mm + 1e-9, axis=1)))

    def to_dict(self, axes: Sequence[str]) -> dict:
        return {
            "samples": self.samples,
            "median_error_mm": round(self.median_error_mm, 4),
            "p95_error_mm": round(self.p95_error_mm, 4),
            "within_1mm": round(self.within(1.0), 4),
            "within_2mm": round(self.within(2.0), 4),
            "median_abs_error_mm": {a: round(float(v), 4) for a, v in zip(axes, np.median(np.abs(self.errors), axis=0))},
            "target_mm": {a: round(float(v), 4) for a, v in zip(axes, self.target)},
            "drift_mm": round(self.drift_mm, 4),
        }


@dataclass(frozen=True)
class Study:
    """The study's rows (one per sample count) with what they were measured against."""

    task: Task
    reading: Reading
    seeds: np.ndarray
    optimum: np.ndarray  # the continuous optimum (axes,)
    rows: list[CountStats]
    method: str = "uniform"  # or "adaptive": then a row's ``samples`` is its budget per axis
    scheme: str | None = None  # the adaptive scheme

    def row(self, n: int) -> CountStats:
        for r in self.rows:
            if r.samples == n:
                return r
        raise KeyError(n)

    def settled_share(self, n: int, mm: float = 2.0) -> float:
        """The paper's sense of "converged by n samples": the share of seeds whose pick at
        n is within ``mm`` on every axis of their own pick at the study's largest count
        (section 5.2 compares 54 samples with 300: "only differs 2mm")."""
        last = self.rows[-1].picks
        return float(np.mean(np.all(np.abs(self.row(n).picks - last) <= mm + 1e-9, axis=1)))

    def records(self) -> list[dict]:
        """One JSON-ready dict per sample count (``apbi-lite study --json``)."""
        return [r.to_dict(self.task.axes) for r in self.rows]

    def table(self, seed_index: int = 0) -> str:
        """Text shaped like Table 2 (one seed's picks) plus the statistics over seeds."""
        axes = self.task.axes
        adaptive = self.method == "adaptive"
        paper = (self.method == "uniform" and self.task == paper_task()
                 and set(r.samples for r in self.rows) <= set(PAPER_TABLE2))
        places = 2 if adaptive or self.reading.rounding == "none" else 0
        seed = int(self.seeds[seed_index])
        title = {"uniform": "APBI sample-count study", "adaptive": f"adaptive sampling ({self.scheme}) study"}.get(
            self.method, f"APBI sample-count study, {self.method}")
        lines = [
            f"{title}: {len(self.seeds)} seeds, reading {self.reading.label()}",
            "continuous optimum (closed form): " + "  ".join(f"{a} {v:.2f}" for a, v in zip(axes, self.optimum)) + " mm",
            "",
        ]
        head = f"{'' if adaptive else '# of':>7}  {'Output, seed ' + str(seed) + ' (mm)':<{7 * len(axes)}}"
        sub = f"{'Budget' if adaptive else 'Samples':>7}  " + "".join(f"{a:>7}" for a in axes)
        if paper:
            head += f"  {'Paper (mm)':<{5 * len(axes)}}"
            sub += "  " + "".join(f"{a:>5}" for a in axes)
        head += f"  {'Error over seeds (mm)':<22}  {'Share within':<13}  Drift"
        sub += f"  {'median':>10}{'p95':>12}  {'1 mm':>6} {'2 mm':>6}  {'(mm)':>5}"
        lines += [head, sub]
        for r in self.rows:
            line = f"{r.samples:>7}  " + "".join(f"{v:>7.{places}f}" for v in r.picks[seed_index])
            if paper:
                line += "  " + "".join(f"{v:>5d}" for v in PAPER_TABLE2[r.samples])
            line += f"  {r.median_error_mm:>10.2f}{r.p95_error_mm:>12.2f}  {r.within(1):>6.1%} {r.within(2):>6.1%}  {r.drift_mm:>5.2f}"
            lines.append(line)
        return "\n".join(lines)

    def csv(self) -> str:
        """The records as CSV, one row per sample count."""
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["samples", "median_error_mm", "p95_error_mm", "within_1mm", "within_2mm", "drift_mm",
                         *(f"target_{a}_mm" for a in self.task.axes)])
        for rec in self.records():
            writer.writerow([rec["samples"], rec["median_error_mm"], rec["p95_error_mm"], rec["within_1mm"],
                             rec["within_2mm"], rec["drift_mm"], *rec["target_mm"].values()])
        return out.getvalue()


def study(task: Task | None = None, samples: Iterable[int] = TABLE2_SAMPLES, seeds: int | Iterable[int] = 1000,
          reading: Reading = DEFAULT, method: str = "uniform", scheme: str | None = None) -> Study:
    """Run APBI for every sample count and seed (``seeds``: a count K for 0..K-1, or a list).

    With ``method="adaptive"`` the counts are budgets of evaluations per axis for
    ``scheme`` (:func:`apbi_lite.adaptive.study_adaptive`).
    """
    task = task or paper_task()
    if method == "adaptive":
        from .adaptive import DEFAULT_SCHEME, study_adaptive  # lazy: adaptive imports this module

        return study_adaptive(task, samples, seeds, scheme or DEFAULT_SCHEME, reading)
    if method != "uniform":
        raise InputError("method", f"unknown method {method!r}; choose from uniform, adaptive")
    counts = sorted({check_sample_count(n) for n in samples})
    if not counts:
        raise InputError("samples", "needs at least one sample count")
    seed_values = seed_list(seeds)
    optimum = closed_form(task, reading)
    sensors = SensorGaussians.of(task, reading)
    picks = {n: [] for n in counts}
    for start in range(0, len(seed_values), SEED_BLOCK):
        block = uniform_samples(task, counts[-1], seed_values[start:start + SEED_BLOCK], reading)
        for n in counts:
            picks[n].append(apbi(task, [u[:, :n] for u in block], reading, sensors).policy)
    rows = []
    for n in counts:
        p = np.concatenate(picks[n])
        target = closed_form(task, reading, sample_density(task, n, reading))
        rows.append(CountStats(n, p, p - optimum, target, float(np.linalg.norm(target - optimum))))
    return Study(task, reading, seed_values, optimum, rows)
