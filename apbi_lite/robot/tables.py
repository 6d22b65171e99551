"""The outcome table of notebook 07: for each pour, its policy, how far it is from the
optimum, the share of the poured water that lands in the target glass (the weir and
ballistics model) and MuJoCo's count of spheres, computed once and stored."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np

from apbi_lite.robot.physics import PARTICLES, simulate_pour
from apbi_lite.robot.trajectory import POLICY_AXES, CollisionError, plan_pour
from apbi_lite.robot.water import LANDS_IN

OUTCOMES_RESOURCE = "pour_outcomes.json"


def outcome_rows(policies: dict[str, dict[str, float]], particles: int | None = None) -> list[dict]:
    """Plan, check and simulate each named policy: its clearance (mm), its ballistic
    landed share and MuJoCo's share of spheres in the target (the rows of notebook 07's
    table, stored in ``apbi_lite/data/pour_outcomes.json`` because they take 10-20 s
    each; ``tests/robot`` recomputes them). Each row records the MuJoCo version that
    counted its spheres: the count is exact for a version, not across versions. A pour
    that cannot be made collision-free is a row with ``refused``: what comes too close."""
    import mujoco

    rows = []
    for name, policy in policies.items():
        row: dict[str, object] = {"name": name, "policy": {a: float(policy[a]) for a in POLICY_AXES}}
        try:
            pour = plan_pour(policy)
        except CollisionError as exc:  # a pour the planner refuses is a row too: what is in the way
            rows.append({**row, "refused": str(exc).split(": ", 2)[-1]})
            continue
        sim = simulate_pour(pour, particles=particles or PARTICLES)
        rows.append({**row, "min_clearance_mm": round(pour.clearance.min_mm, 3),
                     "landed_share": round(pour.outcome.landed_share, 6),
                     "particles": sim.particles, "in_target": sim.in_target, "in_source": sim.in_source,
                     "mujoco": mujoco.__version__})
    return rows


def stored_outcomes() -> list[dict]:
    """The rows :func:`outcome_rows` computed for notebook 07, as shipped."""
    return json.loads(resources.files("apbi_lite.data").joinpath(OUTCOMES_RESOURCE).read_text())


def format_outcomes(rows: list[dict], optimum: dict[str, float]) -> str:
    """The stored rows as text: policy, distance from ``optimum`` (mm), clearance (mm),
    the ballistic share of the poured volume, MuJoCo's spheres in the target (of all),
    those left in the source glass, the share in the target of those that left it, and the
    ballistic verdict."""
    target = np.array([optimum[a] for a in POLICY_AXES])
    lines = [f"{'policy':24s} {'lip x, y, z (mm)':>18s} {'off optimum':>11s} {'clearance':>9s} "
             f"{'ballistic':>9s} {'physics: in target':>18s} {'left':>4s} {'of poured':>9s}  verdict"]
    for row in rows:
        policy = np.array([row["policy"][a] for a in POLICY_AXES])
        if "refused" in row:
            lines.append(f"{row['name']:24s} {', '.join(f'{v:.1f}' for v in policy):>18s} "
                         f"{np.linalg.norm(policy - target):11.1f}  refused: {row['refused']}")
            continue
        poured = row["particles"] - row["in_source"]
        physics = f"{row['in_target']:3d}/{row['particles']} ({row['in_target'] / row['particles']:5.1%})"
        verdict = "lands in the glass" if row["landed_share"] >= LANDS_IN else "misses"
        lines.append(f"{row['name']:24s} {', '.join(f'{v:.1f}' for v in policy):>18s} "
                     f"{np.linalg.norm(policy - target):11.1f} {row['min_clearance_mm']:9.1f} "
                     f"{row['landed_share']:9.1%} {physics:>18s} {row['in_source']:4d} "
                     f"{row['in_target'] / poured:9.1%}  {verdict}")
    return "\n".join(lines)
