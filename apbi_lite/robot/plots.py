"""Figures for notebook 07: the timed motion (joint positions, velocities and
accelerations against their limits), where each policy's water lands, the water over
time, and the tolerance map with the APBI picks of many seeds (the outcomes as a table:
:func:`apbi_lite.robot.tables.format_outcomes`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from apbi_lite.robot.model import GLASS_RADIUS, JOINT_LIMITS
from apbi_lite.robot.timing import ACCELERATION_LIMITS, VELOCITY_LIMITS
from apbi_lite.robot.trajectory import POLICY_AXES, PourTrajectory
from apbi_lite.robot.water import INNER_RADIUS, LANDS_IN

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from apbi_lite.task import Task


def motion_figure(trajectory: PourTrajectory) -> Figure:
    """Joints 1-7 over the pour's time (s): position (deg), velocity (deg/s) and
    acceleration (deg/s^2), each against its limits (dashed), phases shaded."""
    import matplotlib.pyplot as plt

    timed = trajectory.timed
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True, constrained_layout=True)
    series: list[tuple[np.ndarray, tuple[np.ndarray, np.ndarray], str]] = [
        (timed.q, (JOINT_LIMITS[:, 0], JOINT_LIMITS[:, 1]), "position (deg)"),
        (timed.qd, (-VELOCITY_LIMITS, VELOCITY_LIMITS), "velocity (deg/s)"),
        (timed.qdd, (-ACCELERATION_LIMITS, ACCELERATION_LIMITS), "acceleration (deg/s²)")]
    colours = [f"C{j}" for j in range(7)]
    for ax, (values, limits, label) in zip(axes, series):
        for j in range(7):
            ax.plot(timed.times, np.degrees(values[:, j]), color=colours[j], lw=1, label=f"joint {j + 1}")
            for limit in limits:
                ax.axhline(np.degrees(limit[j]), color=colours[j], ls="--", lw=0.5, alpha=0.6)
        ax.set_ylabel(label)
    starts = [0] + [i for i in range(1, len(timed.phases)) if timed.phases[i] != timed.phases[i - 1]]
    for k, i in enumerate(starts):
        end = starts[k + 1] if k + 1 < len(starts) else len(timed.times) - 1
        if k % 2:
            for ax in axes:
                ax.axvspan(timed.times[i], timed.times[end], color="0.93", zorder=0)
        axes[0].annotate(timed.phases[i], ((timed.times[i] + timed.times[end]) / 2, 1.01),
                         xycoords=("data", "axes fraction"), ha="center", va="bottom", fontsize=7, rotation=60)
    axes[0].set_ylim(-300, 300)
    axes[0].legend(ncol=7, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.02))
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("The timed pour: each joint against its limits (dashed, same colour); phases alternate shading",
                 y=1.06)
    return fig


def _policy_mm(trajectory: PourTrajectory, world: np.ndarray) -> np.ndarray:
    return (np.asarray(world) - trajectory.layout.policy_origin()) * 1000.0


def landing_figure(pours: dict[str, PourTrajectory], task: Task) -> Figure:
    """Top view in the policy frame (mm): the target glass and its opening, Table 1's
    sensor intervals, and for each named pour its lip and where its water lands over the
    pour; and the water over time (ml) for the first pour."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle

    fig, (top, flow) = plt.subplots(1, 2, figsize=(14, 5.4), constrained_layout=True,
                                    gridspec_kw={"width_ratios": [1.1, 1]})
    centre = tuple(next(iter(pours.values())).layout.target_in_policy())
    top.add_patch(Circle(centre, GLASS_RADIUS * 1000, fc="0.93", ec="0.5", label="target glass (rim)"))
    top.add_patch(Circle(centre, INNER_RADIUS * 1000, fc="white", ec="tab:cyan", ls="--",
                         label="its opening (lands inside)"))
    for i, sensor in enumerate((task.main, *task.observers)):
        colour, label = ("tab:red", "main sensor (the demonstrator)") if i == 0 else ("tab:blue", "observer sensors")
        (x0, x1), (y0, y1) = sensor["x"], sensor["y"]
        top.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fc=colour, alpha=0.12, ec=colour,
                                label=label if i < 2 else None))
    for (name, pour), marker in zip(pours.items(), "osD^v<>p*"):
        lip = _policy_mm(pour, pour.lip)
        water = pour.water
        landed = _policy_mm(pour, water.landing[water.poured > 0])
        (line,) = top.plot(*lip[:2], marker=marker, ls="none",
                           label=f"{name}: lip; {pour.outcome.landed_share:.0%} lands inside")
        top.plot(landed[:, 0], landed[:, 1], color=line.get_color(), lw=2.5, alpha=0.7)
    top.set(xlabel="policy x (mm)", ylabel="policy y (mm)", aspect="equal",
            title="Top view: lips (markers) and where their water crosses the rim plane (lines)")
    top.margins(0.05)  # the glass, the sensors and the lips, all in view
    top.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    first = next(iter(pours.values()))
    water = first.water
    flow.plot(water.times, water.remaining * 1e6, label="left in the source glass (ml)")
    flow.plot(water.times, water.in_target * 1e6, label="in the target glass (ml)")
    flow.plot(water.times, water.flow * 1e6, label="flow over the lip (ml/s)", lw=0.8)
    twin = flow.twinx()
    twin.plot(water.times, water.speed, color="tab:red", lw=0.8, label="exit speed (m/s)")
    twin.set_ylabel("exit speed (m/s)", color="tab:red")
    running = np.flatnonzero(water.poured > 0)
    flow.set_xlim(water.times[running[0]] - 1, water.times[running[-1]] + 1)
    flow.set(xlabel="time (s)", ylabel="volume (ml), flow (ml/s)", title=f"The water over time: {next(iter(pours))}")
    flow.legend(fontsize=7, loc="center left")
    return fig


def tolerance_figure(errors_mm: np.ndarray, shares: np.ndarray, trajectory: PourTrajectory,
                     picks: dict[str, np.ndarray], speeds: dict[float, np.ndarray]) -> Figure:
    """Left: the landed share against the lip's error in x and y (mm, from ``trajectory``'s
    policy), the 90% contour, and each sample count's picks (seeds, 3) as dots. Right:
    the share along the x error for exit speeds scaled by each key of ``speeds``."""
    import matplotlib.pyplot as plt

    fig, (ax, side) = plt.subplots(1, 2, figsize=(14, 5.6), constrained_layout=True,
                                   gridspec_kw={"width_ratios": [1.2, 1]})
    mesh = ax.pcolormesh(errors_mm, errors_mm, shares * 100, cmap="Blues", vmin=0, vmax=100, shading="nearest")
    fig.colorbar(mesh, ax=ax, label="share of the poured water landing inside (%)")
    ax.contour(errors_mm, errors_mm, shares, levels=[LANDS_IN], colors="k", linewidths=1)
    policy = np.array([trajectory.policy[a] for a in POLICY_AXES])
    for (name, pick), colour in zip(picks.items(), ("tab:orange", "tab:green", "tab:red")):
        offset = pick - policy
        ax.scatter(offset[:, 0], offset[:, 1], s=6, color=colour, alpha=0.35, label=name)
    ax.plot(0, 0, marker="+", color="k", ms=12, label="the planned pour (contour: 90%)")
    ax.set(xlabel="lip error in x (mm)", ylabel="lip error in y (mm)", aspect="equal",
           title="Tolerance: landed share against the lip's error; APBI picks of 1,000 seeds")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=4, markerscale=2)
    for scale, row in speeds.items():
        side.plot(errors_mm, row * 100, label=f"exit speed x {scale:g}")
    side.axhline(LANDS_IN * 100, color="0.5", ls="--", lw=0.8)
    side.set(xlabel="lip error in x (mm), y and z as planned", ylabel="share landing inside (%)",
             title="The same along x, for slower and faster streams")
    side.legend(fontsize=8, loc="lower center")
    return fig
