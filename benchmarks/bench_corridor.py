"""The corridor solved both ways, side by side: continuous Perseus with Gaussian-mixture
alphas (K = 9, 20) against discrete Perseus on grids of 200, 400 and 800 points, over one
belief set; then <b, alpha> for a belief set against an alpha set, in closed form and by
the trapezoid rule on a grid fine enough to agree to 1e-3."""

from __future__ import annotations

import time

import numpy as np

from apbi_lite.corridor.discretise import grid, grid_beliefs, grid_model
from apbi_lite.corridor.mixtures import inner_table, quadrature_inner
from apbi_lite.corridor.model import corridor
from apbi_lite.corridor.perseus import solve
from apbi_lite.corridor.simulate import gather_beliefs
from apbi_lite.primer.model import value
from apbi_lite.primer.point_based import perseus
from benchmarks.timing import best_of

BELIEFS, STAGES = 100, 40


def main() -> None:
    model = corridor()
    beliefs = gather_beliefs(model, BELIEFS, seed=0)
    print(f"corridor, {BELIEFS} beliefs, {STAGES} Perseus stages (one run each; times in s)")
    print(f"{'solver':28} {'time':>7} {'alphas':>7} {'mean V':>8}")
    for k in (9, 20):
        solution = solve(model, beliefs, k, STAGES)
        vf = solution.value_function
        print(f"{'continuous, K = ' + str(k):28} {solution.seconds:7.1f} {len(vf):7d} {vf.values(beliefs).mean():8.3f}")
    for n in (200, 400, 800):
        pomdp, on_grid = grid_model(model, n), grid_beliefs(beliefs, grid(model, n))
        tic = time.perf_counter()
        alphas, _ = perseus(pomdp, on_grid, STAGES)
        seconds = time.perf_counter() - tic
        mean = value(alphas, on_grid).mean()
        print(f"{'discrete, ' + str(n) + ' points':28} {seconds:7.1f} {len(alphas):7d} {mean:8.3f}")

    vf = solve(model, beliefs, 20, 10).value_function
    s = np.linspace(-60, 60, 12001)
    closed = best_of(lambda: inner_table(beliefs, vf.alphas), repeat=3)
    tic = time.perf_counter()
    quadrature = quadrature_inner(beliefs[:, None], vf.alphas[None, :], s)  # one run: it is the slow one
    numeric = time.perf_counter() - tic
    gap = np.abs(inner_table(beliefs, vf.alphas) - quadrature).max()
    print(f"<b, alpha> for {BELIEFS} beliefs x {len(vf)} alphas: closed form {1e3 * closed:.2f} ms, "
          f"trapezoid on {len(s)} points {1e3 * numeric:.0f} ms ({numeric / closed:.0f} x); largest gap {gap:.1e}")
