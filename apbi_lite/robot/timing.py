"""Timing the pour: each phase's joint path timed within per-joint velocity and
acceleration limits by time-optimal path parameterisation (toppra), rest to rest, so the
phases join with no velocity jump. A phase may also carry a quantity that changes along
its path (the tilt's poured volume) whose rate is bounded: its exact derivative along the
path, sampled between toppra's grid points, bounds the path speed (:class:`RateLimit`).

The limits (rad/s, rad/s^2) are this project's **assumption**, not Barrett's figures, and
not shown to be conservative. What public sources say: the WAM User Manual's tables give
joint ranges, not rates; jhu-lcsr/barrett_model's ``models/components.urdf.xacro``
(commit 7944e13, the kinematics the shipped URDF follows) states ``<limit velocity="2.0">``
for all seven joints, a simulation model's value; the older RE2 joint macros left
commented out in the same file state 0.50 rad/s for the elbow and 0.20 rad/s for the
wrist; no public source found gives accelerations. ``VELOCITY_LIMITS`` takes 1.0 rad/s
for joints 1-4 and 1.5 rad/s for the wrist joints 5-7 (half and three quarters of that
2.0); ``ACCELERATION_LIMITS`` 2.0 rad/s^2 for joints 1-4 and 4.0 rad/s^2 for 5-7. A
real WAM's limits would retime the pour, and with it the flow over the lip.
toppra meets them on its grid; between grid points a
path can overshoot by a few per cent, so each phase is then slowed uniformly (time
scaled) until its sampled velocity and acceleration are within the limits.

toppra is imported on first use.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

VELOCITY_LIMITS = np.array([1.0, 1.0, 1.0, 1.0, 1.5, 1.5, 1.5])  # rad/s
ACCELERATION_LIMITS = np.array([2.0, 2.0, 2.0, 2.0, 4.0, 4.0, 4.0])  # rad/s^2
#: The public joint-rate figures found (rad/s), none of them Barrett's own: where each is stated.
PUBLISHED_VELOCITIES = (
    ("jhu-lcsr/barrett_model models/components.urdf.xacro (7944e13), every joint", 2.0),
    ("the same file's commented-out RE2 macros, the elbow (joint 4)", 0.50),
    ("the same file's commented-out RE2 macros, the wrist", 0.20),
)
VELOCITY_LIMITS.setflags(write=False)
ACCELERATION_LIMITS.setflags(write=False)
GRID_POINTS = 400  # toppra's grid along each phase's path
CHECK_SAMPLES = 4000  # samples per phase when checking the limits


TINY_MOVE = 1e-3  # rad
RATE_SAMPLES = 8  # samples of a rate-limited quantity per toppra grid interval


def rate_limit_bounds(s: np.ndarray, values: np.ndarray, limit: float) -> np.ndarray:
    """Upper bounds on the squared path speed (ds/dt)^2 at each of the n + 1 grid points,
    for a quantity ``values`` sampled at ``s`` (``RATE_SAMPLES`` points per grid interval,
    n * RATE_SAMPLES + 1 in all) whose rate must stay within ``limit``. The path speed at
    a grid point is held to what the steepest stretch of the two intervals beside it
    allows, so a kink between grid points (the spill's onset) cannot push the rate over."""
    slope = np.abs(np.diff(values) / np.diff(s)).reshape(-1, RATE_SAMPLES).max(axis=1)
    around = np.maximum(np.r_[slope, 0.0], np.r_[0.0, slope])
    return (limit / np.maximum(around, limit * 1e-4)) ** 2  # no tighter than 10^4 path lengths per second


class _Cubic:
    """The straight line a -> b in unit time, rest to rest: s(t) = 3t^2 - 2t^3."""

    def __init__(self, a: np.ndarray, b: np.ndarray):
        self.a, self.delta = a, b - a

    def shortest(self, velocity_limits: np.ndarray, acceleration_limits: np.ndarray) -> float:
        """The shortest duration within the limits: peak speed 1.5 d / T, acceleration 6 d / T^2."""
        d = np.abs(self.delta)
        return float(max(np.max(1.5 * d / velocity_limits), np.sqrt(np.max(6 * d / acceleration_limits))))

    def __call__(self, t: np.ndarray, order: int = 0) -> np.ndarray:
        t = np.asarray(t, dtype=float)[:, None]
        s = (3 * t**2 - 2 * t**3, 6 * t - 6 * t**2, 6 - 12 * t)[order]
        return (self.a if order == 0 else 0.0) + s * self.delta


@dataclass(frozen=True)
class TimedPhase:
    """One phase's path ``q`` (k, 7) timed rest to rest: ``duration`` s and ``evaluate``."""

    waypoints: np.ndarray
    duration: float
    trajectory: object | None  # toppra's spline trajectory (or a cubic for a tiny move; None: no move)
    scale: float  # time scale applied on top of toppra's timing (>= 1 slows it down)

    def evaluate(self, t: np.ndarray, order: int = 0) -> np.ndarray:
        """Joint positions (order 0), velocities (1) or accelerations (2), (len(t), 7), at
        times ``t`` (s) from the phase's start."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        if self.trajectory is None:
            return np.broadcast_to(self.waypoints[0] if order == 0 else np.zeros(7), (len(t), 7)).copy()
        return np.asarray(self.trajectory(t / self.scale, order)) / self.scale**order  # type: ignore[operator]


def time_phase(q: np.ndarray, min_duration: float = 0.0, *, velocity_limits: np.ndarray = VELOCITY_LIMITS,
               acceleration_limits: np.ndarray = ACCELERATION_LIMITS,
               quantity: Callable[[np.ndarray], np.ndarray] | None = None, rate: float = np.inf) -> TimedPhase:
    """Time the joint path through the waypoints ``q`` (k, 7), from rest to rest, as fast as
    the limits allow but no faster than ``min_duration`` seconds.

    ``quantity`` maps joint angles (m, 7) to a quantity that changes along the path (the
    volume poured, m^3) whose rate must stay within ``rate`` (units per second, positive
    and finite). A move under ``TINY_MOVE``, timed as one cubic, ignores it."""
    if quantity is not None and not 0.0 < rate < np.inf:
        raise ValueError(f"rate: must be positive and finite to limit a quantity, got {rate}")
    import toppra
    import toppra.algorithm
    import toppra.constraint
    from toppra.constraint.linear_constraint import LinearConstraint

    class RateLimit(LinearConstraint):
        """toppra's bound on the path speed that keeps ``quantity``'s rate within ``rate``."""

        def __init__(self):
            super().__init__()
            self.dof = 7

        def compute_constraint_params(self, path, gridpoints):
            fine = np.interp(np.arange((len(gridpoints) - 1) * RATE_SAMPLES + 1) / RATE_SAMPLES,
                             np.arange(len(gridpoints)), gridpoints)
            bounds = rate_limit_bounds(fine, quantity(path(fine)), rate)
            return None, None, None, None, None, None, np.column_stack([np.zeros_like(bounds), bounds])

    q = np.asarray(q, dtype=float)
    moves = np.max(np.abs(q - q[0]))
    if moves <= 1e-9:
        return TimedPhase(q, float(min_duration), None, 1.0)
    if moves < TINY_MOVE:  # a settling of a few micro-radians: too short a path for a spline
        line = _Cubic(q[0], q[-1])
        duration = max(line.shortest(velocity_limits, acceleration_limits), min_duration)
        return TimedPhase(q, duration, line, duration)
    # the path parameter: cumulative joint-space distance, so that repeated points (the
    # hand resting while the fingers close) do not make the spline stall
    step = np.linalg.norm(np.diff(q, axis=0), axis=1)
    keep = np.r_[True, step > 1e-9]
    s = np.r_[0.0, np.cumsum(step[step > 1e-9])]
    q = q[keep]
    path = toppra.SplineInterpolator(s / s[-1], q, bc_type="clamped")
    constraints = [toppra.constraint.JointVelocityConstraint(np.column_stack([-velocity_limits, velocity_limits])),
                   toppra.constraint.JointAccelerationConstraint(
                       np.column_stack([-acceleration_limits, acceleration_limits]))]
    if quantity is not None:
        constraints.append(RateLimit())
    instance = toppra.algorithm.TOPPRA(constraints, path, parametrizer="ParametrizeConstAccel",
                                       gridpoints=np.linspace(0.0, 1.0, GRID_POINTS))
    trajectory = instance.compute_trajectory(0.0, 0.0)
    if trajectory is None:
        raise RuntimeError("toppra's solver returns no timing for this path")
    t = np.linspace(0.0, trajectory.duration, CHECK_SAMPLES)
    overshoot = max(1.0, float(np.max(np.abs(trajectory(t, 1)) / velocity_limits)),
                    float(np.sqrt(np.max(np.abs(trajectory(t, 2)) / acceleration_limits))))
    scale = max(overshoot * 1.001, min_duration / trajectory.duration)
    return TimedPhase(q, float(trajectory.duration * scale), trajectory, float(scale))

