"""Timing for the benchmarks: the fastest of several runs, the least disturbed by other
load on a shared machine."""

import time


def best_of(fn, repeat: int = 5) -> float:
    """The fastest of ``repeat`` runs of ``fn()``, in seconds."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)
