"""The corridor solved both ways, side by side: Porta et al.'s continuous Perseus with
Gaussian-mixture alphas, and the primer's discrete Perseus on a grid, over the same
belief set (each belief projected onto the grid for the discrete side), then both
policies, and a random one, in one simulator with the same seeds.

:func:`compare` is what ``apbi-lite corridor`` prints and notebook 08 shows;
:func:`components_study` and :func:`grid_study` repeat it as K and the grid grow.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..primer.model import value
from ..primer.point_based import StageRecord, perseus_run
from .discretise import GRID_POINTS, grid, grid_beliefs, grid_model, open_grid_model
from .mixtures import COMPRESSIONS, Mixture, inner_table, quadrature_inner
from .model import Corridor
from .perseus import ALPHA_COMPONENTS, DEFAULT_COMPRESSION, ContinuousSolution, solve
from .simulate import (
    RUNS,
    STEPS,
    ContinuousAgent,
    DiscreteAgent,
    Draws,
    Episodes,
    RandomAgent,
    draws,
    gather_beliefs,
    mean_interval,
    run,
)

#: The simulator's seed is the solve's seed plus this, so the runs are not the belief set's.
EVALUATION_SEED_OFFSET = 1000
#: Beliefs whose <b, alpha> table is checked against quadrature (the first of the set).
CHECKED_BELIEFS = 20
#: Quadrature step (corridor units): far below the narrowest belief component's sd.
QUADRATURE_STEP = 0.005


#: Both Perseus loops stop when no belief's value changes by this much in a stage.
TOLERANCE = 1e-3
#: ... or after this many stages.
MAX_STAGES = 400
#: Steps of the long runs whose discounted return is a policy's value (gamma^150 < 5e-4).
LONG_STEPS = 150


@dataclass(frozen=True)
class Settings:
    """How the corridor is solved and evaluated (the CLI's options). The runs are
    ``long_steps`` long; the ``steps``-step return is each run's first ``steps`` steps."""

    beliefs: int = 200
    components: int = ALPHA_COMPONENTS
    max_stages: int = MAX_STAGES
    tolerance: float = TOLERANCE
    compression: str = DEFAULT_COMPRESSION
    seed: int = 0
    grid_points: int = GRID_POINTS
    runs: int = RUNS
    steps: int = STEPS
    long_steps: int = LONG_STEPS

    def __post_init__(self) -> None:
        # two beliefs at least for a correlation and an interval, one stage for a solution
        for name, least in (("beliefs", 2), ("components", 1), ("max_stages", 1), ("seed", 0), ("grid_points", 2),
                            ("runs", 2), ("steps", 1), ("long_steps", self.steps)):
            number = getattr(self, name)
            if isinstance(number, bool) or not isinstance(number, (int, np.integer)) or number < least:
                raise InputError(name.replace("_", "-"), f"must be a whole number of at least {least}, got {number!r}")
        if isinstance(self.tolerance, bool) or not isinstance(self.tolerance, (int, float)) or not self.tolerance >= 0:
            raise InputError("tolerance", f"must be a number of at least 0 (0: every stage), got {self.tolerance!r}")
        if self.compression not in COMPRESSIONS:
            raise InputError("compression", f"must be one of {', '.join(COMPRESSIONS)}, got {self.compression!r}")


def inner_product_error(beliefs: Mixture, alphas: Mixture) -> float:
    """The largest relative gap between <b, alpha> in closed form and by the trapezoid
    rule, over every belief and alpha of the sets (pairs whose value is below 1e-6 of
    the table's largest are compared to that floor instead)."""
    spread = 10 * np.sqrt(beliefs.variances.max())
    s = np.arange(beliefs.means.min() - spread, beliefs.means.max() + spread + QUADRATURE_STEP, QUADRATURE_STEP)
    closed = inner_table(beliefs, alphas)
    quadrature = quadrature_inner(beliefs[:, None], alphas[None, :], s)
    floor = 1e-6 * np.abs(closed).max()
    return float(np.max(np.abs(closed - quadrature) / np.maximum(np.abs(closed), floor)))


@dataclass(frozen=True)
class Comparison:
    """Both solutions over one belief set, their values there, and the returns."""

    settings: Settings
    beliefs: Mixture
    continuous: ContinuousSolution
    grid: np.ndarray
    discrete_alphas: np.ndarray
    discrete_actions: np.ndarray
    discrete_record: StageRecord
    discrete_seconds: float
    values: np.ndarray
    discrete_values: np.ndarray
    value_start: float
    discrete_value_start: float
    returns: Episodes
    discrete_returns: Episodes
    random_returns: Episodes
    inner_product_max_error: float
    wall_s: float

    def to_dict(self) -> dict[str, Any]:
        """The figures ``apbi-lite corridor --json`` prints: the settings, each solver's
        stages, whether it converged, its value curve (the mean value over the beliefs
        before the first stage and after each) and its rejected backups per stage, the
        values, the ``steps``-step returns (``discount_at_steps`` is gamma^steps) and the
        ``long_steps``-step ones (``long_``), the random policy's."""
        s, c, d = self.settings, self.continuous.record, self.discrete_record
        mean, ci = self.returns.mean_interval(s.steps)
        d_mean, d_ci = self.discrete_returns.mean_interval(s.steps)
        r_mean, r_ci = self.random_returns.mean_interval(s.steps)
        l_mean, l_ci = self.returns.mean_interval()
        dl_mean, dl_ci = self.discrete_returns.mean_interval()
        v_mean, v_ci = mean_interval(self.values)
        dv_mean, dv_ci = mean_interval(self.discrete_values)
        return {
            "beliefs": s.beliefs, "components": s.components, "compression": s.compression,
            "max_stages": s.max_stages, "tolerance": s.tolerance, "seed": s.seed,
            "grid_points": s.grid_points, "runs": s.runs, "steps": s.steps, "long_steps": s.long_steps,
            "discount_at_steps": self.returns.gamma ** s.steps,
            "stages": c.stages, "discrete_stages": d.stages, "converged": c.converged,
            "discrete_converged": d.converged, "last_change": c.last_change, "discrete_last_change": d.last_change,
            "value_start": self.value_start, "discrete_value_start": self.discrete_value_start,
            "value_mean": v_mean, "value_ci": list(v_ci), "discrete_value_mean": dv_mean,
            "discrete_value_ci": list(dv_ci),
            "value_correlation": float(np.corrcoef(self.values, self.discrete_values)[0, 1]),
            "return_mean": mean, "return_ci": list(ci), "discrete_return_mean": d_mean,
            "discrete_return_ci": list(d_ci), "long_return_mean": l_mean, "long_return_ci": list(l_ci),
            "discrete_long_return_mean": dl_mean, "discrete_long_return_ci": list(dl_ci),
            "random_return_mean": r_mean, "random_return_ci": list(r_ci),
            "alphas": len(self.continuous.value_function), "discrete_alphas": len(self.discrete_alphas),
            "value_curve": c.mean_values.tolist(), "discrete_value_curve": d.mean_values.tolist(),
            "rejected": c.rejected.tolist(), "discrete_rejected": d.rejected.tolist(),
            "inner_product_max_error": self.inner_product_max_error,
            "solve_s": self.continuous.seconds, "discrete_solve_s": self.discrete_seconds, "wall_s": self.wall_s,
        }

    def report(self) -> str:
        """The comparison as a few lines of text (:func:`report`)."""
        return report(self.to_dict())


def report(d: dict[str, Any], seconds: bool = True) -> str:
    """A comparison's figures (:meth:`Comparison.to_dict`, or a recorded run) as a few lines
    of text (``seconds``: with the solve times, which say little of a run recorded elsewhere)."""

    def ci(key: str) -> str:
        lo, hi = d[f"{key}_ci"]
        return f"{d[f'{key}_mean']:7.3f} [{lo:.3f}, {hi:.3f}]"

    return "\n".join([
        f"corridor: {d['beliefs']} beliefs, Perseus to a change below {d['tolerance']:g} or {d['max_stages']} "
        f"stages, seed {d['seed']}; {d['runs']} runs (95% intervals)",
        " " * 34 + f"{'continuous (K = ' + str(d['components']) + ', ' + d['compression'] + ')':>40}"
        + f"{'discrete (' + str(d['grid_points']) + ' points)':>26}",
        f"{'stages (converged)':34}{str(d['stages']) + (' (yes)' if d['converged'] else ' (no)'):>40}"
        f"{str(d['discrete_stages']) + (' (yes)' if d['discrete_converged'] else ' (no)'):>26}",
        f"{'value at the start belief':34}{d['value_start']:40.3f}{d['discrete_value_start']:26.3f}",
        f"{'mean value over the beliefs':34}{ci('value'):>40}{ci('discrete_value'):>26}",
        f"{'mean return, ' + str(d['steps']) + ' steps':34}{ci('return'):>40}{ci('discrete_return'):>26}",
        f"{'mean return, ' + str(d['long_steps']) + ' steps':34}{ci('long_return'):>40}"
        f"{ci('discrete_long_return'):>26}",
        f"{'alpha-functions / -vectors':34}{d['alphas']:40d}{d['discrete_alphas']:26d}",
        *([f"{'solve time (s)':34}{d['solve_s']:40.1f}{d['discrete_solve_s']:26.1f}"] if seconds else []),
        f"gamma^{d['steps']} = {d['discount_at_steps']:.3f}; random policy's {d['steps']}-step mean return "
        f"{ci('random_return').strip()}; values correlate at "
        f"{d['value_correlation']:.3f} over the beliefs",
        f"<b, alpha> closed form against quadrature: largest relative gap {d['inner_product_max_error']:.1e}",
    ])


def compare(model: Corridor, settings: Settings = Settings(), progress: Callable[[str], None] | None = None,
            snapshots: tuple[int, ...] = ()) -> Comparison:
    """Gather the belief set, solve both ways, value both at the beliefs and run both
    policies and a random one on the same draws. ``progress`` gets a line now and then;
    the continuous solution keeps its alpha set after each stage of ``snapshots``."""
    start = time.perf_counter()
    say = progress or (lambda line: None)
    beliefs = gather_beliefs(model, settings.beliefs, settings.seed)
    every = max(1, settings.max_stages // 20)

    def continuous_stage(n: int, total: int, alphas: int) -> None:
        if n % every == 0:
            say(f"continuous Perseus: stage {n} (at most {total}), {alphas} alphas")

    def discrete_stage(n: int, total: int) -> None:
        if n % every == 0:
            say(f"discrete Perseus: stage {n} (at most {total})")

    continuous = solve(model, beliefs, settings.components, settings.max_stages, settings.seed, snapshots,
                       progress=continuous_stage, tolerance=settings.tolerance, compression=settings.compression)
    say(f"continuous Perseus: {continuous.record.stages} stages, converged: {continuous.record.converged}")
    s = grid(model, settings.grid_points)
    pomdp = grid_model(model, settings.grid_points)
    on_grid = grid_beliefs(beliefs, s)
    tic = time.perf_counter()
    alphas, actions, record = perseus_run(pomdp, on_grid, settings.max_stages, settings.tolerance, settings.seed,
                                          progress=discrete_stage)
    discrete_seconds = time.perf_counter() - tic
    say(f"discrete Perseus: {record.stages} stages, converged: {record.converged}; simulating the policies")
    randomness = draws(model, settings.runs, settings.long_steps, settings.seed + EVALUATION_SEED_OFFSET)
    vf = continuous.value_function
    return Comparison(
        settings, beliefs, continuous, s, alphas, actions, record, discrete_seconds,
        vf.values(beliefs), value(alphas, on_grid),
        float(vf.values(model.start[None])[0]), float(value(alphas, grid_beliefs(model.start, s))),
        run(model, ContinuousAgent(model, vf), randomness),
        run(model, DiscreteAgent(pomdp, s, alphas, actions, model.start), randomness),
        run(model, RandomAgent(len(model.actions), settings.seed + EVALUATION_SEED_OFFSET), randomness),
        inner_product_error(beliefs[:CHECKED_BELIEFS], vf.alphas), time.perf_counter() - start)


@dataclass(frozen=True)
class StudyRow:
    """One setting of a convergence study: the solver's values, its ``steps``-step
    returns and the stages it took (to the tolerance, or the most allowed) there."""

    setting: int
    value_start: float
    value_mean: float
    return_mean: float
    return_ci: tuple[float, float]
    stages: int
    seconds: float


def continuous_row(result: Comparison) -> StudyRow:
    """A comparison's continuous solution as a row of :func:`components_study` (same beliefs, same draws)."""
    d = result.to_dict()
    return StudyRow(result.settings.components, d["value_start"], d["value_mean"], d["return_mean"],
                    (d["return_ci"][0], d["return_ci"][1]), d["stages"], d["solve_s"])


def _study(model: Corridor, settings: Settings, values: list[int], label: str,
           solve_one: Callable[[int, Mixture, Draws], StudyRow],
           progress: Callable[[str], None] | None) -> list[StudyRow]:
    """One row per value of a setting, every row on the same beliefs and the same draws
    as :func:`compare` at ``settings``."""
    beliefs = gather_beliefs(model, settings.beliefs, settings.seed)
    randomness = draws(model, settings.runs, settings.long_steps, settings.seed + EVALUATION_SEED_OFFSET)
    rows = []
    for v in values:
        if progress:
            progress(f"{label} {v}")
        rows.append(solve_one(v, beliefs, randomness))
    return rows


def components_study(model: Corridor, components: list[int], settings: Settings = Settings(),
                     progress: Callable[[str], None] | None = None) -> list[StudyRow]:
    """The continuous solver with each K of ``components`` (the rest as ``settings``)."""
    def one(k: int, beliefs: Mixture, randomness: Draws) -> StudyRow:
        solution = solve(model, beliefs, k, settings.max_stages, settings.seed, tolerance=settings.tolerance,
                         compression=settings.compression)
        vf = solution.value_function
        mean, ci = run(model, ContinuousAgent(model, vf), randomness).mean_interval(settings.steps)
        return StudyRow(k, float(vf.values(model.start[None])[0]), float(vf.values(beliefs).mean()), mean, ci,
                        solution.record.stages, solution.seconds)

    return _study(model, settings, components, "continuous Perseus with K =", one, progress)


def grid_study(model: Corridor, sizes: list[int], settings: Settings = Settings(),
               progress: Callable[[str], None] | None = None) -> list[StudyRow]:
    """The discrete solver on each grid of ``sizes`` points (the rest as ``settings``)."""
    def one(n: int, beliefs: Mixture, randomness: Draws) -> StudyRow:
        s, pomdp = grid(model, n), grid_model(model, n)
        on_grid = grid_beliefs(beliefs, s)
        tic = time.perf_counter()
        alphas, actions, record = perseus_run(pomdp, on_grid, settings.max_stages, settings.tolerance, settings.seed)
        seconds = time.perf_counter() - tic
        episodes = run(model, DiscreteAgent(pomdp, s, alphas, actions, model.start), randomness)
        mean, ci = episodes.mean_interval(settings.steps)
        start = float(value(alphas, grid_beliefs(model.start, s)))
        return StudyRow(n, start, float(value(alphas, on_grid).mean()), mean, ci, record.stages, seconds)

    return _study(model, settings, sizes, "discrete Perseus, grid points:", one, progress)


def study_table(rows: list[StudyRow], setting: str, seconds: bool = True) -> str:
    """A convergence study as a text table, one row per setting (``seconds``: with the solve times)."""
    lines = [f"{setting:>8}  {'V(start)':>9}  {'mean V over beliefs':>19}  {'mean return [95% interval]':>28}"
             f"  {'stages':>6}" + (f"  {'solve (s)':>9}" if seconds else "")]
    for r in rows:
        lines.append(f"{r.setting:>8}  {r.value_start:9.3f}  {r.value_mean:19.3f}  "
                     f"{f'{r.return_mean:.3f} [{r.return_ci[0]:.3f}, {r.return_ci[1]:.3f}]':>28}  {r.stages:6d}"
                     + (f"  {r.seconds:9.1f}" if seconds else ""))
    return "\n".join(lines)


def open_grid_values(model: Corridor, margin: float, leak: bool,
                     settings: Settings = Settings()) -> tuple[float, float]:
    """Discrete Perseus on :func:`~apbi_lite.corridor.discretise.open_grid_model` (the grid's
    spacing as ``settings``'s, over the widened span) over ``settings``'s belief set: the
    value at the start belief and the mean value over the beliefs."""
    lo, hi = model.bounds
    spacing = (hi - lo) / (settings.grid_points - 1)
    s, pomdp = open_grid_model(model, margin, int(round((hi - lo + 2 * margin) / spacing)) + 1, leak)

    def on_grid(b: Mixture) -> np.ndarray:
        p = grid_beliefs(b, s)
        return np.concatenate([p, np.zeros((*p.shape[:-1], 1))], axis=-1)

    beliefs = gather_beliefs(model, settings.beliefs, settings.seed)
    alphas, _, _ = perseus_run(pomdp, on_grid(beliefs), settings.max_stages, settings.tolerance, settings.seed)
    return float(value(alphas, on_grid(model.start))), float(value(alphas, on_grid(beliefs)).mean())
