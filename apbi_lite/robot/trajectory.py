"""The pour as the arm carries it out: from the APBI policy to joint angles over time.

The convention (section 5.1 leaves it open; this is the one drawn in the scene):

- The world is the robot's base-plate frame, z up. The arm stands on a pedestal beside
  the table, whose top is ``Layout.table_height`` (0.25 m) above the base plate, so the
  shoulder is 0.1 m above the table: low grasps from a base on the table top itself
  left joint 6 at its stop. The two glasses stand on the table, the target glass at
  ``Layout.target`` and the full one at ``Layout.source``.
- The policy (x, y, z) in mm is the position of the pouring glass's **lip** (the rim
  point the water leaves from) in the **policy frame**: world-aligned axes, origin at
  the corner (smallest x, smallest y) of the square the target glass's footprint fills,
  at the height of its rim. The task's range box (0..150, 0..300, 0..150 mm) thus
  starts at the target glass and the glass's axis stands at policy (R, R) = (40, 40) mm:
  a lip at the demonstrator's (about 39, 42, 40) mm hangs over the opening's centre,
  4 cm above the rim.
- The hand grasps the glass from the side, approaching along world +y, and pours by
  turning the glass about that approach axis (through the grasp point), so that the
  lip leads toward ``Layout.pour_toward`` (-1: toward the robot, along -x).

The motion, as a list of glass poses interpolated between key poses: reach (the hand
comes in along the approach), grasp (the fingers close), lift, carry (to the upright
glass above the pour point), tilt (past 90 degrees, to ``Layout.hold_tilt_deg``), pour
(hold while the water runs), tilt back, return, set down, release, retreat. Every
waypoint's flange pose is solved by IK warm-started from the previous waypoint; several
start configurations are tracked as one batch and the smoothest complete track is kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from apbi_lite.errors import InputError
from apbi_lite.robot.kinematics import (
    inverse_kinematics,
    link_poses,
    on_one_torch_thread,
    pose_errors,
    within_limits,
)
from apbi_lite.robot.model import (
    GLASS_HEIGHT,
    GLASS_LINK,
    GLASS_RADIUS,
    JOINT_LIMITS,
    SHOULDER_LINK,
    fixed_offset,
    grasp_closure,
)
from apbi_lite.robot.water import Outcome, outcome

MAX_JOINT_STEP = math.radians(5.0)  # between consecutive waypoints
POLICY_AXES = ("x", "y", "z")


class UnreachablePoseError(InputError):
    """A pose the pour needs has no in-limit IK solution within 1 mm and 1 degree."""


@dataclass(frozen=True)
class Layout:
    """Where things stand and how the arm moves (metres, degrees, seconds)."""

    target: tuple[float, float] = (0.55, 0.10)
    source: tuple[float, float] = (0.55, -0.20)
    table_height: float = 0.25
    pour_toward: int = -1
    hold_tilt_deg: float = 115.0
    reach_back: float = 0.10  # how far back along the approach the hand starts and ends
    clearance: float = 0.02  # glass bottom above the target rim while carried
    linear_step: float = 0.015  # waypoint spacing along straight moves
    tilt_step_deg: float = 4.0  # waypoint spacing while tilting (mostly joints 5 and 7, with some of 2 and 3)
    linear_speed: float = 0.2  # m/s
    tilt_speed_deg: float = 90.0  # deg/s
    grip_time: float = 0.5
    pour_time: float = 2.0

    @property
    def rim_height(self) -> float:
        return self.table_height + GLASS_HEIGHT

    def policy_origin(self) -> np.ndarray:
        """World position of the policy frame's origin (policy (0, 0, 0) mm)."""
        return np.array([self.target[0] - GLASS_RADIUS, self.target[1] - GLASS_RADIUS, self.rim_height])

    def lip_target(self, policy: dict[str, float]) -> np.ndarray:
        """World position (m) where the policy puts the lip."""
        return self.policy_origin() + np.array([policy[a] for a in POLICY_AXES]) / 1000.0

    def glass_rotation(self, tilt: float) -> np.ndarray:
        """Orientation of the grasped glass turned ``tilt`` rad about the approach (world +y)
        from upright; columns: glass x (back to the wrist), y, z (the glass axis)."""
        c, s = math.cos(tilt), math.sin(tilt)
        about_y = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
        return about_y @ np.column_stack([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])

    def lip_offset(self) -> np.ndarray:
        """The lip in the glass frame: on the rim, on the side the glass pours toward."""
        return np.array([0.0, self.pour_toward * GLASS_RADIUS, GLASS_HEIGHT / 2])

    @property
    def hold_tilt(self) -> float:
        return self.pour_toward * math.radians(self.hold_tilt_deg)

    def glass_pose(self, centre: np.ndarray, tilt: float) -> np.ndarray:
        pose = np.eye(4)
        pose[:3, :3] = self.glass_rotation(tilt)
        pose[:3, 3] = centre
        return pose


@dataclass(frozen=True)
class _Key:
    """One key pose: glass centre (world), tilt (rad), hand back-off along the approach
    (m), finger closure, and the phase that ends here."""

    centre: np.ndarray
    tilt: float
    back: float
    closure: float
    phase: str
    duration: float | None = None  # fixed duration (s); else from the move's length


def _key_poses(layout: Layout, lip: np.ndarray) -> list[_Key]:
    grip = grasp_closure()
    start = np.array([*layout.source, layout.table_height + GLASS_HEIGHT / 2])
    pour_centre = lip - layout.glass_rotation(layout.hold_tilt) @ layout.lip_offset()
    carry_z = max(pour_centre[2], layout.rim_height + layout.clearance + GLASS_HEIGHT / 2)
    lifted = start + [0.0, 0.0, carry_z - start[2]]
    tilt = layout.hold_tilt
    return [
        _Key(start, 0.0, layout.reach_back, 0.0, "start"),
        _Key(start, 0.0, 0.0, 0.0, "reach"),
        _Key(start, 0.0, 0.0, grip, "grasp", layout.grip_time),
        _Key(lifted, 0.0, 0.0, grip, "lift"),
        _Key(pour_centre, 0.0, 0.0, grip, "carry"),
        _Key(pour_centre, tilt, 0.0, grip, "tilt"),
        _Key(pour_centre, tilt, 0.0, grip, "pour", layout.pour_time),
        _Key(pour_centre, 0.0, 0.0, grip, "tilt back"),
        _Key(lifted, 0.0, 0.0, grip, "return"),
        _Key(start, 0.0, 0.0, grip, "set down"),
        _Key(start, 0.0, 0.0, 0.0, "release", layout.grip_time),
        _Key(start, 0.0, layout.reach_back, 0.0, "retreat"),
    ]


@dataclass
class Waypoints:
    """The planned motion, one row per waypoint (world frame)."""

    times: np.ndarray  # (n,) s
    phases: list[str]
    glass_centres: np.ndarray  # (n, 3)
    tilts: np.ndarray  # (n,) rad
    backs: np.ndarray  # (n,) m
    closures: np.ndarray  # (n,)
    poured: np.ndarray  # (n,) fraction of the water poured so far


def plan_waypoints(layout: Layout, lip: np.ndarray) -> Waypoints:
    """Interpolate the key poses into waypoints no further apart than the layout's steps."""
    keys = _key_poses(layout, lip)
    rows: list[tuple] = [(0.0, keys[0].phase, keys[0].centre, keys[0].tilt, keys[0].back, keys[0].closure, 0.0)]
    time, poured = 0.0, 0.0
    for before, after in zip(keys, keys[1:]):
        distance = max(float(np.linalg.norm(after.centre - before.centre)), abs(after.back - before.back))
        turn = abs(after.tilt - before.tilt)
        steps = max(1, math.ceil(distance / layout.linear_step), math.ceil(turn / math.radians(layout.tilt_step_deg)))
        duration = after.duration or max(distance / layout.linear_speed, math.degrees(turn) / layout.tilt_speed_deg)
        for s in np.arange(1, steps + 1) / steps:
            fraction = poured + s if after.phase == "pour" else poured
            rows.append((time + s * duration, after.phase, before.centre + s * (after.centre - before.centre),
                         before.tilt + s * (after.tilt - before.tilt), before.back + s * (after.back - before.back),
                         before.closure + s * (after.closure - before.closure), fraction))
        time += duration
        poured = rows[-1][-1]
    times, phases, centres, tilts, backs, closures, fractions = zip(*rows)
    return Waypoints(np.array(times), list(phases), np.array(centres), np.array(tilts), np.array(backs),
                     np.array(closures), np.array(fractions))


def shoulder_from_world() -> np.ndarray:
    """The 4x4 transform taking world (base-plate) coordinates to DH frame 0."""
    return np.linalg.inv(fixed_offset(SHOULDER_LINK))


def flange_targets(layout: Layout, waypoints: Waypoints) -> np.ndarray:
    """(n, 4, 4) flange poses in DH frame 0 that put the glass (or, backed off, the hand)
    where each waypoint wants it."""
    flange_from_glass = np.linalg.inv(fixed_offset(GLASS_LINK))
    poses = []
    for centre, tilt, back in zip(waypoints.glass_centres, waypoints.tilts, waypoints.backs):
        backoff = np.eye(4)
        backoff[2, 3] = -back
        poses.append(shoulder_from_world() @ layout.glass_pose(centre, tilt) @ flange_from_glass @ backoff)
    return np.array(poses)


@dataclass
class PourTrajectory:
    """A solved pour: waypoints, joint angles, their errors, and where the water lands."""

    policy: dict[str, float]
    layout: Layout
    waypoints: Waypoints
    q: np.ndarray  # (n, 7) rad
    position_error: np.ndarray  # (n,) m
    rotation_error: np.ndarray  # (n,) rad
    lip: np.ndarray  # world position of the lip while pouring, from the solved joint angles
    glass_axis: np.ndarray  # the glass axis while pouring, from the solved joint angles
    outcome: Outcome

    @property
    def max_joint_step(self) -> float:
        return float(np.max(np.abs(np.diff(self.q, axis=0)))) if len(self.q) > 1 else 0.0

    @property
    def within_limits(self) -> bool:
        return bool(np.all(within_limits(self.q)))

    def summary(self) -> dict:
        """The JSON-ready figures ``apbi-lite pour --json`` prints."""
        return {
            "policy": dict(self.policy),
            "waypoints": int(len(self.q)),
            "duration_s": float(self.waypoints.times[-1]),
            "max_position_error_mm": float(self.position_error.max() * 1000),
            "max_rotation_error_deg": float(np.degrees(self.rotation_error.max())),
            "max_joint_step_deg": math.degrees(self.max_joint_step),
            "within_limits": self.within_limits,
            "lip_mm": [float(v) for v in (self.lip - self.layout.policy_origin()) * 1000],
            **self.outcome.to_dict(),
        }


def check_policy(policy: dict[str, float]) -> dict[str, float]:
    """The policy as {x, y, z} floats in mm, or InputError naming what is wrong."""
    if not isinstance(policy, dict) or set(policy) != set(POLICY_AXES):
        raise InputError("policy", f"the pour needs a position with exactly the axes x, y, z (mm), got {policy!r}")
    try:
        values = {a: float(policy[a]) for a in POLICY_AXES}
    except (TypeError, ValueError):
        raise InputError("policy", f"x, y and z must be numbers (mm), got {policy!r}") from None
    if not all(math.isfinite(v) for v in values.values()):
        raise InputError("policy", f"x, y and z must be finite, got {policy!r}")
    return values


def _describe(pose: np.ndarray) -> str:
    world = fixed_offset(SHOULDER_LINK) @ pose
    return "flange at ({:.3f}, {:.3f}, {:.3f}) m in the base frame".format(*world[:3, 3])


@on_one_torch_thread
def plan_pour(policy: dict[str, float], layout: Layout = Layout(), *, starts: int = 6, seed: int = 0) -> PourTrajectory:
    """Solve the whole pour for ``policy`` (lip position in mm, policy frame).

    Raises :class:`UnreachablePoseError` if the pour pose itself, or any waypoint on every
    tracked start, has no in-limit solution within 1 mm and 1 degree, or if no track keeps
    every joint step within 5 degrees; the message names the pose and the miss.
    """
    policy = check_policy(policy)
    lip = layout.lip_target(policy)
    waypoints = plan_waypoints(layout, lip)
    targets = flange_targets(layout, waypoints)

    pour_index = waypoints.phases.index("pour")
    _, reachable = inverse_kinematics(targets[pour_index], seed=seed)
    if not reachable:
        best, _ = inverse_kinematics(targets[pour_index], seed=seed, restarts=60)
        position, rotation = pose_errors(best, targets[pour_index])
        raise UnreachablePoseError(
            "policy",
            f"the pour pose for lip ({policy['x']:g}, {policy['y']:g}, {policy['z']:g}) mm "
            f"({_describe(targets[pour_index])}) is out of reach: the best in-limit IK solution misses it by "
            f"{position * 1000:.1f} mm and {math.degrees(rotation):.1f} deg",
        )

    tracks, reached = _track(targets, starts, seed)
    complete = reached == len(targets)
    if not complete.any():
        furthest = int(np.argmax(reached))
        index = int(reached[furthest])
        position, rotation = pose_errors(tracks[furthest, index], targets[index])
        step = math.degrees(np.max(np.abs(tracks[furthest, index] - tracks[furthest, index - 1])))
        raise UnreachablePoseError(
            "policy",
            f"lip ({policy['x']:g}, {policy['y']:g}, {policy['z']:g}) mm: none of {len(tracks)} tracks gets through; "
            f"the furthest stops at waypoint {index} ({waypoints.phases[index]}, {_describe(targets[index])}), "
            f"missing it by {position * 1000:.1f} mm and {math.degrees(rotation):.1f} deg "
            f"after a {step:.1f} deg joint step",
        )
    steps = np.max(np.abs(np.diff(tracks, axis=1)), axis=(1, 2))
    q = tracks[int(np.argmin(np.where(complete, steps, np.inf)))]
    position, rotation = pose_errors(q, targets)
    glass = link_poses(q[pour_index])[GLASS_LINK]
    lip_reached = (glass @ np.append(layout.lip_offset(), 1.0))[:3]
    axis = glass[:3, 2]
    return PourTrajectory(
        policy=policy, layout=layout, waypoints=waypoints, q=q, position_error=position, rotation_error=rotation,
        lip=lip_reached, glass_axis=axis,
        outcome=outcome(lip_reached, axis, np.array(layout.target), layout.rim_height),
    )


def _track(targets: np.ndarray, starts: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Track ``targets`` (n, 4, 4) from up to ``starts`` different solutions of the first
    one, each waypoint warm-started from the previous two (extrapolated), and once more from
    the previous one with more iterations if that fails. A track stops at the first
    waypoint it misses (1 mm, 1 degree) or reaches only by a joint step over 5 degrees. Returns the
    joint angles (k, n, 7) of the k tracks (NaN past where each stopped) and how many
    waypoints (k,) each got through."""
    rng = np.random.default_rng(seed)
    guesses = rng.uniform(JOINT_LIMITS[:, 0], JOINT_LIMITS[:, 1], (4 * starts, 7))
    first, ok = inverse_kinematics(np.broadcast_to(targets[0], (len(guesses), 4, 4)), guesses, restarts=1, rounds=1,
                                   max_iterations=40)
    if not ok.any():
        first, ok = inverse_kinematics(targets[0][None], seed=seed)
    first = first[ok][:starts]
    tracks = np.full((len(first), len(targets), 7), np.nan)
    tracks[:, 0] = first
    reached = np.ones(len(first), dtype=int)
    for i, target in enumerate(targets[1:], start=1):
        alive = np.flatnonzero(reached == i)
        if alive.size == 0:
            break
        previous = tracks[alive, i - 1]
        guess = previous if i == 1 else 2 * previous - tracks[alive, i - 2]  # carry on at the last step's pace
        q, converged = inverse_kinematics(np.broadcast_to(target, (alive.size, 4, 4)), guess, restarts=1, rounds=1)
        smooth = np.max(np.abs(q - previous), axis=1) <= MAX_JOINT_STEP
        stuck = ~(converged & smooth)
        if stuck.any():  # a second, longer try from where the track stands
            q[stuck], converged[stuck] = inverse_kinematics(np.broadcast_to(target, (int(stuck.sum()), 4, 4)),
                                                            previous[stuck], restarts=1, rounds=1, max_iterations=60)
            smooth = np.max(np.abs(q - previous), axis=1) <= MAX_JOINT_STEP
        tracks[alive, i] = q
        reached[alive[converged & smooth]] = i + 1
    return tracks, reached
