"""Every benchmark module still imports against the package (they run only by hand,
``make bench``, so nothing else would notice a renamed function)."""

import importlib
import pkgutil
from pathlib import Path

import pytest

BENCHMARKS = sorted(m.name for m in pkgutil.iter_modules([str(Path(__file__).resolve().parents[1] / "benchmarks")])
                    if m.name.startswith("bench_"))


def test_there_are_benchmarks():
    assert {"bench_core", "bench_adaptive", "bench_discrete", "bench_robot"} <= set(BENCHMARKS)


@pytest.mark.parametrize("name", BENCHMARKS)
def test_benchmark_imports_and_has_a_main(name):
    module = importlib.import_module(f"benchmarks.{name}")
    assert callable(module.main)
