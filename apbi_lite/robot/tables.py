"""The outcome table of notebook 07: for each pour, its policy, how far it is from the
optimum, the share of the poured water that lands in the target glass (the weir and
ballistics model) and, when given, MuJoCo's share of spheres, as text."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np

from apbi_lite.robot.physics import PARTICLES, PhysicsPour, simulate_pour
from apbi_lite.robot.trajectory import POLICY_AXES, PourTrajectory, plan_pour
from apbi_lite.robot.water import LANDS_IN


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


OUTCOMES_RESOURCE = "pour_outcomes.json"


def outcome_rows(policies: dict[str, dict[str, float]], particles: int | None = None) -> list[dict]:
    """Plan, check and simulate each named policy: its clearance (mm), its ballistic
    landed share and MuJoCo's share of spheres in the target (the rows of notebook 07's
    table, stored in ``apbi_lite/data/pour_outcomes.json`` because they take 15-20 s
    each; ``tests/robot`` recomputes them). Each row records the MuJoCo version that
    counted its spheres: the count is exact for a version, not across versions."""
    import mujoco

    rows = []
    for name, policy in policies.items():
        pour = plan_pour(policy)
        sim = simulate_pour(pour, particles=particles or PARTICLES)
        rows.append({"name": name, "policy": {a: float(policy[a]) for a in POLICY_AXES},
                     "min_clearance_mm": round(pour.clearance.min_mm, 3),
                     "landed_share": round(pour.outcome.landed_share, 6),
                     "particles": sim.particles, "in_target": sim.in_target, "mujoco": mujoco.__version__})
    return rows


def stored_outcomes() -> list[dict]:
    """The rows :func:`outcome_rows` computed for notebook 07, as shipped."""
    return json.loads(resources.files("apbi_lite.data").joinpath(OUTCOMES_RESOURCE).read_text())


def format_outcomes(rows: list[dict], optimum: dict[str, float]) -> str:
    """The stored rows as text: policy, distance from ``optimum`` (mm), clearance (mm),
    the ballistic share and MuJoCo's share, and the ballistic verdict."""
    target = np.array([optimum[a] for a in POLICY_AXES])
    lines = [f"{'policy':26s} {'lip x, y, z (mm)':>18s} {'off optimum':>11s} {'clearance':>9s} "
             f"{'ballistic':>9s} {'physics':>14s}  verdict"]
    for row in rows:
        policy = np.array([row["policy"][a] for a in POLICY_AXES])
        physics = f"{row['in_target'] / row['particles']:6.1%} {row['in_target']:3d}/{row['particles']}"
        verdict = "lands in the glass" if row["landed_share"] >= LANDS_IN else "misses"
        lines.append(f"{row['name']:26s} {', '.join(f'{v:.1f}' for v in policy):>18s} "
                     f"{np.linalg.norm(policy - target):11.1f} {row['min_clearance_mm']:9.1f} "
                     f"{row['landed_share']:9.1%} {physics:>14s}  {verdict}")
    return "\n".join(lines)
