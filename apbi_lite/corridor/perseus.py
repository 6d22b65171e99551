"""Perseus over a belief set with Gaussian-mixture alpha-functions (Porta et al. 2006).

The same randomized stage and outer loop as the discrete solver's
(:func:`apbi_lite.primer.point_based.perseus_stage`, :func:`~apbi_lite.primer.point_based.perseus_loop`),
with :func:`apbi_lite.corridor.backup.point_backup` as the backup. It starts from one
very broad negative Gaussian below min r / (1 - gamma) over the corridor. Unlike the
discrete solver's, the backups are compressed, so neither classic guarantee carries
over: a compressed alpha is not a lower bound on what its policy earns, and a backup
may lower the value at its own belief. The value at every belief of the set never
decreases only because a stage keeps the old alpha where a backup would lower it
(the keep rule), which is also why a lossy compression stalls: its backups are rejected.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .. import gaussian
from ..errors import InputError
from ..primer.point_based import StageRecord, perseus_loop, perseus_stage
from .backup import AlphaSet, point_backup, project
from .mixtures import COMPRESSIONS, Mixture, inner, mixture, padded
from .model import Corridor

#: The initial alpha's Gaussian: centred on the corridor, this variance (sd 100 units),
#: so it is nearly flat over the states.
INITIAL_VARIANCE = 1e4
#: Components of the alpha-functions by default.
ALPHA_COMPONENTS = 20
#: How the backups are compressed by default (:data:`~apbi_lite.corridor.mixtures.COMPRESSIONS`).
DEFAULT_COMPRESSION = "goldberger-roweis"


@dataclass(frozen=True)
class ContinuousSolution:
    """The alpha set after each requested stage (``snapshots``), the last one, the loop's
    record (mean value over the beliefs before and after each stage, rejected backups,
    whether it converged), the compression and the wall time of the solve."""

    value_function: AlphaSet
    components: int
    record: StageRecord
    seconds: float
    compression: str = DEFAULT_COMPRESSION
    snapshots: dict[int, AlphaSet] = field(default_factory=dict)

    @property
    def mean_values(self) -> np.ndarray:
        """The mean value over the beliefs before the first stage and after each."""
        return self.record.mean_values


def initial_alpha(model: Corridor) -> Mixture:
    """w N(s; centre, INITIAL_VARIANCE) with w chosen so that it is at most
    min r / (1 - gamma) at every state of the corridor (its least negative points are the ends)."""
    lo, hi = model.bounds
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    floor = model.min_reward() / (1 - model.gamma)
    peak = float(gaussian.pdf(half, 0.0, np.sqrt(INITIAL_VARIANCE)))
    return mixture([min(floor, 0.0) / peak], [centre], [INITIAL_VARIANCE])


def _stage(model: Corridor, old: AlphaSet, beliefs: Mixture, values: np.ndarray, components: int,
           compression: str, rng: np.random.Generator) -> tuple[AlphaSet, np.ndarray, int]:
    """One :func:`perseus_stage` with Gaussian-mixture alphas (projections built once)."""
    projections = project(model, old.alphas)

    def backup(n: int) -> tuple[tuple[Mixture, int], np.ndarray]:
        alpha, action = point_backup(model, projections, beliefs[n], components, compression)
        return (alpha, action), inner(beliefs, alpha[None])

    def keep(n: int) -> tuple[tuple[Mixture, int], np.ndarray]:
        j = old.best(beliefs[n])
        return (old.alphas[j], int(old.actions[j])), inner(beliefs, old.alphas[j][None])

    chosen, values, rejected = perseus_stage(values, backup, keep, rng)
    return (AlphaSet(padded([c[0] for c in chosen], components), np.array([c[1] for c in chosen])), values,
            rejected)


def solve(model: Corridor, beliefs: Mixture, components: int = ALPHA_COMPONENTS, iterations: int = 60,
          seed: int = 0, snapshots: tuple[int, ...] = (),
          progress: Callable[[int, int, int], None] | None = None, tolerance: float | None = None,
          compression: str = DEFAULT_COMPRESSION) -> ContinuousSolution:
    """Perseus over ``beliefs`` (a set (N, Kb)), alphas of at most ``components``
    components compressed by ``compression``, until the largest change of value at a
    belief in a stage is below ``tolerance`` (None: never early) or for ``iterations``
    stages; ``progress(stage, stages, alphas)`` after each stage."""
    if compression not in COMPRESSIONS:
        raise InputError("compression", f"must be one of {', '.join(COMPRESSIONS)}, got {compression!r}")
    start = time.perf_counter()
    rng = np.random.default_rng(seed)
    first = AlphaSet(padded([initial_alpha(model)], components), np.zeros(1, dtype=int))
    kept: dict[int, AlphaSet] = {}

    def stage(current: AlphaSet, values: np.ndarray) -> tuple[AlphaSet, np.ndarray, int]:
        return _stage(model, current, beliefs, values, components, compression, rng)

    def after(n: int, current: AlphaSet) -> None:
        if n in snapshots:
            kept[n] = current
        if progress:
            progress(n, iterations, len(current))

    current, record = perseus_loop(stage, first, first.values(beliefs), iterations, tolerance, after)
    return ContinuousSolution(current, components, record, time.perf_counter() - start, compression, kept)
