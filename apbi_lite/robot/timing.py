"""Timing the pour: each phase's joint path timed within per-joint velocity and
acceleration limits by time-optimal path parameterisation (toppra), rest to rest, so the
phases join with no velocity jump.

The limits (rad/s, rad/s^2) are this project's conservative choice, not Barrett's: the
WAM manual's tables give positions, not rates. ``VELOCITY_LIMITS`` is half the 2.0 rad/s
the shipped URDF's ``<limit velocity>`` states for every joint (1.0 rad/s for joints 1-4,
1.5 rad/s for the lighter wrist joints 5-7); ``ACCELERATION_LIMITS`` is 2.0 rad/s^2 for
joints 1-4 and 4.0 rad/s^2 for 5-7. toppra meets them on its grid; between grid points a
path can overshoot by a few per cent, so each phase is then slowed uniformly (time
scaled) until its sampled velocity and acceleration are within the limits.

toppra is imported on first use.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

VELOCITY_LIMITS = np.array([1.0, 1.0, 1.0, 1.0, 1.5, 1.5, 1.5])  # rad/s
ACCELERATION_LIMITS = np.array([2.0, 2.0, 2.0, 2.0, 4.0, 4.0, 4.0])  # rad/s^2
VELOCITY_LIMITS.setflags(write=False)
ACCELERATION_LIMITS.setflags(write=False)
GRID_POINTS = 400  # toppra's grid along each phase's path
CHECK_SAMPLES = 4000  # samples per phase when checking the limits


TINY_MOVE = 1e-3  # rad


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
        values = np.asarray(self.trajectory(t / self.scale, order))  # type: ignore[operator]
        return values[:, :7] / self.scale**order  # without the ``extra`` coordinate, if any


def time_phase(q: np.ndarray, min_duration: float = 0.0, *, velocity_limits: np.ndarray = VELOCITY_LIMITS,
               acceleration_limits: np.ndarray = ACCELERATION_LIMITS, extra: np.ndarray | None = None,
               extra_rate: float = np.inf) -> TimedPhase:
    """Time the joint path through the waypoints ``q`` (k, 7), from rest to rest, as fast as
    the limits allow but no faster than ``min_duration`` seconds.

    ``extra`` (k,) is a quantity that changes along the path (the volume poured, m^3) whose
    rate must stay within ``extra_rate`` (m^3/s): it rides along as an eighth coordinate
    of the path, with that velocity limit and no acceleration limit to speak of."""
    import toppra
    import toppra.algorithm
    import toppra.constraint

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
    coordinates = q[keep]
    if extra is not None:
        coordinates = np.column_stack([coordinates, np.asarray(extra, dtype=float)[keep]])
        velocity_limits = np.r_[velocity_limits, extra_rate]
        acceleration_limits = np.r_[acceleration_limits, 1e3]
    q = q[keep]
    path = toppra.SplineInterpolator(s / s[-1], coordinates, bc_type="clamped")
    constraints = [toppra.constraint.JointVelocityConstraint(np.column_stack([-velocity_limits, velocity_limits])),
                   toppra.constraint.JointAccelerationConstraint(
                       np.column_stack([-acceleration_limits, acceleration_limits]))]
    instance = toppra.algorithm.TOPPRA(constraints, path, parametrizer="ParametrizeConstAccel",
                                       gridpoints=np.linspace(0.0, 1.0, GRID_POINTS))
    trajectory = instance.compute_trajectory(0.0, 0.0)
    if trajectory is None:
        raise RuntimeError("toppra finds no timing within the joint limits for this path")
    t = np.linspace(0.0, trajectory.duration, CHECK_SAMPLES)
    overshoot = max(1.0, float(np.max(np.abs(trajectory(t, 1)) / velocity_limits)),
                    float(np.sqrt(np.max(np.abs(trajectory(t, 2)) / acceleration_limits))))
    scale = max(overshoot * 1.001, min_duration / trajectory.duration)
    return TimedPhase(q, float(trajectory.duration * scale), trajectory, float(scale))

