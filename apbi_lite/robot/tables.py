"""The outcome table of notebook 07: for each pour, its policy, how far it is from the
optimum, the share of the poured water that lands in the target glass (the weir and
ballistics model) and, when given, MuJoCo's share of spheres, as text."""

from __future__ import annotations

import numpy as np

from apbi_lite.robot.physics import PhysicsPour
from apbi_lite.robot.trajectory import POLICY_AXES, PourTrajectory


def outcome_table(pours: dict[str, PourTrajectory], optimum: dict[str, float],
                  physics: dict[str, PhysicsPour] | None = None) -> str:
    """One line per named pour: its policy (the lip target, mm, policy frame), that
    policy's distance from ``optimum`` (mm), the smallest clearance (mm), the share of
    the poured volume landing inside the target's opening, the same from MuJoCo (spheres
    in the target out of all), and the verdict (at least 90% inside)."""
    header = (f"{'policy':22s} {'lip x, y, z (mm)':>18s} {'off optimum':>11s} {'clearance':>9s} "
              f"{'ballistic':>9s} {'physics':>13s}  verdict")
    lines = [header]
    target = np.array([optimum[a] for a in POLICY_AXES])
    for name, pour in pours.items():
        policy = np.array([pour.policy[a] for a in POLICY_AXES])
        sim = (physics or {}).get(name)
        simulated = f"{sim.share:6.1%} {sim.in_target:3d}/{sim.particles}" if sim is not None else "-"
        verdict = "lands in the glass" if pour.outcome.lands_in_glass else "misses"
        lines.append(f"{name:22s} {', '.join(f'{v:.1f}' for v in policy):>18s} "
                     f"{np.linalg.norm(policy - target):11.1f} {pour.clearance.min_mm:9.1f} "
                     f"{pour.outcome.landed_share:9.1%} {simulated:>13s}  {verdict}")
    return "\n".join(lines)
