"""Figures for notebook 07: the joint angles of a pour, and where each policy's water
lands (top and side views in the policy frame, with Table 1's sensor intervals; the
same as a table is :func:`apbi_lite.robot.tables.outcome_table`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from apbi_lite.robot.model import GLASS_HEIGHT, GLASS_RADIUS, JOINT_LIMITS
from apbi_lite.robot.trajectory import PourTrajectory
from apbi_lite.robot.water import INNER_RADIUS, stream_points, stream_velocity

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from apbi_lite.task import Task

SENSOR_STYLE = {"main": ("tab:red", "main sensor (the demonstrator)"), "observer": ("tab:blue", "observer sensors")}


def joint_angle_figure(trajectory: PourTrajectory) -> Figure:
    """Joints 1-7 (deg) over the pour's time (s), their limits dashed, phases marked."""
    import matplotlib.pyplot as plt

    times, phases = trajectory.waypoints.times, trajectory.waypoints.phases
    fig, axes = plt.subplots(7, 1, figsize=(9, 11), sharex=True, constrained_layout=True)
    starts = [i for i in range(1, len(phases)) if phases[i] != phases[i - 1]]
    for j, ax in enumerate(axes):
        ax.plot(times, np.degrees(trajectory.q[:, j]), marker=".", markersize=3, lw=1)
        for limit in np.degrees(JOINT_LIMITS[j]):
            ax.axhline(limit, color="tab:red", ls="--", lw=0.8)
        for i in starts:
            ax.axvline(times[i - 1], color="0.85", lw=0.8, zorder=0)
        ax.set_ylabel(f"joint {j + 1}\n(deg)")
    for i in starts:
        middle = 0.5 * (times[i - 1] + times[next((k for k in starts if k > i), len(times)) - 1])
        axes[0].annotate(phases[i], (middle, 1.02), xycoords=("data", "axes fraction"), ha="center", va="bottom",
                         fontsize=7, rotation=60)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"Joint angles of the pour: {len(times)} waypoints, joint limits dashed", y=1.04)
    return fig


def _policy_mm(trajectory: PourTrajectory, world: np.ndarray) -> np.ndarray:
    return (np.asarray(world) - trajectory.layout.policy_origin()) * 1000.0


def landing_figure(pours: dict[str, PourTrajectory], task: Task) -> Figure:
    """Top (x-y) and side (x-z) views in the policy frame (mm): the target glass, Table 1's
    sensor intervals, and for each named pour the lip, the stream and where it lands."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle

    fig, (top, side) = plt.subplots(1, 2, figsize=(14, 5.2), constrained_layout=True)
    centre = GLASS_RADIUS * 1000.0
    top.add_patch(Circle((centre, centre), GLASS_RADIUS * 1000, fc="0.93", ec="0.5", label="target glass (rim)"))
    top.add_patch(Circle((centre, centre), INNER_RADIUS * 1000, fc="white", ec="tab:cyan", ls="--",
                         label="its opening (lands inside)"))
    side.add_patch(Rectangle((0, -GLASS_HEIGHT * 1000), 2 * centre, GLASS_HEIGHT * 1000, fc="0.93", ec="0.5"))
    side.axhline(0, color="0.6", lw=0.8)
    for i, sensor in enumerate((task.main, *task.observers)):
        colour, label = SENSOR_STYLE["main" if i == 0 else "observer"]
        for ax, (a, b) in ((top, ("x", "y")), (side, ("x", "z"))):
            (x0, x1), (y0, y1) = sensor[a], sensor[b]
            ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fc=colour, alpha=0.15, ec=colour,
                                   label=label if i < 2 and ax is top else None))
    first = next(iter(pours.values()))
    drift = np.array(first.outcome.offset_mm) + centre - _policy_mm(first, first.lip)[:2]
    top.add_patch(Circle((centre - drift[0], centre - drift[1]), INNER_RADIUS * 1000, fill=False, ec="tab:green",
                         ls=":", label=f"lips that pour inside at z = {_policy_mm(first, first.lip)[2]:.0f} mm"))
    for (name, pour), marker in zip(pours.items(), "osD^v<>"):
        lip = _policy_mm(pour, pour.lip)
        floor = pour.layout.rim_height - (0.0 if pour.outcome.lands_in_glass else 0.02)
        stream = _policy_mm(pour, stream_points(pour.lip, stream_velocity(pour.glass_axis), floor, count=30))
        landing = np.array(pour.outcome.offset_mm) + centre
        verdict = "in" if pour.outcome.lands_in_glass else f"misses by {pour.outcome.miss_mm:.0f} mm"
        (line,) = top.plot(*lip[:2], marker=marker, ls="none", label=f"{name}: lip, lands {verdict}")
        top.plot(*landing, marker="x", color=line.get_color(), ms=9)
        top.annotate("", landing, lip[:2], arrowprops={"arrowstyle": "->", "color": line.get_color(), "lw": 0.8})
        side.plot(stream[:, 0], stream[:, 2], color=line.get_color(), lw=1)
        side.plot(lip[0], lip[2], marker=marker, color=line.get_color())
    top.set(xlabel="policy x (mm)", ylabel="policy y (mm)", title="Top view: lips (markers) and landings (x)",
            xlim=(-10, 110), ylim=(-10, 95), aspect="equal")
    side.set(xlabel="policy x (mm)", ylabel="policy z (mm): height above the rim", xlim=(-10, 95), ylim=(-30, 60),
             title="Side view: the streams, rim at z = 0", aspect="equal")
    top.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


