"""The table of readings: what each resolution of the paper's open choices gives (notebook 04).

Section 5.2 reports "the optimal policy for the assumed input sets are (37, 43, 40)".
Which readings of Definitions 1-6 and Algorithms 1-4 (:mod:`apbi_lite.readings`) give
that? Everything here is computed in closed form (:func:`apbi_lite.exact.closed_form`,
about a millisecond per reading) or on the paper's 1 mm grid, except the optional share
of seeds whose 300-sample pick is the paper's, which runs the sampled algorithm.

Two facts shape the answers. The continuous optimum must be reported in whole mm, and
rounding half up flips at k + 0.5 mm: y sits at 42.53 under the default reading, 0.03 mm
from 42.5. And with the summed backup (Algorithm 4) the objective itself moves with the
sample density rho (samples per mm); gamma and rho enter only as the product gamma rho.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..exact import axis_objectives, closed_form, dense_grid, sample_density
from ..paper import REPORTED_OPTIMUM
from ..readings import DEFAULT, OPTIONS, Reading
from ..sampling import sample_bounds
from ..task import Task, paper_task, reordered, task_from_dict, with_gamma
from .study import uniform_study

#: Sample densities (samples per mm on 0..150) worth showing: about 20 and 54 samples,
#: the 1 mm grid (about 150), 300 samples, and two much denser ones.
SHOWN_DENSITIES = (0.13, 0.36, 1.0, 2.0, 10.0, 100.0)


def round_half_up(v) -> np.ndarray:
    """Round to whole millimetres with halves going up (42.5 -> 43), as a reader would."""
    return np.floor(np.asarray(v, dtype=float) + 0.5)


def flip_margin(v) -> np.ndarray:
    """Signed distance (mm) from the nearest k + 0.5, where rounding half up flips:
    42.534 -> +0.034 (it rounds to 43, and 0.034 mm less would make it 42)."""
    v = np.asarray(v, dtype=float)
    return v - (np.floor(v) + 0.5)


def _tied(values: np.ndarray) -> np.ndarray:
    """Which entries equal the largest to within 1e-9 (relative): ties, not rounding noise."""
    return np.isclose(values, values.max(), rtol=1e-9, atol=0.0)


def whole_mm_optimum(task: Task, reading: Reading = DEFAULT, density: float | np.ndarray | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
    """The best whole millimetre of each axis's objective at ``density`` (samples per mm;
    ``None``: the limit), and whether two whole mm tie (the lower is returned, as
    ``argmax`` does). Samples rounded to 1 mm can only land on whole millimetres, so as
    they grow dense their pick aims here, not at the continuous optimum."""
    picks, ties = [], []
    for (lo, hi), mixtures in zip(sample_bounds(task, reading), axis_objectives(task, reading, density)):
        mm = np.arange(math.ceil(lo), math.floor(hi) + 1, dtype=float)
        best = mm[_tied(np.max([mix(mm) for mix in mixtures], axis=0))]
        picks.append(best[0])
        ties.append(best.size > 1)
    return np.array(picks), np.array(ties)


def optimum_ties(task: Task, reading: Reading = DEFAULT, density: float | None = None) -> np.ndarray:
    """Per axis, whether the continuous optimum is a tie between two places: with
    observations "max" two observers' peaks can be equally high (Table 1's z: observers 1
    and 2 mirror each other about the main sensor), and the closed form then returns the
    first observer's. Ties inside one observer's mixture are not looked for."""
    out = []
    for mixtures in axis_objectives(task, reading, density):
        modes = np.array([mix.mode() for mix in mixtures])
        values = np.array([max(m(u) for m in mixtures) for u in modes])
        tied = modes[_tied(values)]
        out.append(bool(np.ptp(tied) > 1e-6))
    return np.array(out)


#: A sample density (per mm) large enough to stand for "as n grows", yet finite: where
#: the dense limit ties two whole millimetres (observations "max": one observer's peak
#: exactly between them), the reward term, which every finite n keeps, decides.
LARGE_DENSITY = 1e6


def converges_to(task: Task, reading: Reading = DEFAULT) -> tuple[np.ndarray, np.ndarray]:
    """Where the picks, reported in whole mm, settle as the samples grow dense, and
    whether that is a tie, per axis.

    Under 1 mm rounding: the best whole mm at :data:`LARGE_DENSITY`. Without rounding the
    picks scatter around the continuous optimum, so the report is that optimum rounded
    half up, and a tie when the optimum sits exactly on a flip (k + 0.5) or ties with
    another peak: there the reported millimetre is a coin flip at every n.
    """
    if reading.rounding == "1mm":
        return whole_mm_optimum(task, reading, LARGE_DENSITY)
    optimum = closed_form(task, reading)
    return round_half_up(optimum), optimum_ties(task, reading) | np.isclose(flip_margin(optimum), 0.0, atol=1e-9)


@dataclass(frozen=True)
class ReadingRow:
    """What one reading gives for a task, every position in mm (axes in the task's order)."""

    reading: Reading
    optimum: np.ndarray  # the continuous optimum (closed form, limit of dense samples)
    optimum_tie: np.ndarray  # per axis, whether that optimum ties with another place
    converges_to: np.ndarray  # where the picks go in whole mm as n grows (:func:`converges_to`)
    tie: np.ndarray  # per axis, whether converges_to is a tie between two whole mm
    grid_1mm: np.ndarray  # APBI on the 1 mm grid: section 5.2's "fine discretization"
    reported: np.ndarray  # what the paper reports, to compare with
    share_at_n: float | None  # share of seeds whose n-sample pick, rounded half up, is ``reported``
    seeds: int = 0  # how many seeds ``share_at_n`` is a share of

    @property
    def half_up(self) -> np.ndarray:
        return round_half_up(self.optimum)

    @property
    def reproduces(self) -> bool:
        """Whether the continuous optimum rounds half up to the reported optimum."""
        return bool(np.array_equal(self.half_up, self.reported))

    @property
    def margin(self) -> np.ndarray:
        return flip_margin(self.optimum)


#: The backups of the full product; the riemann backup joins the later options, varied
#: one at a time from the default (:meth:`apbi_lite.readings.Reading.variations`).
PRODUCT_BACKUPS = ("sum", "mean", "max")


def all_readings(sample_sets: Sequence[str] = ("shared",)) -> list[Reading]:
    """Every sigma rule x observation combination x backup (sum, mean, max) x sample
    rounding (in the order of :data:`apbi_lite.readings.OPTIONS`), for the given
    sample-set options; the later options stay at their defaults."""
    choices = [OPTIONS["sigma"], OPTIONS["observations"], PRODUCT_BACKUPS, OPTIONS["rounding"], tuple(sample_sets)]
    return [Reading(*c) for c in itertools.product(*choices)]


def readings_table(task: Task | None = None, readings: Iterable[Reading] | None = None, seeds: int = 200,
                   samples: int = 300, reported: Sequence[float] = REPORTED_OPTIMUM) -> list[ReadingRow]:
    """One :class:`ReadingRow` per reading (default: :func:`all_readings`).

    ``seeds`` > 0 also runs APBI on ``samples`` uniform samples for seeds 0..seeds-1
    (about 30 ms per reading at 200 seeds) and records how often the pick, rounded half
    up, is ``reported`` (Table 2 reports (37, 43, 40) at 300 samples); 0 skips it.
    """
    task = task or paper_task()
    target = np.asarray(reported, dtype=float)
    if target.shape != (len(task.axes),):
        raise InputError("reported", f"needs one value per axis ({len(task.axes)}), got {target.size}")
    rows = []
    for reading in (all_readings() if readings is None else readings):
        optimum = closed_form(task, reading)
        limit, tie = converges_to(task, reading)
        _, grid = dense_grid(task, 1.0, reading)
        share = None
        if seeds > 0:
            picks = uniform_study(task, samples=[samples], seeds=seeds, reading=reading).rows[0].picks
            share = float(np.mean(np.all(round_half_up(picks) == target, axis=1)))
        rows.append(ReadingRow(reading, optimum, optimum_ties(task, reading), limit, tie, grid.policy, target, share,
                               seeds if share is not None else 0))
    return rows


@dataclass(frozen=True)
class DensityRow:
    """The objective's own optimum at one sample density (samples per mm)."""

    density: float | None  # None: the limit of dense samples
    samples: float | None  # the sample count giving that density on the first axis's interval
    optimum: np.ndarray  # continuous optimum, mm
    whole_mm: np.ndarray  # best whole mm (where 1 mm-rounded samples at that density aim)


def density_sweep(task: Task | None = None, densities: Sequence[float] = SHOWN_DENSITIES,
                  reading: Reading = DEFAULT) -> list[DensityRow]:
    """The optimum at each density, then the limit (``closed_form(density=...)``).

    With the summed backup, the backup of axis a is rho times a constant: the larger rho,
    the less the reward R_a (the main sensor) counts against the observers' beliefs.
    """
    task = task or paper_task()
    per_mm = float(sample_density(task, 1, reading)[0])  # samples per mm for one sample
    rows = []
    for rho in list(densities) + [None]:
        samples = None if rho is None else rho / per_mm
        rows.append(DensityRow(rho, samples, closed_form(task, reading, rho), whole_mm_optimum(task, reading, rho)[0]))
    return rows


def _log_crossing(f: Callable[[float], float], lo: float, hi: float, what: str) -> float:
    """The root of f between densities lo and hi, bisected on a log scale (f changes sign)."""
    from scipy.optimize import brentq

    flo, fhi = f(lo), f(hi)
    if np.sign(flo) == np.sign(fhi):
        raise InputError("density", f"{what} does not change between {lo:g} and {hi:g} samples per mm")
    return float(math.exp(brentq(lambda t: f(math.exp(t)), math.log(lo), math.log(hi), xtol=1e-12)))


def crossing_density(task: Task | None = None, axis: str = "y", level: float = 42.5, reading: Reading = DEFAULT,
                     lo: float = 1e-3, hi: float = 1e6) -> float:
    """The sample density (per mm) at which the objective's continuous optimum on ``axis``
    crosses ``level`` mm (default: y reaching 42.5, where it starts to round to 43)."""
    task = task or paper_task()
    i = task.axes.index(axis)
    return _log_crossing(lambda rho: closed_form(task, reading, rho)[i] - level, lo, hi,
                         f"the {axis} optimum's side of {level:g} mm")


def whole_mm_crossing_density(task: Task | None = None, axis: str = "y", low_mm: float = 42.0, high_mm: float = 43.0,
                              reading: Reading = DEFAULT, lo: float = 1e-3, hi: float = 1e6) -> float:
    """The density at which the objective on ``axis`` values ``high_mm`` as much as
    ``low_mm``: above it, samples rounded to 1 mm prefer ``high_mm`` (observations "sum")."""
    task = task or paper_task()
    i = task.axes.index(axis)

    def gap(rho: float) -> float:
        mixtures = axis_objectives(task, reading, rho)[i]
        return float(max(m(high_mm) for m in mixtures) - max(m(low_mm) for m in mixtures))

    return _log_crossing(gap, lo, hi, f"which of {low_mm:g} and {high_mm:g} mm is better")


@dataclass(frozen=True)
class GammaRow:
    """What one discount factor gives: in the limit, at one sample per mm, and on the 1 mm grid."""

    gamma: float
    limit: np.ndarray
    at_1_per_mm: np.ndarray
    grid_1mm: np.ndarray


def gamma_sweep(task: Task | None = None, gammas: Sequence[float] = (0.0, 0.5, 0.9, 0.95, 0.99),
                reading: Reading = DEFAULT) -> list[GammaRow]:
    """The optimum for each gamma. Under the summed backup the limit does not depend on
    gamma > 0 (gamma scales every backup term alike); at a finite density rho only the
    product gamma rho matters."""
    task = task or paper_task()
    rows = []
    for g in gammas:
        t = with_gamma(task, g)
        rows.append(GammaRow(g, closed_form(t, reading), closed_form(t, reading, 1.0),
                             dense_grid(t, 1.0, reading)[1].policy))
    return rows


def horizon_orders(task: Task | None = None, reading: Reading = DEFAULT) -> list[tuple[tuple[str, ...], np.ndarray]]:
    """For every order of deciding the axes, the continuous optimum (in the task's own
    axis order, so rows compare): the first axis backs up from the second, and so on."""
    task = task or paper_task()
    out = []
    for order in itertools.permutations(task.axes):
        optimum = dict(zip(order, closed_form(reordered(task, order), reading)))
        out.append((order, np.array([optimum[a] for a in task.axes])))
    return out


def without_backup(task: Task | None = None, reading: Reading = DEFAULT) -> np.ndarray:
    """The optimum if gamma alpha_h' is added outside the product with the belief, as
    Definition 6 writes it: it is then the same for every sample and drops out of the
    argmax, which is the optimum of gamma = 0."""
    return closed_form(with_gamma(task or paper_task(), 0.0), reading)


def compare_rows(rows: Sequence[ReadingRow], others: Sequence[ReadingRow]) -> tuple[float, bool]:
    """Two tables of the same readings under another option (e.g. per-axis sample sets):
    the largest change of any optimum coordinate (mm), and whether any row's rounded
    optimum, convergence or 1 mm grid changed."""
    largest = max(float(np.abs(a.optimum - b.optimum).max()) for a, b in zip(rows, others))
    changed = any(not (np.array_equal(a.half_up, b.half_up) and np.array_equal(a.converges_to, b.converges_to)
                       and np.array_equal(a.grid_1mm, b.grid_1mm)) for a, b in zip(rows, others))
    return largest, changed


@dataclass(frozen=True)
class PeakProfile:
    """One axis's objective near its peak at one density: on a fine grid and at whole mm."""

    label: str
    u: np.ndarray  # mm
    value: np.ndarray  # the objective on u, scaled so that its maximum on u is 1
    whole: np.ndarray  # the whole millimetres in view
    at_whole: np.ndarray  # the objective there, on the same scale
    best_whole: float  # the best of them


@dataclass(frozen=True)
class DensityCurve:
    """How one axis's continuous optimum moves with the sample density (what notebook
    04's density figure draws): the sweep, the dense limit, the rounding flip k + 0.5
    next to it, where the optimum crosses it (None if it never does), and the objective
    near its peak at 1 sample per mm and in the limit."""

    axis: str
    per_mm: float  # samples per mm that one sample gives on the first axis's interval
    densities: np.ndarray
    optimum: np.ndarray  # the axis's optimum at each density, mm
    limit: float
    flip: float
    shown: np.ndarray  # :data:`SHOWN_DENSITIES`
    shown_optimum: np.ndarray
    crossing: float | None
    profiles: tuple[PeakProfile, ...]


def density_curve(task: Task | None = None, reading: Reading = DEFAULT, axis: str = "y",
                  densities: np.ndarray | None = None) -> DensityCurve:
    """The numbers behind the density figure, in closed form (about 0.1 s)."""
    task = task or paper_task()
    i = task.axes.index(axis)
    rho = np.logspace(-1.5, 3.5, 80) if densities is None else np.asarray(densities, dtype=float)
    limit = float(closed_form(task, reading)[i])
    flip = float(np.floor(limit) + 0.5)
    try:
        crossing: float | None = crossing_density(task, axis, flip, reading)
    except InputError:  # the optimum never crosses the flip under this reading
        crossing = None
    u = np.linspace(limit - 3.5, limit + 3.5, 701)
    whole = np.arange(np.ceil(u[0]), np.floor(u[-1]) + 1)
    profiles = []
    for density, label in ((1.0, "1 sample per mm (the 1 mm grid)"), (None, "dense limit")):
        mixtures = axis_objectives(task, reading, density)[i]
        curve = np.max([m(u) for m in mixtures], axis=0)
        at_mm = np.max([m(whole) for m in mixtures], axis=0)
        profiles.append(PeakProfile(label, u, curve / curve.max(), whole, at_mm / curve.max(),
                                    float(whole[np.argmax(at_mm)])))
    shown = np.array(SHOWN_DENSITIES)
    return DensityCurve(axis, float(sample_density(task, 1, reading)[0]), rho,
                        np.array([closed_form(task, reading, r)[i] for r in rho]), limit, flip, shown,
                        np.array([closed_form(task, reading, r)[i] for r in shown]), crossing, tuple(profiles))


def moved_main(task: Task, axis: str, shift: float) -> Task:
    """``task`` with the main sensor's interval on ``axis`` moved by ``shift`` mm."""
    d = task.to_dict()
    d["main"][axis] = [v + shift for v in d["main"][axis]]
    return task_from_dict(d)


def mode_heights(task: Task, reading: Reading, axis: str) -> list[tuple[float, float]]:
    """Per mixture of ``axis``'s objective in the dense limit (one per observer under
    observations "max", else one), its mode (mm) and the objective's height there: two
    equal heights are a tie that any change of the inputs breaks one way or the other."""
    mixtures = axis_objectives(task, reading)[task.axes.index(axis)]
    return [(m.mode(), float(m(m.mode()))) for m in mixtures]


def main_sensor_sweep(task: Task, reading: Reading, source: str, shifts: Sequence[float]) -> np.ndarray:
    """The continuous optimum of every axis (rows: shifts; columns: axes, mm) as the main
    sensor's interval on ``source`` moves by each of ``shifts`` mm: how one axis's
    demonstrator reading reaches the others (through their backups)."""
    return np.array([closed_form(moved_main(task, source, s), reading) for s in shifts])


def jump_shift(task: Task, reading: Reading, source: str, target: str, lo: float, hi: float,
               jump_mm: float = 1.0) -> float:
    """The shift of ``source``'s main sensor (mm, between ``lo`` and ``hi``) at which
    ``target``'s optimum jumps by more than ``jump_mm``: where two of its modes swap
    places as the higher, bisected to 1e-6 mm."""
    i = task.axes.index(target)

    def where(s: float) -> float:
        return float(closed_form(moved_main(task, source, s), reading)[i])

    start = where(lo)
    if abs(where(hi) - start) <= jump_mm:
        raise InputError("shift", f"{target}'s optimum does not jump between {lo:g} and {hi:g} mm")
    while hi - lo > 1e-6:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if abs(where(mid) - start) <= jump_mm else (lo, mid)
    return (lo + hi) / 2
