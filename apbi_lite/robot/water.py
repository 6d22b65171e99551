"""Where the poured water goes: the water above the lip drains over it as a weir, and
falls under gravity. The project's model (section 5.1 says only that the arm pours);
every modelling choice below is the project's, kept simple enough to check by hand:

- **How much the glass holds.** Below the horizontal plane ``head`` above the lip (the
  lowest rim point), a glass whose axis is theta from vertical holds
  :func:`volume_below_plane` (a closed form: the cylinder cut by that plane and by its
  own bottom and rim); at ``head`` 0 that is :func:`volume_below_lip`. A glass filled to
  ``fill`` of its height starts to spill at :func:`spill_tilt`.
- **How fast it leaves: a finite-surface reservoir.** The water W in the glass stands at
  the head h above the lip where the glass holds it, W = volume_below_plane(theta, h),
  and drains through the mouth as a weir, dW/dt = -Q(h, theta), integrated over the pour's
  samples (:func:`drain`). The weir's section is the mouth seen edge-on: an ellipse of
  half-width r across the pour and half-height b = r sin(theta), so the crest's width at
  height z above the lip is w(z) = 2 r sqrt(z/b (2 - z/b)) and
  Q = C_d int_0^h sqrt(2 g (h - z)) w(z) dz (:func:`weir_flow`; about h^2 for a head small
  next to b, not the rectangular weir's h^1.5).
- **At what speed.** The flux-weighted mean of sqrt(2 g (h - z)) over the crest
  (:func:`weir_speed`; 32/(15 pi) = 0.68 of the lowest streamline's sqrt(2 g h) for a small
  head), along the glass axis when that points down, else horizontally out of the lip.
- **Where it lands.** The stream is a sheet as wide as the crest at the surface, w(h),
  across the pour (world y, the glass's turning axis), its water spread evenly across
  that width (a simplification: the flux is larger mid-crest); each point falls
  ballistically, no drag and no surface tension (which pulls a real sheet into a rope).
  The share of the sheet that crosses the target rim's plane inside the opening
  (:func:`sheet_inside`) is that sample's water landing inside; the verdict is the share
  of the poured volume.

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
#: The weir's integrals across the crest, tabulated once in the dimensionless head
#: eta = h / b: F_p(eta) = int_0^min(eta, 2) (eta - s)^p sqrt(s (2 - s)) ds for p = 1/2
#: (the flow) and p = 1 (the flow times the speed), so that for any tilt
#: int_0^h (h - z)^p w(z) dz = 2 r b^(p + 1) F_p(h / b).
_ETA = np.geomspace(1e-9, 1e4, 1200)


def _tabulate(power: float) -> np.ndarray:
    nodes, weights = np.polynomial.legendre.leggauss(200)
    t = (nodes + 1.0) / 2.0  # s = m t^2 on [0, m]: the sqrt at s = 0 is removed
    m = np.minimum(_ETA, 2.0)[:, None]
    s = m * t**2
    integrand = (np.maximum(_ETA[:, None] - s, 0.0)) ** power * np.sqrt(s * (2.0 - s)) * 2.0 * m * t
    return np.log((integrand @ weights) / 2.0)


_LOG_F = {0.5: _tabulate(0.5), 1.0: _tabulate(1.0)}

#: The heads (m) the reservoir's head is interpolated between: dense near the lip
HEADS = 0.03 * np.linspace(0.0, 1.0, 121) ** 2
LANDS_IN = 0.9  # the share of the poured volume that must land inside for "lands in the glass"


def full_volume() -> float:
    """The glass's inside (m^3)."""
    return math.pi * INNER_RADIUS**2 * INNER_HEIGHT


def volume_below_plane(tilt: np.ndarray | float, head: np.ndarray | float = 0.0) -> np.ndarray:
    """Volume (m^3) inside the glass below the horizontal plane ``head`` m (>= 0) above the
    lip, for a glass whose axis is ``tilt`` rad from vertical (broadcast together).

    Across the glass, at a distance u from the axis toward the lip, the plane stands at
    a(u) = base + head / |cos theta| - (r - u) |tan theta| along the axis, measured from
    the bottom (base = H) below 90 degrees, from the mouth (base = 0) past it; the
    volume is the integral of the chord 2 sqrt(r^2 - u^2) times a(u) clipped to [0, H],
    in closed form."""
    theta = np.abs(np.asarray(tilt, dtype=float))
    head = np.asarray(head, dtype=float)
    r, height = INNER_RADIUS, INNER_HEIGHT
    cos = np.where(np.abs(np.cos(theta)) < 1e-9, 1e-9, np.abs(np.cos(theta)))
    k = np.sin(theta) / cos
    top = np.where(theta <= math.pi / 2, height, 0.0) + head / cos  # a(r): the plane at the lip
    # a(u) = top - (r - u) k; zero at u0, the rim height H at u1
    u0 = np.clip(r - top / np.maximum(k, 1e-12), -r, r)
    u1 = np.clip(r - (top - height) / np.maximum(k, 1e-12), -r, r)

    def chord(u):  # the integral of 2 sqrt(r^2 - u^2) du
        return u * np.sqrt(np.maximum(r * r - u * u, 0.0)) + r * r * np.arcsin(np.clip(u / r, -1.0, 1.0))

    def moment(u):  # the integral of 2 u sqrt(r^2 - u^2) du
        return -(2.0 / 3.0) * np.maximum(r * r - u * u, 0.0) ** 1.5

    sloped = (top - r * k) * (chord(u1) - chord(u0)) + k * (moment(u1) - moment(u0))
    return np.maximum(sloped + height * (chord(r) - chord(u1)), 0.0)


def volume_below_lip(tilt: np.ndarray | float) -> np.ndarray:
    """Volume (m^3) inside the glass below the horizontal plane through the lip, for a
    glass whose axis is ``tilt`` rad from vertical (0: the whole glass; from 90 degrees: 0)."""
    return volume_below_plane(tilt, 0.0)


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


def crest_width(head: np.ndarray | float, tilt: np.ndarray | float) -> np.ndarray:
    """The width (m) of the mouth's section ``head`` m above the lip, for a glass tilted
    ``tilt`` rad: the mouth seen along the pour is an ellipse of half-width r and
    half-height b = r sin(tilt)."""
    b = INNER_RADIUS * np.maximum(np.abs(np.sin(np.asarray(tilt, dtype=float))), 1e-9)
    z = np.clip(np.asarray(head, dtype=float) / b, 0.0, 2.0)
    return 2.0 * INNER_RADIUS * np.sqrt(z * (2.0 - z))


def _crest(head: np.ndarray | float, tilt: np.ndarray | float, power: float) -> np.ndarray:
    """int_0^h (h - z)^power w(z) dz (the kernel of the weir's flow and speed), from the table ``_LOG_F``."""
    b = INNER_RADIUS * np.maximum(np.abs(np.sin(np.asarray(tilt, dtype=float))), 1e-9)
    eta = np.maximum(np.asarray(head, dtype=float), 0.0) / b
    table = np.exp(np.interp(np.log(np.maximum(eta, _ETA[0])), np.log(_ETA), _LOG_F[power]))
    return np.where(eta > 0.0, 2.0 * INNER_RADIUS * b ** (power + 1.0) * table, 0.0)


def weir_flow(head: np.ndarray | float, tilt: np.ndarray | float) -> np.ndarray:
    """The flow (m^3/s) over the lip for a surface ``head`` m above it, the glass tilted
    ``tilt`` rad: Q = C_d sqrt(2 g) int_0^h sqrt(h - z) w(z) dz."""
    return DISCHARGE_COEFFICIENT * math.sqrt(2 * GRAVITY) * _crest(head, tilt, 0.5)


def weir_speed(head: np.ndarray | float, tilt: np.ndarray | float) -> np.ndarray:
    """The flux-weighted mean exit speed (m/s) across the crest: sqrt(2 g (h - z))
    weighted by the flow through each height z."""
    flux = _crest(head, tilt, 0.5)
    return math.sqrt(2 * GRAVITY) * _crest(head, tilt, 1.0) / np.maximum(flux, 1e-300)


def head_for_flow(flow: np.ndarray | float, tilt: np.ndarray | float) -> np.ndarray:
    """The head (m, up to 0.1) above the lip at which the weir passes ``flow`` (m^3/s) for
    a glass tilted ``tilt`` rad (bisection: the flow rises with the head)."""
    flow, tilt = np.broadcast_arrays(np.asarray(flow, dtype=float), np.asarray(tilt, dtype=float))
    low, high = np.zeros(flow.shape), np.full(flow.shape, 0.1)
    for _ in range(60):
        mid = 0.5 * (low + high)
        below = weir_flow(mid, tilt) < flow
        low, high = np.where(below, mid, low), np.where(below, high, mid)
    return 0.5 * (low + high)


def drain(times: np.ndarray, tilt: np.ndarray, water: float) -> tuple[np.ndarray, np.ndarray]:
    """The reservoir over a pour sampled at ``times`` (s) with the glass at ``tilt`` (rad):
    from ``water`` m^3, each sample's water W stands at the head h where
    volume_below_plane(tilt, h) = W (interpolated on ``HEADS``), and drains at
    weir_flow(h) until the next sample (never below what the glass holds under the lip).
    Returns the water in the glass at each sample (n,) and the head (m) that drains it
    until the next (n,)."""
    tilt = np.asarray(tilt, dtype=float)
    held = volume_below_plane(tilt[:, None], HEADS)  # (n, heads), rising with the head
    flows = weir_flow(np.broadcast_to(HEADS, held.shape), tilt[:, None])
    steps = np.r_[np.diff(times), 0.0]
    left, heads = np.empty(len(times)), np.zeros(len(times))
    for i in range(len(times)):
        left[i] = water
        if water > held[i, 0]:
            heads[i] = np.interp(water, held[i], HEADS)
            water = max(held[i, 0], water - float(np.interp(heads[i], HEADS, flows[i])) * steps[i])
    return left, heads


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


def sheet_inside(landing: np.ndarray, width: np.ndarray, target: tuple[float, float]) -> np.ndarray:
    """The share (...) of sheets crossing the target rim's plane at ``landing`` (..., >= 2),
    each ``width`` m wide along world y with its water spread evenly, that is inside the
    opening: the length of the sheet's line within the opening's circle over its width (a
    sheet of no width: 1 or 0, as :func:`inside_opening`)."""
    landing = np.asarray(landing, dtype=float)
    dx, dy = landing[..., 0] - target[0], landing[..., 1] - target[1]
    half_chord = np.sqrt(np.maximum(INNER_RADIUS**2 - dx * dx, 0.0))
    half = np.asarray(width, dtype=float) / 2.0
    overlap = np.clip(np.minimum(dy + half, half_chord) - np.maximum(dy - half, -half_chord), 0.0, None)
    point = (np.hypot(dx, dy) < INNER_RADIUS).astype(float)
    return np.where(half > 1e-9, overlap / np.maximum(2.0 * half, 1e-12), point)


def stream_points(lip: np.ndarray, velocity: np.ndarray, floor: float, count: int = 12) -> np.ndarray:
    """(count, 3) points along one stream from ``lip`` down to the height ``floor``, evenly in time."""
    t = np.linspace(0.0, float(fall_time(lip[2] - floor, velocity[2])), count)[:, None]
    return np.asarray(lip) + velocity * t + 0.5 * np.array([0.0, 0.0, -GRAVITY]) * t**2


@dataclass(frozen=True)
class PourWater:
    """The water over a pour's n time samples (s): what is left in the source glass (m^3),
    the head above the lip (m), the flow over it (m^3/s), the exit speed (m/s) and
    velocity, the sheet's width (m), where each moment's water crosses the target rim's
    plane (the sheet's middle), and the share of it inside the opening."""

    times: np.ndarray
    remaining: np.ndarray
    head: np.ndarray
    flow: np.ndarray
    speed: np.ndarray
    velocity: np.ndarray  # (n, 3)
    lips: np.ndarray  # (n, 3)
    landing: np.ndarray  # (n, 3)
    width: np.ndarray  # (n,) m
    inside: np.ndarray  # (n,) the share of each sample's sheet inside the opening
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
        return float(self.poured @ self.inside / total) if total > 0 else 0.0

    @property
    def in_target(self) -> np.ndarray:
        """Volume (m^3) in the target glass after each sample."""
        return np.cumsum(self.inside * self.poured)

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
    tilt = tilt_of(axes)
    remaining, head = drain(times, tilt, fill * full_volume())
    poured = np.r_[0.0, -np.diff(remaining)]  # what leaves between the previous sample and this one
    head = np.r_[0.0, head[:-1]]  # the head that drove it
    flow = poured / np.r_[np.inf, np.maximum(np.diff(times), 1e-12)]
    before = np.r_[tilt[0], tilt[:-1]]
    speed = np.where(poured > 0, weir_speed(head, before), 0.0)
    width = np.where(poured > 0, crest_width(head, before), 0.0)
    velocity = speed[:, None] * exit_direction(axes)
    landing = rim_crossings(np.asarray(lips, dtype=float), velocity, rim_height)
    inside = sheet_inside(landing, width, target)
    return PourWater(times, remaining, head, flow, speed, velocity, np.asarray(lips, dtype=float), landing, width,
                     inside, poured, target)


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
