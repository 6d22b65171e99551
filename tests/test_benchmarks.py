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


def test_the_suite_benchmark_counts_wall_time_once_where_tests_overlap():
    from benchmarks.bench_tests import covered, phase_of

    assert covered([(0.0, 2.0), (1.0, 3.0), (5.0, 6.0)]) == 4.0 and covered([]) == 0.0
    assert phase_of({"test": "notebooks/01_pomdp_primer.ipynb::Cell 3", "tiers": ["notebook"]}).startswith("nbval")
    assert phase_of({"test": "tests/test_x.py::test_y", "tiers": ["slow", "physics"]}) == "slow references"
    assert phase_of({"test": "tests/test_x.py::test_y", "tiers": ["quick"]}).startswith("quick")
