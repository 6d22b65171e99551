"""The arm, side by side in one run: batched IK with pytorch-kinematics on 200 random
reachable flange poses, the same 200 with ikpy (the peer a user might pick instead;
optional, ``pip install ikpy``), and the whole pour trajectory.

Targets are the flange poses of 200 uniform draws inside the joint limits (seeded), so
every one is reachable; both solvers are scored by the same FK and the same 1 mm /
1 degree test, inside the joint limits.
"""

from __future__ import annotations

import io
import statistics
import time
import xml.etree.ElementTree as ET

import numpy as np

from apbi_lite.robot import JOINT_LIMITS, forward_kinematics, inverse_kinematics, plan_pour, pose_errors
from apbi_lite.robot.kinematics import POSITION_TOLERANCE, ROTATION_TOLERANCE, one_torch_thread, within_limits
from apbi_lite.robot.model import FLANGE_LINK, SHOULDER_LINK, urdf_text

TARGETS = 200
IKPY_RESTARTS = 10
REPEATS = 3


def _targets(seed: int = 0) -> np.ndarray:
    q = np.random.default_rng(seed).uniform(JOINT_LIMITS[:, 0], JOINT_LIMITS[:, 1], (TARGETS, 7))
    return forward_kinematics(q)


def _score(q: np.ndarray, targets: np.ndarray) -> tuple[float, float, float]:
    position, rotation = pose_errors(q, targets)
    good = (position < POSITION_TOLERANCE) & (rotation < ROTATION_TOLERANCE) & within_limits(q)
    return float(good.mean()), float(position.max() * 1000), float(np.degrees(rotation.max()))


def _timed(function, repeats: int = REPEATS):
    """The result of the last call and the median wall and CPU seconds of ``repeats``
    calls (on a shared machine the wall clock also counts other people's work)."""
    wall, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        result = function()
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return result, (statistics.median(wall), statistics.median(cpu))


def _ikpy_chain():
    """ikpy's chain on the shipped URDF, cut at the flange (ikpy follows one child per link)."""
    from ikpy.chain import Chain

    root = ET.fromstring(urdf_text())
    for joint in [j for j in root.findall("joint") if j.find("parent").get("link") == FLANGE_LINK]:
        root.remove(joint)
    text = io.StringIO(ET.tostring(root, encoding="unicode"))
    mask = [False] + [True] * 7 + [False]  # ikpy's origin link, joints 1-7, the fixed flange mount
    return Chain.from_urdf_file(text, base_elements=[SHOULDER_LINK], active_links_mask=mask)


def _ikpy_solve(chain, targets: np.ndarray, seed: int = 0) -> np.ndarray:
    """Each target from zero, then up to ``IKPY_RESTARTS - 1`` random starts until one
    lands within 1 mm / 1 degree (checked with the package's FK)."""
    rng = np.random.default_rng(seed)
    solutions = []
    for target in targets:
        start = np.zeros(7)
        for _ in range(IKPY_RESTARTS):
            full = chain.inverse_kinematics_frame(target, initial_position=np.r_[0.0, start, 0.0],
                                                  orientation_mode="all")
            q = np.clip(full[1:8], JOINT_LIMITS[:, 0], JOINT_LIMITS[:, 1])
            position, rotation = pose_errors(q, target)
            if position < POSITION_TOLERANCE and rotation < ROTATION_TOLERANCE:
                break
            start = rng.uniform(JOINT_LIMITS[:, 0], JOINT_LIMITS[:, 1])
        solutions.append(q)
    return np.array(solutions)


def main() -> None:
    with one_torch_thread():
        targets = _targets()
        inverse_kinematics(targets[:5])  # load torch and build the chain before timing
        (q, _), pk_time = _timed(lambda: inverse_kinematics(targets))
        rows = [("pytorch-kinematics, batched, 20 restarts", *_score(q, targets), pk_time)]

        try:
            import ikpy
        except ImportError:
            ikpy = None
        if ikpy is not None:
            chain = _ikpy_chain()
            q_ikpy, ikpy_time = _timed(lambda: _ikpy_solve(chain, targets), repeats=1)
            rows.append((f"ikpy {ikpy.__version__}, one by one, <= {IKPY_RESTARTS} starts", *_score(q_ikpy, targets),
                         ikpy_time))

        policy = {"x": 37.0, "y": 43.0, "z": 40.0}
        plan_pour(policy)
        trajectory, pour_time = _timed(lambda: plan_pour(policy))

    print(f"IK on {TARGETS} random reachable flange poses (converged: within 1 mm and 1 deg, inside the limits)")
    print(f"  {'solver':44s} {'success':>8s} {'worst mm':>9s} {'worst deg':>10s} {'wall s':>8s} {'cpu s':>8s}")
    for name, success, worst_mm, worst_deg, (wall, cpu) in rows:
        print(f"  {name:44s} {success:8.1%} {worst_mm:9.3f} {worst_deg:10.3f} {wall:8.3f} {cpu:8.3f}")
    if ikpy is None:
        print("  ikpy: not installed (pip install ikpy) - no peer comparison")
    else:
        print(f"  speed ratio ikpy / pytorch-kinematics: {rows[1][4][0] / rows[0][4][0]:.1f}x wall, "
              f"{rows[1][4][1] / rows[0][4][1]:.1f}x cpu")
    summary = trajectory.summary()
    print(f"pour trajectory for {policy}: {summary['waypoints']} waypoints, {pour_time[0]:.3f} s wall, "
          f"{pour_time[1]:.3f} s cpu (median of {REPEATS}), worst {summary['max_position_error_mm']:.3f} mm / "
          f"{summary['max_rotation_error_deg']:.3f} deg, largest joint step {summary['max_joint_step_deg']:.2f} deg")
