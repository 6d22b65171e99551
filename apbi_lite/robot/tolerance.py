"""The policy's tolerance: the landed share (:mod:`apbi_lite.robot.water`) when the pour
point is off or the glass holds more or less water than planned, and which seeds' APBI
picks still pour into the glass.

A different pour point moves the whole glass motion rigidly (the carry, the tilt about the
lip, the hold): the stream leaves the same way from a lip that is elsewhere. So the share
for a lip moved by an offset comes from one planned pour's water, with every lip moved
by it, without solving the arm again (the arm puts the glass within 1 mm of its
target, so the difference is that small; ``tests/robot`` checks it against full plans).
"""

from __future__ import annotations

import numpy as np

from apbi_lite.results import wilson_interval
from apbi_lite.robot.model import GLASS_LINK
from apbi_lite.robot.trajectory import POLICY_AXES, PourTrajectory
from apbi_lite.robot.water import LANDS_IN, pour_water, rim_crossings, sheet_inside


def shifted_shares(trajectory: PourTrajectory, offsets_mm: np.ndarray, speed_scale: float = 1.0) -> np.ndarray:
    """The landed share (m,) for the pour with its lip moved by each of ``offsets_mm``
    (m, 3) in mm, and the stream's exit speed scaled by ``speed_scale``."""
    water, layout = trajectory.water, trajectory.layout
    running = water.poured > 0
    weights = water.poured[running] / water.poured_volume
    lips, width = water.lips[running], water.width[running]
    velocity = water.velocity[running] * speed_scale
    offsets = np.atleast_2d(np.asarray(offsets_mm, dtype=float)) / 1000.0
    shares = np.empty(len(offsets))
    for k, offset in enumerate(offsets):
        landing = rim_crossings(lips + offset, velocity, layout.rim_height)
        shares[k] = weights @ sheet_inside(landing, width, layout.target)
    return shares


def fill_shares(trajectory: PourTrajectory, fills: np.ndarray) -> np.ndarray:
    """The landed share (k,) if the source glass held each of ``fills`` (fractions of its
    inner height) while the arm makes the pour planned for the layout's fill: with less
    water the same tilt starts the stream later; with more, the water reaches the lip
    before the glass is over the target, and the tilt pushes it faster than planned."""
    water, layout = trajectory.water, trajectory.layout
    axes = trajectory.link_world[GLASS_LINK][:, :3, 2]
    return np.array([pour_water(water.times, water.lips, axes, float(fill), layout.target,
                                layout.rim_height).landed_share for fill in np.atleast_1d(fills)])


def share_map(trajectory: PourTrajectory, span_mm: float = 60.0, step_mm: float = 2.0,
              speed_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """The landed share on a grid of lip errors in x and y (mm, -span..span, policy z kept):
    returns the error values (k,) and the shares (k, k), rows along y."""
    errors = np.arange(-span_mm, span_mm + step_mm / 2, step_mm)
    grid = np.array([(dx, dy, 0.0) for dy in errors for dx in errors])
    return errors, shifted_shares(trajectory, grid, speed_scale).reshape(len(errors), len(errors))


def tolerance_radius(trajectory: PourTrajectory, step_mm: float = 0.5, directions: int = 72) -> float:
    """The largest horizontal distance (mm) the lip may be off, in every direction, with
    at least ``LANDS_IN`` of the water still landing inside."""
    angles = np.linspace(0.0, 2 * np.pi, directions, endpoint=False)
    radius = 0.0
    while True:
        ring = np.column_stack([(radius + step_mm) * np.cos(angles), (radius + step_mm) * np.sin(angles),
                                np.zeros(directions)])
        if np.any(shifted_shares(trajectory, ring) < LANDS_IN):
            return radius
        radius += step_mm


def picks_that_pour_in(trajectory: PourTrajectory, picks_mm: np.ndarray) -> dict:
    """How many of the picks (seeds, 3) in mm, each poured as the trajectory's pour moved
    to it, land at least ``LANDS_IN`` of their water inside: the count, the share and its
    95% Wilson interval, every pick's landed share, and the pick farthest from the
    trajectory's in x and y (``farthest``: its index, and ``farthest_mm``: how far)."""
    policy = np.array([trajectory.policy[a] for a in POLICY_AXES])
    offsets = np.asarray(picks_mm, dtype=float) - policy
    shares = shifted_shares(trajectory, offsets)
    inside = int(np.sum(shares >= LANDS_IN))
    distance = np.hypot(offsets[:, 0], offsets[:, 1])
    farthest = int(np.argmax(distance))
    return {"seeds": len(shares), "pour_in": inside, "share": inside / len(shares),
            "interval": wilson_interval(inside, len(shares)), "landed_shares": shares,
            "farthest": farthest, "farthest_mm": float(distance[farthest])}
