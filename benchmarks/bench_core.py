"""The core's speed: vectorised APBI against the literal transcription, the study over
1,000 seeds, the closed form against a fine grid, and what ``import apbi_lite`` costs.

Targets: vectorised >= 100x faster than literal at n = 300;
the study over 1,000 seeds x Table 2's nine counts under 1 s; ``import apbi_lite``
loads neither torch nor meshcat.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np

from apbi_lite import TABLE2_SAMPLES, paper_task, study
from apbi_lite.algorithm import apbi
from apbi_lite.exact import closed_form, dense_grid
from apbi_lite.literal import apbi_literal
from apbi_lite.sampling import uniform_samples
from benchmarks.timing import best_of


def main() -> None:
    task = paper_task()
    print("vectorised against literal (Algorithms 1-4), one solve on the same samples:")
    print(f"{'n':>5} {'literal (ms)':>13} {'vectorised (ms)':>16} {'ratio':>8}")
    for n in (20, 54, 100, 150, 300):
        samples = uniform_samples(task, n, 0)
        literal = best_of(lambda samples=samples: apbi_literal(task, samples), repeat=1 if n > 100 else 3)
        fast = best_of(lambda samples=samples: apbi(task, samples), repeat=50)
        print(f"{n:>5} {literal * 1e3:>13.1f} {fast * 1e3:>16.3f} {literal / fast:>7.0f}x")

    seconds = best_of(lambda: study(task, TABLE2_SAMPLES, 1000), repeat=3)
    print(f"\nstudy, 1,000 seeds x {len(TABLE2_SAMPLES)} sample counts: {seconds:.3f} s (target < 1 s)")

    cf_time = best_of(lambda: closed_form(task), repeat=20)
    grid_time = best_of(lambda: dense_grid(task, 0.001), repeat=3)
    gap = np.abs(closed_form(task) - dense_grid(task, 0.001)[1].policy).max()
    print(f"\nclosed form: {cf_time * 1e3:.2f} ms; 0.001 mm grid: {grid_time * 1e3:.0f} ms "
          f"({grid_time / cf_time:.0f}x slower); largest disagreement {gap:.4f} mm (target <= 0.01)")

    code = ("import sys, time; t = time.perf_counter(); import apbi_lite, apbi_lite.cli; "
            "print(time.perf_counter() - t, [m for m in ('torch', 'meshcat') if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split(maxsplit=1)
    print(f"\nimport apbi_lite: {float(out[0]) * 1e3:.0f} ms; heavy modules loaded: {out[1].strip()} (target [])")


if __name__ == "__main__":
    main()
