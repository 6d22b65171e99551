"""The pour's checks, side by side in one run: collision checking of the whole timed
trajectory (FCL), the time parameterisation of every phase (toppra), the MuJoCo pour
(wall time per simulated second, for two sphere counts), and the whole
``apbi-lite pour --physics`` command."""

from __future__ import annotations

import contextlib
import io
import time
from collections.abc import Callable
from typing import TypeVar

from apbi_lite.robot import plan_pour
from apbi_lite.robot.collision import clearance
from apbi_lite.robot.physics import PARTICLES, simulate_pour
from apbi_lite.robot.trajectory import time_waypoints

POLICY = {"x": 37.0, "y": 43.0, "z": 40.0}
T = TypeVar("T")


def _wall(function: Callable[[], T]) -> tuple[T, float]:
    start = time.perf_counter()
    result = function()
    return result, time.perf_counter() - start


def main() -> None:
    pour, plan_s = _wall(lambda: plan_pour(POLICY))
    timed = pour.timed
    found, collision_s = _wall(lambda: clearance(pour.link_world, timed.held, timed.lifted, pour.layout.obstacles()))
    _, timing_s = _wall(lambda: time_waypoints(pour.waypoints, pour.q, pour.layout))
    print(f"plan_pour (IK, null space, timing, clearance, water): {plan_s:.2f} s wall")
    print(f"  collision check, {len(timed.times)} samples x {len(pour.link_world)} links (FCL): {collision_s:.2f} s; "
          f"min clearance {found.min_mm:.1f} mm")
    print(f"  time parameterisation, {len(timed.phase_timings)} phases (toppra): {timing_s:.2f} s")
    print(f"  ratio collision / timing: {collision_s / timing_s:.1f}x")
    runs = []
    for particles in (PARTICLES // 2, PARTICLES):
        sim = simulate_pour(pour, particles=particles)
        runs.append(sim)
        print(f"MuJoCo pour, {particles} spheres: {sim.simulated_s:.1f} s simulated in {sim.wall_s:.1f} s wall "
              f"({sim.wall_s / sim.simulated_s:.2f} s per simulated s); {sim.in_target} in the target")
    print(f"  ratio {PARTICLES} / {PARTICLES // 2} spheres: {runs[1].wall_s / runs[0].wall_s:.1f}x wall")
    from apbi_lite import cli

    with contextlib.redirect_stdout(io.StringIO()):
        _, command_s = _wall(lambda: cli.main(["pour", "--physics", "--json", "--out", "/tmp/bench_pour.html"]))
    print(f"apbi-lite pour --physics --json (in process, imports warm): {command_s:.1f} s wall")
