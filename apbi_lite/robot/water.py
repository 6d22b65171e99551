"""Where the poured water goes: a stream leaving the lip under gravity.

The model, kept deliberately simple so that a reader can check it by hand:

- While the glass is held tilted, water leaves the lip (the lowest point of the rim)
  at ``STREAM_SPEED`` along the glass axis, out of the mouth. 0.3 m/s is the
  Torricelli speed sqrt(2 g h) for a head of about 5 mm of water above the lip: a
  gentle pour.
- After the lip it flies ballistically under gravity (no drag, no surface tension, no
  stream width, no splashing).
- It lands where it falls through the plane of the target glass's rim. It lands in the
  glass when that point is within the glass's inner radius of the glass axis.

Positions are metres in the world (base-plate) frame, z up.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from apbi_lite.robot.model import GLASS_RADIUS, GLASS_WALL

GRAVITY = 9.81  # m/s^2
STREAM_SPEED = 0.3  # m/s, along the glass axis at the lip
INNER_RADIUS = GLASS_RADIUS - GLASS_WALL


def stream_velocity(glass_axis: np.ndarray) -> np.ndarray:
    """Initial velocity (m/s) of the water at the lip for a glass whose axis (bottom to
    mouth) points along ``glass_axis``."""
    axis = np.asarray(glass_axis, dtype=float)
    return STREAM_SPEED * axis / np.linalg.norm(axis)


def fall_time(lip: np.ndarray, velocity: np.ndarray, rim_height: float) -> float:
    """Seconds until water leaving ``lip`` at ``velocity`` falls through ``rim_height``
    (0 if the lip is already at or below it)."""
    height = float(lip[2] - rim_height)
    if height <= 0:
        return 0.0
    vz = float(velocity[2])
    return (vz + np.sqrt(vz * vz + 2 * GRAVITY * height)) / GRAVITY


def stream_points(lip: np.ndarray, velocity: np.ndarray, rim_height: float, count: int = 12) -> np.ndarray:
    """(count, 3) points along the stream from the lip down to the rim plane, evenly in time."""
    t = np.linspace(0.0, fall_time(lip, velocity, rim_height), count)[:, None]
    return np.asarray(lip) + velocity * t + 0.5 * np.array([0.0, 0.0, -GRAVITY]) * t**2


@dataclass(frozen=True)
class Outcome:
    """Where the stream crosses the target glass's rim plane.

    ``offset_mm`` is that point's horizontal (x, y) offset from the target glass's axis,
    ``distance_mm`` its length; ``miss_mm`` how far outside the opening (inner radius)
    it lands, 0 when it lands inside.
    """

    landing: np.ndarray
    offset_mm: tuple[float, float]
    distance_mm: float
    lands_in_glass: bool
    miss_mm: float

    def to_dict(self) -> dict:
        return {
            "landing_offset_mm": list(self.offset_mm),
            "landing_distance_mm": self.distance_mm,
            "lands_in_glass": self.lands_in_glass,
            "miss_mm": self.miss_mm,
        }


def outcome(lip: np.ndarray, glass_axis: np.ndarray, target_centre: np.ndarray, rim_height: float) -> Outcome:
    """Where water poured from ``lip`` with the glass axis along ``glass_axis`` lands
    relative to the target glass standing at ``target_centre`` (x, y) with its rim at
    ``rim_height``."""
    velocity = stream_velocity(glass_axis)
    landing = stream_points(lip, velocity, rim_height, count=2)[-1]
    offset = (landing[:2] - np.asarray(target_centre, dtype=float)[:2]) * 1000.0
    distance = float(np.hypot(*offset))
    inside = distance < INNER_RADIUS * 1000.0
    return Outcome(
        landing=landing,
        offset_mm=(float(offset[0]), float(offset[1])),
        distance_mm=distance,
        lands_in_glass=bool(inside),
        miss_mm=0.0 if inside else distance - INNER_RADIUS * 1000.0,
    )
