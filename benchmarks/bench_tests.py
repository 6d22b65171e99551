"""The test suite's own time, phase by phase: ``python -m benchmarks tests``.

Runs ``make test``'s pytest from cold (the book's cache of executed notebooks cleared, so
every notebook executes, as on a fresh clone), each test process noting when each test ran
(tests/conftest.py, ``APBI_LITE_TEST_TIMES``). Then prints, per phase, the tests, their
summed time (setup included) and the wall time during which one of them was running, beside
the previous run's figures (``build/test-phases.json``), so that a slowdown shows when it
lands. It reports, it does not assert: the machine is shared and the times are noisy.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RECORD = ROOT / "build" / "test-phases.json"
#: The phases, in the order they are printed: a test is in the first whose rule takes it.
PHASES = {
    "book: build, pages, explorers": lambda t: t["test"].startswith(("tests/test_book.py", "tests/test_book_expl")),
    "nbval (the book's runs)": lambda t: t["test"].startswith("notebooks/"),
    "live kernel and student copies": lambda t: t["test"].startswith("tests/test_lab.py"),
    "slow references": lambda t: "slow" in t["tiers"],
    "physics": lambda t: "physics" in t["tiers"],
    "other browser tests": lambda t: "browser" in t["tiers"],
    "other notebook runs (the cache's)": lambda t: "notebook" in t["tiers"],
    "quick (make quick)": lambda t: True,
}


def phase_of(test: dict) -> str:
    return next(name for name, takes in PHASES.items() if takes(test))


def covered(intervals: list[tuple[float, float]]) -> float:
    """The length of the union of the intervals: wall time during which one was running."""
    total, end = 0.0, float("-inf")
    for a, b in sorted(intervals):
        if b > end:
            total += b - max(a, end)
            end = b
    return total


def summarise(tests: list[dict]) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    for name in PHASES:
        mine = [t for t in tests if phase_of(t) == name]
        out[name] = {"tests": len(mine), "summed_s": sum(t["end"] - t["start"] for t in mine),
                     "wall_s": covered([(t["start"], t["end"]) for t in mine])}
    return out


def run_suite(times: Path) -> tuple[float, int]:
    """``make test``'s pytest from cold; its wall time (s) and exit status."""
    for stale in (ROOT / "build" / ".jupyter-cache", ROOT / "build" / "book"):
        shutil.rmtree(stale, ignore_errors=True)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "pytest", "tests", "notebooks", "-q", "-p", "no:cacheprovider"],
                          cwd=ROOT, env={**os.environ, "APBI_LITE_TEST_TIMES": str(times)},
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start, done.returncode


def table(now: dict, before: dict | None) -> str:
    lines = [f"{'phase':36} {'tests':>6} {'summed (s)':>11} {'wall (s)':>9}" + (f" {'before':>17}" if before else "")]
    for name, row in now["phases"].items():
        line = f"{name:36} {row['tests']:6d} {row['summed_s']:11.1f} {row['wall_s']:9.1f}"
        old = (before or {}).get("phases", {}).get(name)
        if old:
            line += f" {old['summed_s']:8.1f} {old['wall_s']:8.1f}"
        lines.append(line)
    lines.append(f"{'the whole run':36} {sum(r['tests'] for r in now['phases'].values()):6d} {'':11} "
                 f"{now['wall_s']:9.1f}" + (f" {'':8} {before['wall_s']:8.1f}" if before else ""))
    return "\n".join(lines)


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        print("running the test suite from cold (a few minutes) ...", flush=True)
        wall, status = run_suite(Path(folder))
        tests = [json.loads(line) for f in Path(folder).glob("*.jsonl") for line in f.read_text().splitlines()]
    now = {"wall_s": wall, "exit_status": status, "phases": summarise(tests)}
    before = json.loads(RECORD.read_text()) if RECORD.exists() else None
    print(f"workers: {len({t['worker'] for t in tests})}; pytest exited with {status}")
    print(table(now, before))
    RECORD.parent.mkdir(parents=True, exist_ok=True)
    RECORD.write_text(json.dumps(now, indent=1) + "\n")
