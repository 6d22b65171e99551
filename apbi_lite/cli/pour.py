"""The ``apbi-lite pour`` subcommand: solve the task, carry the policy out with the arm,
report where the water lands, and write the animation as one static HTML page.

``add_parser`` builds the subcommand without importing torch or meshcat; ``run`` does
the work. The main CLI (``apbi_lite.cli``) calls both and turns an ``InputError`` into
one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from apbi_lite.errors import InputError
from apbi_lite.files import write_atomic
from apbi_lite.robot.physics import simulate_pour
from apbi_lite.robot.scene import pour_page
from apbi_lite.robot.trajectory import plan_pour
from apbi_lite.sampling import sample_bounds
from apbi_lite.solver import METHODS, solve
from apbi_lite.task import Task, load_task, paper_task

DEFAULT_OUT = "pour.html"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``pour [TASK.json] [--samples N] [--seed S] [--method M] [--out FILE.html] [--physics] [--json]``."""
    p = subparsers.add_parser(
        "pour", help="carry the policy out with the arm: where the water lands, and the animation",
        description="Solve the task, plan the Barrett WAM's pour to the policy's lip position (IK per waypoint, "
                    "timed within the joint limits, checked for clearance), report the share of the poured water "
                    "that lands in the target glass, and write the animated 3-D scene as one self-contained HTML "
                    "page. With --physics, MuJoCo pours spheres along the same glass motion as a second opinion.")
    p.add_argument("task", nargs="?", metavar="TASK.json", help="task file (default: the paper's Table 1)")
    p.add_argument("--samples", type=int, default=300, help="number of uniform samples (default 300)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--method", choices=METHODS, default="uniform", help="default: uniform")
    p.add_argument("--out", metavar="FILE.html", default=DEFAULT_OUT,
                   help=f"the animation page (default {DEFAULT_OUT})")
    p.add_argument("--physics", action="store_true",
                   help="also run the pour in MuJoCo with spheres as water and report the share in the target")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)
    return p


def check_within_sampling(task: Task) -> None:
    """Refuse a task with a sensor interval past the sampling boundary (Definition 1):
    no sample lies there, so the policy, and the pour, would stop at the boundary
    silently. InputError naming the first such sensor and axis."""
    sensors = [("main", task.main)] + [(f"observers[{i}]", o) for i, o in enumerate(task.observers)]
    for name, sensor in sensors:
        for axis, (low, high) in zip(task.axes, sample_bounds(task)):
            lo, hi = sensor[axis]
            if lo < low or hi > high:
                raise InputError(f"{name}.{axis}", f"[{lo:g}, {hi:g}] mm reaches past the sampling boundary "
                                 f"[{low:g}, {high:g}] mm (Definition 1): no sample lies there, so the pour "
                                 "would be planned at the boundary")


def pour_report(task_path: str | None, samples: int, seed: int, method: str, out: str | Path,
                physics: bool = False) -> dict:
    """Solve, plan, optionally simulate, write the page atomically (only once everything
    succeeded) and return the figures ``pour --json`` prints."""
    task = load_task(task_path) if task_path else paper_task()
    if set(task.axes) != {"x", "y", "z"}:
        raise InputError("task", "the pour needs the axes x, y, z (the lip position); "
                                 f"this task has {', '.join(task.axes)}")
    check_within_sampling(task)
    solution = solve(task, n_samples=samples, seed=seed, method=method)
    trajectory = plan_pour(solution.policy)
    simulated = simulate_pour(trajectory).to_dict() if physics else None
    page = pour_page(trajectory, task).encode()
    try:
        written = write_atomic(out, page)
    except OSError as exc:
        raise InputError("--out", f"cannot write {out}: {exc.strerror or exc}") from None
    return {
        **trajectory.summary(),
        "method": method,
        "samples": solution.n_samples,
        "seed": solution.seed,
        "html_bytes": len(page),
        "out": str(written),
        **({"physics": simulated} if simulated is not None else {}),
    }


def run(args: argparse.Namespace) -> int:
    """Do ``pour`` for parsed ``args``; print a JSON object or a short human summary."""
    report = pour_report(args.task, args.samples, args.seed, args.method, args.out, args.physics)
    if args.json:
        print(json.dumps(report))
        return 0
    policy = report["policy"]
    dx, dy = report["landing_offset_mm"]
    share = report["landed_share"]
    verdict = "lands in the glass" if report["lands_in_glass"] else "misses the glass"
    print(f"policy (lip, policy frame): x {policy['x']:.1f}  y {policy['y']:.1f}  z {policy['z']:.1f} mm")
    print(f"trajectory: {report['waypoints']} waypoints over {report['duration_s']:.1f} s; "
          f"worst error {report['max_position_error_mm']:.2f} mm / {report['max_rotation_error_deg']:.2f} deg; "
          f"largest joint step {report['max_joint_step_deg']:.2f} deg; "
          f"{'within' if report['within_limits'] else 'OUTSIDE'} joint limits")
    print(f"timing: {report['duration_s']:.1f} s, at most {report['max_speed_share']:.0%} of the velocity and "
          f"{report['max_acceleration_share']:.0%} of the acceleration limits; clearance at least "
          f"{report['min_clearance_mm']:.1f} mm ({' to the '.join(report['min_clearance_between'])})")
    print(f"water: {report['poured_ml']:.0f} ml poured, {share:.1%} of it lands inside (mean landing "
          f"({dx:+.1f}, {dy:+.1f}) mm from the target glass's axis): {verdict}")
    if "physics" in report:
        sim = report["physics"]
        print(f"physics (MuJoCo): {sim['in_target']} of {sim['particles']} spheres end in the target glass "
              f"({sim['share']:.1%}; {sim['poured_share']:.1%} of the {sim['particles'] - sim['in_source']} "
              f"that left the source glass); {sim['simulated_s']:.1f} s simulated in {sim['wall_s']:.1f} s")
    print(f"animation: {report['out']} ({report['html_bytes'] / 1e6:.2f} MB)")
    return 0
