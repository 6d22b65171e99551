"""Where the poured water goes: the water leaves the source glass as the tilt brings its
surface to the lip, and falls under gravity. The project's model (section 5.1 says only
that the arm pours), kept simple enough to check by hand:

- **How much leaves.** The water left in a glass tilted by theta (its axis theta from
  vertical) is at most the volume below the horizontal plane through the lip (the lowest
  rim point): :func:`volume_below_lip`, a closed form (the cylinder cut by that plane;
  past tan theta = H / 2r the plane cuts the bottom and the water is a cylindrical
  wedge). A glass filled to ``fill`` of its height starts to spill at
  :func:`spill_tilt`. The tilt is slow next to how fast a few millimetres of head drain
  over a lip (tens of milliseconds), so the model is quasi-static: water above the lip
  leaves as fast as the tilt brings it there, Q = -dV/dt; none leaves while the tilt
  holds still or goes back.
- **How fast it leaves.** The flow Q over the lip is a weir's, Q = (2/3) C_d b sqrt(2 g)
  h^(3/2) (``DISCHARGE_COEFFICIENT`` 0.6, lip width b = ``LIP_WIDTH``); solved for the
  head h above the lip, the exit speed is Torricelli's, v = sqrt(2 g h).
- **Which way.** Along the glass axis out of the mouth when that points down; when it
  points up (a glass tilted less than 90 degrees), horizontally, as water leaves a
  weir's crest.
- **Where it lands.** Ballistically, no drag: where it falls through the target rim's
  plane, inside if within the opening (inner radius) of the target's axis; otherwise on
  to the table. The verdict is the share of the poured volume that lands inside.

Positions are metres in the world (base-plate) frame, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from apbi_lite.robot.model import GLASS_HEIGHT, GLASS_RADIUS, GLASS_WALL

GRAVITY = 9.81  # m/s^2
INNER_RADIUS = GLASS_RADIUS - GLASS_WALL
INNER_HEIGHT = GLASS_HEIGHT - GLASS_WALL
DISCHARGE_COEFFICIENT = 0.6  # a sharp-crested weir's
LIP_WIDTH = INNER_RADIUS  # m: the width of rim the water crosses
LANDS_IN = 0.9  # the share of the poured volume that must land inside for "lands in the glass"


def full_volume() -> float:
    """The glass's inside (m^3)."""
    return math.pi * INNER_RADIUS**2 * INNER_HEIGHT


def volume_below_lip(tilt: np.ndarray | float) -> np.ndarray:
    """Volume (m^3) inside the glass below the horizontal plane through the lip, for a
    glass whose axis is ``tilt`` rad from vertical (0: the whole glass; from 90 degrees: 0).

    Across the glass, at a distance u from the axis toward the lip, the plane stands at
    a(u) = H - (r - u) tan(theta) above the bottom; the volume is the integral of a(u)
    over the part of the disc where a(u) > 0, in closed form."""
    theta = np.abs(np.asarray(tilt, dtype=float))
    r, height = INNER_RADIUS, INNER_HEIGHT
    k = np.tan(np.clip(theta, 0.0, math.pi / 2 - 1e-9))
    u0 = np.maximum(-r, r - height / np.maximum(k, 1e-12))

    def strip(u):  # the integral of 2 sqrt(r^2 - u^2) du
        return u * np.sqrt(np.maximum(r * r - u * u, 0.0)) + r * r * np.arcsin(np.clip(u / r, -1.0, 1.0))

    volume = (height - r * k) * (strip(r) - strip(u0)) + k * (2.0 / 3.0) * np.maximum(r * r - u0 * u0, 0.0) ** 1.5
    return np.where(theta >= math.pi / 2, 0.0, np.maximum(volume, 0.0))


def spill_tilt(fill: float) -> float:
    """The tilt (rad) at which a glass filled to ``fill`` of its inner height starts to
    spill: where the volume below the lip falls to the water's volume (bisection)."""
    water = fill * full_volume()
    low, high = 0.0, math.pi / 2
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if volume_below_lip(mid) > water else (low, mid)
    return low


def tilt_of(axes: np.ndarray) -> np.ndarray:
    """The tilt (rad from vertical) of glasses whose axes (..., 3, bottom to mouth) are given."""
    axes = np.asarray(axes, dtype=float)
    return np.arccos(np.clip(axes[..., 2] / np.linalg.norm(axes, axis=-1), -1.0, 1.0))


def water_held(tilt: np.ndarray, fill: float) -> np.ndarray:
    """The water (m^3) a glass filled to ``fill`` still holds at ``tilt`` (rad), if it has
    not been tilted further before."""
    return np.minimum(volume_below_lip(tilt), fill * full_volume())


def head_for_flow(flow: np.ndarray | float) -> np.ndarray:
    """The head (m) above the lip that a weir of width ``LIP_WIDTH`` needs to pass
    ``flow`` (m^3/s)."""
    weir = (2.0 / 3.0) * DISCHARGE_COEFFICIENT * LIP_WIDTH * math.sqrt(2 * GRAVITY)
    return (np.maximum(np.asarray(flow, dtype=float), 0.0) / weir) ** (2.0 / 3.0)


def exit_direction(glass_axis: np.ndarray) -> np.ndarray:
    """Unit directions (..., 3) the water leaves in: the glass axis with any upward part
    removed."""
    d = np.array(glass_axis, dtype=float)
    d[..., 2] = np.minimum(d[..., 2], 0.0)
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def fall_time(height: np.ndarray | float, vz: np.ndarray | float) -> np.ndarray:
    """Seconds to fall ``height`` (m, >= 0) starting with vertical speed ``vz`` (m/s, up +)."""
    height = np.maximum(np.asarray(height, dtype=float), 0.0)
    return (vz + np.sqrt(vz * vz + 2 * GRAVITY * height)) / GRAVITY


def rim_crossings(lips: np.ndarray, velocity: np.ndarray, rim_height: float) -> np.ndarray:
    """Where (n, 3) water leaving ``lips`` (n, 3) at ``velocity`` (n, 3) falls through the
    horizontal plane at ``rim_height`` (ballistic, no drag)."""
    t = fall_time(lips[:, 2] - rim_height, velocity[:, 2])[:, None]
    return lips + velocity * t + 0.5 * np.array([0.0, 0.0, -GRAVITY]) * t**2


def inside_opening(landing: np.ndarray, target: tuple[float, float]) -> np.ndarray:
    """Whether each of the points ``landing`` (..., >= 2; x, y in m) on the target rim's
    plane is inside the opening (within the inner radius of the axis at ``target``)."""
    landing = np.asarray(landing, dtype=float)
    return np.hypot(landing[..., 0] - target[0], landing[..., 1] - target[1]) < INNER_RADIUS


def stream_points(lip: np.ndarray, velocity: np.ndarray, floor: float, count: int = 12) -> np.ndarray:
    """(count, 3) points along one stream from ``lip`` down to the height ``floor``, evenly in time."""
    t = np.linspace(0.0, float(fall_time(lip[2] - floor, velocity[2])), count)[:, None]
    return np.asarray(lip) + velocity * t + 0.5 * np.array([0.0, 0.0, -GRAVITY]) * t**2


@dataclass(frozen=True)
class PourWater:
    """The water over a pour's n time samples (s): what is left in the source glass (m^3),
    the flow over the lip (m^3/s), the exit speed (m/s) and velocity, where each moment's
    water crosses the target rim's plane, and whether that is inside the opening."""

    times: np.ndarray
    remaining: np.ndarray
    flow: np.ndarray
    speed: np.ndarray
    velocity: np.ndarray  # (n, 3)
    lips: np.ndarray  # (n, 3)
    landing: np.ndarray  # (n, 3)
    inside: np.ndarray  # (n,) bool
    poured: np.ndarray  # (n,) m^3 leaving during each sample's interval
    target: tuple[float, float]

    @property
    def poured_volume(self) -> float:
        return float(self.poured.sum())

    def peak_flow(self, window: float = 0.1) -> float:
        """The largest flow over the lip (m^3/s), averaged over ``window`` seconds."""
        dt = float(np.median(np.diff(self.times)))
        k = max(1, int(round(window / dt)))
        return float(np.convolve(self.poured, np.ones(k), "valid").max() / (k * dt))

    @property
    def landed_share(self) -> float:
        """The share of the poured volume that lands inside the target's opening."""
        total = self.poured_volume
        return float(self.poured[self.inside].sum() / total) if total > 0 else 0.0

    @property
    def in_target(self) -> np.ndarray:
        """Volume (m^3) in the target glass after each sample."""
        return np.cumsum(np.where(self.inside, self.poured, 0.0))

    def mean_landing(self) -> np.ndarray:
        """The poured volume's mean landing point (x, y) on the rim plane."""
        weights = self.poured / max(self.poured_volume, 1e-30)
        return weights @ self.landing[:, :2]


def pour_water(times: np.ndarray, lips: np.ndarray, axes: np.ndarray, fill: float, target: tuple[float, float],
               rim_height: float) -> PourWater:
    """Run the model over a pour sampled at ``times`` (s): the lip positions (n, 3) and the
    glass axes (n, 3, bottom to mouth) of the source glass, filled to ``fill`` of its
    height at the start, poured toward a target glass at ``target`` (x, y) with its rim
    at ``rim_height``."""
    times = np.asarray(times, dtype=float)
    axes = np.asarray(axes, dtype=float)
    remaining = np.minimum.accumulate(water_held(tilt_of(axes), fill))
    poured = np.r_[0.0, -np.diff(remaining)]  # what leaves between the previous sample and this one
    flow = poured / np.r_[np.inf, np.maximum(np.diff(times), 1e-12)]
    speed = np.sqrt(2 * GRAVITY * head_for_flow(flow))
    velocity = speed[:, None] * exit_direction(axes)
    landing = rim_crossings(np.asarray(lips, dtype=float), velocity, rim_height)
    inside = inside_opening(landing, target)
    return PourWater(times, remaining, flow, speed, velocity, np.asarray(lips, dtype=float), landing, inside,
                     poured, target)


@dataclass(frozen=True)
class Outcome:
    """The pour's verdict: the poured volume's mean landing point's offset from the
    target glass's axis (mm) and its length, the share that lands inside, whether that
    is at least ``LANDS_IN``, and how far outside the opening the mean landing is (0 if
    inside)."""

    landing: np.ndarray
    offset_mm: tuple[float, float]
    distance_mm: float
    landed_share: float
    lands_in_glass: bool
    miss_mm: float

    def to_dict(self) -> dict:
        return {
            "landing_offset_mm": list(self.offset_mm),
            "landing_distance_mm": self.distance_mm,
            "landed_share": self.landed_share,
            "lands_in_glass": self.lands_in_glass,
            "miss_mm": self.miss_mm,
        }


def outcome(water: PourWater) -> Outcome:
    """The verdict on a pour's water."""
    mean = water.mean_landing()
    offset = (mean - np.asarray(water.target)) * 1000.0
    distance = float(np.hypot(*offset))
    share = water.landed_share
    return Outcome(landing=mean, offset_mm=(float(offset[0]), float(offset[1])), distance_mm=distance,
                   landed_share=share, lands_in_glass=share >= LANDS_IN,
                   miss_mm=max(0.0, distance - INNER_RADIUS * 1000.0))
