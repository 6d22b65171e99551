"""The outcome table of notebook 07: where each policy's water lands, as text."""

from __future__ import annotations

import numpy as np

from apbi_lite.robot.trajectory import POLICY_AXES, PourTrajectory
from apbi_lite.robot.water import INNER_RADIUS


def _signed(value: float) -> str:
    return f"{round(value, 1) + 0.0:+.1f}"  # + 0.0: no "-0.0"


def outcome_table(pours: dict[str, PourTrajectory], optimum: dict[str, float]) -> str:
    """One line per named pour: its policy (the lip target, mm, policy frame), that
    policy's distance from ``optimum`` (mm), how far the stream carries the water
    sideways from the lip (as solved) before it crosses the rim plane, where it lands
    relative to the target glass's axis, and whether it lands inside the opening (and how
    far from its edge) or misses (and by how much)."""
    header = (f"{'policy':18s} {'lip x, y, z (mm)':>18s} {'off optimum':>11s} {'drift':>6s} "
              f"{'lands at dx, dy (mm)':>21s} {'from axis':>9s}  outcome")
    lines = [header]
    target = np.array([optimum[a] for a in POLICY_AXES])
    for name, pour in pours.items():
        o = pour.outcome
        policy = np.array([pour.policy[a] for a in POLICY_AXES])
        drift = 1000.0 * float(np.hypot(*(o.landing[:2] - pour.lip[:2])))
        edge = INNER_RADIUS * 1000.0 - o.distance_mm
        verdict = f"in, {edge:.1f} mm from the edge" if o.lands_in_glass else f"misses by {o.miss_mm:.1f} mm"
        lines.append(f"{name:18s} {', '.join(f'{v:.1f}' for v in policy):>18s} "
                     f"{np.linalg.norm(policy - target):11.1f} {drift:6.1f} "
                     f"{_signed(o.offset_mm[0]):>11s}, {_signed(o.offset_mm[1]):>8s} {o.distance_mm:9.1f}  {verdict}")
    return "\n".join(lines)
