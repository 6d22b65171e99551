"""Where the samples come from: the sampling boundary and uniform sampling (Definitions 1-2).

APBI replaces each horizon's continuous state by a set of samples: "The set of samples
U_n will act as the substitute of continuous states" (section 4.2). Draws are seeded
(``numpy.random.default_rng(seed)``) and nested: the first n samples of a seed are the
same whatever the total drawn, so adding samples never removes one (the convergence
study of Table 2 relies on this).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from functools import lru_cache
from typing import Any

import numpy as np

from .errors import InputError
from .readings import DEFAULT, Reading
from .task import Task

#: Seeds per block in studies over many seeds: bounds memory (block x samples x
#: observers doubles per array). A seed's results do not depend on the block it runs in.
SEED_BLOCK = 2000


def sampling_boundary(task: Task) -> tuple[float, float]:
    """Definition 1: the boundary {0, h_min}, h_min = min over horizons of (s_max - s_min).

    For ranges that all start at 0 (Table 1) this is [0, h_min]. For ranges that start
    elsewhere the paper's {0, h_min} may leave some range, so we take the range that
    all horizons share, [max s_min, min s_max], which is [0, h_min] when all start at 0.
    """
    ranges = task.range_array()
    lo, hi = float(ranges[:, 0].max()), float(ranges[:, 1].min())
    if lo >= hi:
        raise InputError("range", "the axes' ranges share no interval, so one sample set cannot serve every "
                         "horizon (Definition 1); use the per-axis sample sets reading")
    return lo, hi


def sample_bounds(task: Task, reading: Reading = DEFAULT) -> np.ndarray:
    """The (axes, 2) interval each axis's samples are drawn from under ``reading``."""
    if reading.sample_sets == "shared":
        return np.tile(sampling_boundary(task), (len(task.axes), 1))
    return task.range_array()


def uniform_samples(task: Task, n: int, seeds: Iterable[int] | int, reading: Reading = DEFAULT) -> list[np.ndarray]:
    """Definition 2 for every axis: a list with one (seeds, n) array per axis.

    ``seeds`` is one seed (the arrays are then (n,)) or several. Under the shared
    reading every axis gets the same array; under ``rounding="1mm"`` samples are
    rounded half up to whole millimetres inside the boundary.
    """
    n = check_sample_count(n)
    single = np.isscalar(seeds)
    seed_values = [check_seed(seeds)] if single else seed_list(seeds)
    bounds = sample_bounds(task, reading)
    sets = 1 if reading.sample_sets == "shared" else len(task.axes)
    lo, hi = bounds[:sets, 0], bounds[:sets, 1]
    draws = np.stack([rng.uniform(lo, hi, size=(n, sets)) for rng in seeded(seed_values)])
    draws = np.moveaxis(draws, -1, 0)  # (sets, seeds, n): sample k of a seed is the same for any n > k
    if reading.rounding == "1mm":
        draws = round_to_mm(draws, bounds[:sets])
    per_axis = [draws[0 if sets == 1 else a] for a in range(len(task.axes))]
    return [d[0] for d in per_axis] if single else per_axis


def round_to_mm(u: np.ndarray, bounds: np.ndarray) -> np.ndarray:
    """Round half up to whole millimetres, kept inside each row's [lo, hi] of ``bounds``."""
    lo, hi = np.ceil(bounds[:, 0]), np.floor(bounds[:, 1])
    if np.any(lo > hi):
        raise InputError("reading.rounding", "a sampling interval holds no whole millimetre; use rounding='none'")
    shape = (-1,) + (1,) * (u.ndim - 1)
    return np.clip(np.floor(u + 0.5), lo.reshape(shape), hi.reshape(shape))


def check_sample_count(n, field: str = "samples") -> int:
    """A count of samples (or of evaluations: ``field``) is a whole number of at least 1."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise InputError(field, f"must be a whole number, got {n!r}")
    if n < 1:
        raise InputError(field, f"must be at least 1, got {n}")
    return int(n)


def check_counts(counts: Iterable[int], field: str = "samples") -> list[int]:
    """Sample counts (or budgets: ``field``) as a study takes them: sorted, without
    repeats, each checked by :func:`check_sample_count`, at least one."""
    out = sorted({check_sample_count(n, field) for n in counts})
    if not out:
        raise InputError(field, "needs at least one count")
    return out


@lru_cache(maxsize=8192)
def _starting_state(seed: int) -> Any:  # numpy's PCG64 state, a dict
    """The state ``numpy.random.default_rng(seed)`` starts in (its PCG64 bit generator's)."""
    return np.random.PCG64(seed).state


def seeded(seeds: Iterable[int]) -> Iterator[np.random.Generator]:
    """For each seed s, a generator giving exactly the stream of ``numpy.random.default_rng(s)``:
    one generator, put back into each seed's starting state (kept per seed) rather than
    seeded anew, which cost more than the draws of a study that runs a thousand seeds at
    each of dozens of counts. Draw from each before taking the next: it is the same object."""
    bits = np.random.PCG64(0)
    rng = np.random.Generator(bits)
    for s in seeds:
        bits.state = _starting_state(int(s))
        yield rng


def check_seed(seed) -> int:
    """A seed is a whole number >= 0 (what ``numpy.random.default_rng`` takes)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError("seed", f"must be a whole number >= 0, got {seed!r}")
    return int(seed)


def seed_list(seeds: int | Iterable[int]) -> np.ndarray:
    """Seeds as a study takes them: a count K for 0..K-1, or the seeds themselves."""
    if isinstance(seeds, bool):
        raise InputError("seeds", f"must be a count or a list of seeds, got {seeds!r}")
    if isinstance(seeds, (int, np.integer)):
        if seeds < 1:
            raise InputError("seeds", f"must be at least 1, got {seeds}")
        return np.arange(int(seeds))
    out = np.array([check_seed(s) for s in seeds], dtype=np.int64)
    if out.size == 0:
        raise InputError("seeds", "needs at least one seed")
    return out
