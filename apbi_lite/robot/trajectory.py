"""The pour as the arm carries it out: from the APBI policy to a timed, collision-checked
joint trajectory, and the water it pours.

The convention (section 5.1 leaves it open; this is the one drawn in the scene):

- The world is the robot's base-plate frame, z up. The arm stands on a pedestal beside
  the table; the table top is 0.05 m below the base plate (``Layout.table_height``), so
  the shoulder is 0.396 m above the table and the upper arm and elbow stay clear of it.
  The two glasses stand on the table, the target glass at ``Layout.target`` and the
  source glass, filled to ``Layout.fill`` of its height, at ``Layout.source``.
- The policy (x, y, z) in mm is the position of the pouring glass's **lip** (the rim
  point the water leaves from) in the **policy frame**: world-aligned axes, z = 0 at the
  target glass's rim. The demonstration is taken to be a pour that went in: the target
  glass stands where the demonstrator's stream lands (``Layout.target_in_policy``). A
  lip at the middle of the main sensor's ranges (Table 1: 39.5, 42, 39 mm), pouring at
  ``Layout.pour_rate_ml_s``, throws its stream ``Layout.throw`` (22 mm) along the pour
  before it falls through the rim's plane, so the target's axis stands at policy
  (17.5, 42) mm. (The paper names the sensors' frame but not where the glasses stand in
  it.)
- The hand grasps the glass from the side, approaching along world +y, and pours by
  turning the glass about an axis parallel to the approach **through the lip**, so that
  the lip stays at the policy point while the water runs, leading toward
  ``Layout.pour_toward`` (-1: toward the robot, along -x).

The motion, as glass poses interpolated between key poses, each phase from rest to rest:
reach, grasp, lift, carry (to just above the pour pose, already tilted to
``Layout.pre_tilt``, a few degrees short of where the water would spill), lower (the lip
to the policy point), tilt (about the lip, to ``Layout.hold_tilt_deg``), pour (hold),
tilt back, raise, return, set down, release, retreat. Every waypoint's flange pose is
solved by IK warm-started from the previous one; several start configurations are
tracked as one batch and the smoothest complete track kept; then a null-space term pulls
every waypoint toward one posture (:func:`centre_in_null_space`), so the same glass pose
gets the same joint angles at the start and the end. Each phase is timed within the
joint limits by toppra (:mod:`apbi_lite.robot.timing`), sampled at ``SAMPLE_RATE``, and
the samples are checked for clearance by FCL (:mod:`apbi_lite.robot.collision`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from apbi_lite.errors import InputError
from apbi_lite.robot.collision import Clearance, Obstacle, clearance, scene_obstacles
from apbi_lite.robot.kinematics import (
    forward_kinematics,
    inverse_kinematics,
    jacobian,
    link_poses,
    on_one_torch_thread,
    pose_error_vector,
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
from apbi_lite.robot.timing import ACCELERATION_LIMITS, VELOCITY_LIMITS, TimedPhase, time_phase
from apbi_lite.robot.water import (
    Outcome,
    PourWater,
    fall_time,
    full_volume,
    head_for_flow,
    outcome,
    pour_water,
    spill_tilt,
    tilt_of,
    water_held,
    weir_speed,
)
from apbi_lite.task import paper_task

MAX_JOINT_STEP = math.radians(5.0)  # between consecutive waypoints
MIN_CLEARANCE = 0.010  # m: to the table and the target glass, over the whole motion
SAMPLE_RATE = 100.0  # Hz: the timed trajectory's samples (clearance, water, JSON)
POLICY_AXES = ("x", "y", "z")
HELD_PHASES = ("lift", "carry", "lower", "tilt", "pour", "tilt back", "raise", "return", "set down")
LIFTED_PHASES = HELD_PHASES[1:-1]  # the held glass is clear of the table


def demonstration() -> np.ndarray:
    """The demonstrator's lip (mm, policy frame): the middle of the main sensor's ranges
    (Table 1)."""
    return paper_task().main_array().mean(axis=1)


class UnreachablePoseError(InputError):
    """A pose the pour needs has no in-limit IK solution within 1 mm and 1 degree."""


class CollisionError(InputError):
    """The planned pour comes closer than ``MIN_CLEARANCE`` to the table or the target glass."""


@dataclass(frozen=True)
class Layout:
    """Where things stand and how the arm moves (metres, degrees, seconds)."""

    target: tuple[float, float] = (0.50, 0.10)
    source: tuple[float, float] = (0.50, -0.20)
    table_height: float = -0.05  # the table top, relative to the base plate
    table_x: tuple[float, float] = (0.25, 1.05)
    table_y: tuple[float, float] = (-0.6, 0.6)
    fill: float = 0.25  # the source glass's water, as a fraction of its inner height
    pour_toward: int = -1
    pre_tilt_margin_deg: float = 5.0  # carried tilted this far short of the spill
    hold_tilt_deg: float = 90.0  # level: the water model has emptied the glass
    drain_tilt_deg: float = 2.0  # turned on past level, slowly, while held: the last of the water runs off
    reach_back: float = 0.10  # how far back along the approach the hand starts and ends
    clearance: float = 0.03  # glass bottom above the target rim while carried
    above: float = 0.05  # the pour pose is approached from this far above
    linear_step: float = 0.015  # waypoint spacing along straight moves
    tilt_step_deg: float = 4.0  # waypoint spacing while tilting
    pour_rate_ml_s: float = 25.0  # the flow the tilt may push over the lip (about a 5 mm head)
    grip_time: float = 0.5
    pour_time: float = 2.0  # held from level, turning on by ``drain_tilt_deg``

    @property
    def rim_height(self) -> float:
        return self.table_height + GLASS_HEIGHT

    @property
    def pre_tilt(self) -> float:
        """The tilt (rad, signed like ``hold_tilt``) the glass is carried at: just short of the spill."""
        return self.pour_toward * (spill_tilt(self.fill) - math.radians(self.pre_tilt_margin_deg))

    def obstacles(self) -> tuple[Obstacle, Obstacle]:
        return scene_obstacles(self.table_x, self.table_y, self.table_height, self.target)

    @property
    def throw(self) -> float:
        """How far (m) the stream carries along the pour from a lip at the demonstration's
        height to the rim's plane: the weir's flux-weighted exit speed at the head that
        passes the pour rate, for a glass of the layout's fill at its spill tilt (the
        project's reading of the demonstrator's steady pour), times the fall time. The
        demonstration is Table 1's main sensor's, whatever task a policy is solved for:
        the frame is the scene's, not the task's."""
        tilt = spill_tilt(self.fill)
        head = head_for_flow(self.pour_rate_ml_s * 1e-6, tilt)
        return float(weir_speed(head, tilt) * fall_time(demonstration()[2] / 1000.0, 0.0))

    def target_in_policy(self) -> np.ndarray:
        """The target glass's axis (x, y, mm) in the policy frame: where the demonstrator's
        stream falls through the rim's plane."""
        lip = demonstration()
        return np.array([lip[0] + self.pour_toward * self.throw * 1000.0, lip[1]])

    def policy_origin(self) -> np.ndarray:
        """World position of the policy frame's origin (policy (0, 0, 0) mm)."""
        axis = self.target_in_policy() / 1000.0
        return np.array([self.target[0] - axis[0], self.target[1] - axis[1], self.rim_height])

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

    def lip_of(self, glass: np.ndarray) -> np.ndarray:
        """The lip's world position (..., 3) for glass poses ``glass`` (..., 4, 4)."""
        return (glass @ np.append(self.lip_offset(), 1.0))[..., :3]

    @property
    def hold_tilt(self) -> float:
        return self.pour_toward * math.radians(self.hold_tilt_deg)

    def centre_for_lip(self, lip: np.ndarray, tilt: float) -> np.ndarray:
        """The glass centre that puts the lip at ``lip`` with the glass tilted ``tilt``."""
        return lip - self.glass_rotation(tilt) @ self.lip_offset()

    def glass_pose(self, centre: np.ndarray, tilt: float) -> np.ndarray:
        pose = np.eye(4)
        pose[:3, :3] = self.glass_rotation(tilt)
        pose[:3, 3] = centre
        return pose


@dataclass(frozen=True)
class _Key:
    """One key pose: glass centre (world), tilt (rad), hand back-off along the approach
    (m), finger closure, the phase that ends here, a fixed duration (s) for phases the
    arm rests in, and the point the glass turns about on the way here (else it moves
    in a straight line)."""

    centre: np.ndarray
    tilt: float
    back: float
    closure: float
    phase: str
    duration: float = 0.0
    pivot: np.ndarray | None = None


def _key_poses(layout: Layout, lip: np.ndarray) -> list[_Key]:
    grip = grasp_closure()
    start = np.array([*layout.source, layout.table_height + GLASS_HEIGHT / 2])
    pre, hold = layout.pre_tilt, layout.hold_tilt
    at_lip = layout.centre_for_lip(lip, pre)
    over_lip = at_lip + [0.0, 0.0, layout.above]
    carry_z = max(over_lip[2], layout.rim_height + layout.clearance + GLASS_HEIGHT / 2)
    lifted = start + [0.0, 0.0, carry_z - start[2]]
    held = layout.centre_for_lip(lip, hold)
    drain = hold + layout.pour_toward * math.radians(layout.drain_tilt_deg)
    drained = layout.centre_for_lip(lip, drain)
    return [
        _Key(start, 0.0, layout.reach_back, 0.0, "start"),
        _Key(start, 0.0, 0.0, 0.0, "reach"),
        _Key(start, 0.0, 0.0, grip, "grasp", layout.grip_time),
        _Key(lifted, 0.0, 0.0, grip, "lift"),
        _Key(over_lip, pre, 0.0, grip, "carry"),
        _Key(at_lip, pre, 0.0, grip, "lower"),
        _Key(held, hold, 0.0, grip, "tilt", pivot=lip),
        _Key(drained, drain, 0.0, grip, "pour", layout.pour_time, pivot=lip),
        _Key(at_lip, pre, 0.0, grip, "tilt back", pivot=lip),
        _Key(over_lip, pre, 0.0, grip, "raise"),
        _Key(lifted, 0.0, 0.0, grip, "return"),
        _Key(start, 0.0, 0.0, grip, "set down"),
        _Key(start, 0.0, 0.0, 0.0, "release", layout.grip_time),
        _Key(start, 0.0, layout.reach_back, 0.0, "retreat"),
    ]


@dataclass
class Waypoints:
    """The planned motion, one row per IK waypoint (world frame); ``durations`` holds each
    phase's shortest allowed duration (s)."""

    phases: list[str]
    glass_centres: np.ndarray  # (n, 3)
    tilts: np.ndarray  # (n,) rad
    backs: np.ndarray  # (n,) m
    closures: np.ndarray  # (n,)
    durations: dict[str, float] = field(default_factory=dict)


def plan_waypoints(layout: Layout, lip: np.ndarray) -> Waypoints:
    """Interpolate the key poses into waypoints no further apart than the layout's steps;
    moves with a pivot turn the glass about it (the lip stays put)."""
    keys = _key_poses(layout, lip)
    rows: list[tuple] = [(keys[0].phase, keys[0].centre, keys[0].tilt, keys[0].back, keys[0].closure)]
    durations = {}
    for before, after in zip(keys, keys[1:]):
        distance = max(float(np.linalg.norm(after.centre - before.centre)), abs(after.back - before.back))
        turn = abs(after.tilt - before.tilt)
        steps = max(1, math.ceil(distance / layout.linear_step), math.ceil(turn / math.radians(layout.tilt_step_deg)))
        durations[after.phase] = after.duration
        for s in np.arange(1, steps + 1) / steps:
            tilt = before.tilt + s * (after.tilt - before.tilt)
            if after.pivot is not None:
                centre = layout.centre_for_lip(after.pivot, tilt)
            else:
                centre = before.centre + s * (after.centre - before.centre)
            rows.append((after.phase, centre, tilt, before.back + s * (after.back - before.back),
                         before.closure + s * (after.closure - before.closure)))
    phases, centres, tilts, backs, closures = zip(*rows)
    return Waypoints(list(phases), np.array(centres), np.array(tilts), np.array(backs), np.array(closures),
                     durations)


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
class Timed:
    """The timed trajectory sampled at ``SAMPLE_RATE``: times (s), joint positions,
    velocities and accelerations (n, 7), the phase, finger closure and hand back-off of
    each sample."""

    times: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    phases: list[str]
    closures: np.ndarray
    backs: np.ndarray
    phase_timings: list[tuple[str, TimedPhase]]

    @property
    def held(self) -> np.ndarray:
        return np.array([p in HELD_PHASES for p in self.phases])

    @property
    def lifted(self) -> np.ndarray:
        return np.array([p in LIFTED_PHASES for p in self.phases])


def poured_volume(q: np.ndarray, fill: float) -> np.ndarray:
    """The volume (m^3) a glass filled to ``fill`` has poured at its tilt when the arm
    holds it at joint angles ``q`` (m, 7) (by forward kinematics; the tilt's poured volume
    is what its rate limit bounds)."""
    glass = fixed_offset(SHOULDER_LINK)[:3, :3] @ forward_kinematics(q)[:, :3, :3] @ fixed_offset(GLASS_LINK)[:3, :3]
    return fill * full_volume() - water_held(tilt_of(glass[:, :, 2]), fill)


def time_waypoints(waypoints: Waypoints, q: np.ndarray, layout: Layout) -> Timed:
    """Time every phase of the waypoints' joint path ``q`` (n, 7) rest to rest and sample
    the whole at ``SAMPLE_RATE``. While the glass tilts toward the pour, the volume the
    tilt brings over the lip (:func:`~apbi_lite.robot.water.volume_below_lip`) is held
    to ``layout.pour_rate_ml_s``."""
    phases = waypoints.phases
    order = list(dict.fromkeys(phases[1:]))
    rows_t, rows = [], []
    timings = []
    clock = 0.0
    for phase in order:
        idx = [i for i, p in enumerate(phases) if p == phase]
        span = [idx[0] - 1, *idx]  # from where the previous phase left off
        poured = partial(poured_volume, fill=layout.fill) if phase == "tilt" else None
        try:
            timed = time_phase(q[span], waypoints.durations.get(phase, 0.0), quantity=poured,
                               rate=layout.pour_rate_ml_s * 1e-6)
        except RuntimeError as exc:
            raise RuntimeError(f"{exc} (the {phase} phase)") from None
        timings.append((phase, timed))
        count = max(1, math.ceil(timed.duration * SAMPLE_RATE))
        local = np.arange(count) * (timed.duration / count)  # evenly, at least SAMPLE_RATE, no sliver at the end
        fraction = local / timed.duration if timed.duration > 0 else np.zeros_like(local)
        closure = np.interp(fraction, [0.0, 1.0], waypoints.closures[[span[0], span[-1]]])
        back = np.interp(fraction, [0.0, 1.0], waypoints.backs[[span[0], span[-1]]])
        rows_t.append(clock + local)
        rows.append((timed.evaluate(local), timed.evaluate(local, 1), timed.evaluate(local, 2), [phase] * len(local),
                     closure, back))
        clock += timed.duration
    last = timings[-1][1]
    end = np.array([last.duration])
    rows_t.append(np.array([clock]))
    rows.append((last.evaluate(end), last.evaluate(end, 1), last.evaluate(end, 2), [order[-1]],
                 waypoints.closures[-1:], waypoints.backs[-1:]))
    qs, qds, qdds, labels, closures, backs = zip(*rows)
    return Timed(np.concatenate(rows_t), np.concatenate(qs), np.concatenate(qds), np.concatenate(qdds),
                 [p for chunk in labels for p in chunk], np.concatenate(closures), np.concatenate(backs), timings)


@dataclass
class PourTrajectory:
    """A solved pour: waypoints, their joint angles and errors, the timed trajectory, the
    clearance along it, the water (leaving the source glass's lip at every sample), and
    where it lands."""

    policy: dict[str, float]
    layout: Layout
    waypoints: Waypoints
    q: np.ndarray  # (n, 7) rad, one row per waypoint
    position_error: np.ndarray  # (n,) m
    rotation_error: np.ndarray  # (n,) rad
    timed: Timed
    link_world: dict[str, np.ndarray]  # every link's world pose at every timed sample
    clearance: Clearance
    water: PourWater  # with the lip at every timed sample, from the joint angles
    outcome: Outcome

    @property
    def lip(self) -> np.ndarray:
        """The lip at the start of the hold (the glass level), as the arm puts it."""
        return self.water.lips[self.timed.phases.index("pour")]

    @property
    def max_joint_step(self) -> float:
        return float(np.max(np.abs(np.diff(self.q, axis=0)))) if len(self.q) > 1 else 0.0

    @property
    def within_limits(self) -> bool:
        return bool(np.all(within_limits(self.q)) and np.all(within_limits(self.timed.q)))

    def summary(self) -> dict:
        """The JSON-ready figures ``apbi-lite pour --json`` prints."""
        layout = self.layout
        worst = self.clearance.worst
        return {
            "policy": dict(self.policy),
            "waypoints": int(len(self.q)),
            "duration_s": float(self.timed.times[-1]),
            "max_position_error_mm": float(self.position_error.max() * 1000),
            "max_rotation_error_deg": float(np.degrees(self.rotation_error.max())),
            "max_joint_step_deg": math.degrees(self.max_joint_step),
            "within_limits": self.within_limits,
            "lip_mm": [float(v) for v in (self.lip - layout.policy_origin()) * 1000],
            **self.outcome.to_dict(),
            "joint_trajectory": [[float(v) for v in row] for row in self.timed.q],
            "times_s": [float(t) for t in self.timed.times],
            "velocity_limits_rad_s": [float(v) for v in VELOCITY_LIMITS],
            "acceleration_limits_rad_s2": [float(v) for v in ACCELERATION_LIMITS],
            "max_speed_share": float(np.max(np.abs(self.timed.qd) / VELOCITY_LIMITS)),
            "max_acceleration_share": float(np.max(np.abs(self.timed.qdd) / ACCELERATION_LIMITS)),
            "scene": scene_summary(layout),
            "min_clearance_mm": self.clearance.min_mm,
            "min_clearance_between": [self.clearance.part[worst], self.clearance.obstacle[worst]],
            "poured_ml": self.water.poured_volume * 1e6,
            "max_stream_speed_m_s": float(self.water.speed.max()),
        }


def scene_summary(layout: Layout) -> dict:
    """The table and both glasses in the URDF's root frame (m)."""
    glass = {"radius": GLASS_RADIUS, "height": GLASS_HEIGHT}
    return {
        "table": {"top_z": layout.table_height, "x": list(layout.table_x), "y": list(layout.table_y)},
        "target_glass": {"center": [*layout.target, layout.table_height], **glass},
        "source_glass": {"center": [*layout.source, layout.table_height], **glass, "fill": layout.fill},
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


def _name(policy: dict[str, float]) -> str:
    return f"lip ({policy['x']:g}, {policy['y']:g}, {policy['z']:g}) mm"


def glass_clearance(layout: Layout, waypoints: Waypoints) -> Clearance:
    """The held glass alone at every waypoint, as planned (no IK): against the target
    glass while held, and the table while lifted. A pour point in or on the table, or in
    the target glass, is found here, before IK or timing could fail on it."""
    poses = np.array([layout.glass_pose(c, t) for c, t in zip(waypoints.glass_centres, waypoints.tilts)])
    held = np.array([p in HELD_PHASES for p in waypoints.phases])
    lifted = np.array([p in LIFTED_PHASES for p in waypoints.phases])
    return clearance({GLASS_LINK: poses}, held, lifted, layout.obstacles())


def _refuse_collision(policy: dict[str, float], found: Clearance, phases: list[str], unit: str,
                      times: np.ndarray | None = None) -> None:
    """Raise :class:`CollisionError` naming the part and the obstacle if ``found`` (per
    waypoint or timed sample) comes closer than ``MIN_CLEARANCE`` anywhere."""
    if found.min_mm >= MIN_CLEARANCE * 1000:
        return
    worst = found.worst
    when = f"at {times[worst]:.2f} s" if times is not None else f"at {unit} {worst}"
    how = (f"comes within {found.min_mm:.1f} mm of" if found.min_mm >= 0
           else f"cuts {-found.min_mm:.1f} mm into")
    raise CollisionError(
        "policy",
        f"{_name(policy)}: the pour cannot be made collision-free: {when} ({phases[worst]}) the "
        f"{found.part[worst]} {how} the {found.obstacle[worst]} (at least {MIN_CLEARANCE * 1000:.0f} mm "
        f"clearance needed)",
    )


@on_one_torch_thread
def plan_pour(policy: dict[str, float], layout: Layout = Layout(), *, starts: int = 12,
              seed: int = 0) -> PourTrajectory:
    """Solve, time and check the whole pour for ``policy`` (lip position in mm, policy frame).

    Raises :class:`CollisionError` if the planned glass poses themselves (before any IK)
    come closer than ``MIN_CLEARANCE`` to the table or the target glass, or the motion
    does; :class:`UnreachablePoseError` if the pour pose itself, or any waypoint on every
    tracked start, has no in-limit solution within 1 mm and 1 degree, or if no track keeps
    every joint step within 5 degrees. Each message names the pose and what is in the
    way; a pour that cannot clear is reported as a collision, never as a timing failure.
    """
    policy = check_policy(policy)
    lip = layout.lip_target(policy)
    waypoints = plan_waypoints(layout, lip)
    _refuse_collision(policy, glass_clearance(layout, waypoints), waypoints.phases, "waypoint")
    targets = flange_targets(layout, waypoints)

    pour_index = waypoints.phases.index("pour")
    _, reachable = inverse_kinematics(targets[pour_index], seed=seed)
    if not reachable:
        best, _ = inverse_kinematics(targets[pour_index], seed=seed, restarts=60)
        position, rotation = pose_errors(best, targets[pour_index])
        raise UnreachablePoseError(
            "policy",
            f"the pour pose for {_name(policy)} ({_describe(targets[pour_index])}) is out of reach: the best "
            f"in-limit IK solution misses it by {position * 1000:.1f} mm and {math.degrees(rotation):.1f} deg",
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
            f"{_name(policy)}: none of {len(tracks)} tracks gets through; "
            f"the furthest stops at waypoint {index} ({waypoints.phases[index]}, {_describe(targets[index])}), "
            f"missing it by {position * 1000:.1f} mm and {math.degrees(rotation):.1f} deg "
            f"after a {step:.1f} deg joint step",
        )
    steps = np.max(np.abs(np.diff(tracks, axis=1)), axis=(1, 2))
    q = tracks[int(np.argmin(np.where(complete, steps, np.inf)))]
    centred = centre_in_null_space(q, targets, rest=q[0])
    smooth = np.max(np.abs(np.diff(centred, axis=0))) <= MAX_JOINT_STEP
    position, rotation = pose_errors(centred, targets)
    if smooth and np.all(within_limits(centred)) and position.max() < 1e-3 and rotation.max() < math.radians(1):
        q = centred
    position, rotation = pose_errors(q, targets)

    timed, link_world, water = _time_and_pour(policy, layout, waypoints, q)
    found = clearance(link_world, timed.held, timed.lifted, layout.obstacles())
    _refuse_collision(policy, found, timed.phases, "sample", timed.times)
    return PourTrajectory(
        policy=policy, layout=layout, waypoints=waypoints, q=q, position_error=position, rotation_error=rotation,
        timed=timed, link_world=link_world, clearance=found, water=water,
        outcome=outcome(water),
    )


def _time_and_pour(policy: dict[str, float], layout: Layout, waypoints: Waypoints, q: np.ndarray):
    """Time the joint path, place every link at every sample, and run the water model.
    Where toppra finds no timing, the waypoints are checked for clearance first: an arm
    that cannot clear is a collision (named), not a timing failure."""
    try:
        timed = time_waypoints(waypoints, q, layout)
    except RuntimeError as exc:
        held = np.array([p in HELD_PHASES for p in waypoints.phases])
        lifted = np.array([p in LIFTED_PHASES for p in waypoints.phases])
        found = clearance(link_poses(q, waypoints.closures), held, lifted, layout.obstacles())
        _refuse_collision(policy, found, waypoints.phases, "waypoint")
        raise UnreachablePoseError(
            "policy", f"{_name(policy)}: {exc}, though every waypoint is within the joint limits and at least "
                      f"{found.min_mm:.1f} mm clear of the table and the target glass") from None
    link_world = link_poses(timed.q, timed.closures)
    glass = link_world[GLASS_LINK]
    lips = layout.lip_of(glass)
    axes = glass[:, :3, 2]
    water = pour_water(timed.times, lips, axes, layout.fill, layout.target, layout.rim_height)
    return timed, link_world, water


def centre_in_null_space(q: np.ndarray, targets: np.ndarray, rest: np.ndarray, *, iterations: int = 40,
                         gain: float = 0.3, damping: float = 1e-3) -> np.ndarray:
    """Pull every configuration of ``q`` (n, 7) toward the posture ``rest`` (7,) without
    moving its flange off ``targets`` (n, 4, 4): repeated steps
    dq = J+ e + (I - J+ J) gain (rest - q), the damped pseudo-inverse step plus the part of
    a pull toward ``rest`` that the flange does not feel (the arm's null space, one
    dimension for 7 joints and a 6-D pose). Clipped to the joint limits."""
    q = np.array(q, dtype=float)
    for _ in range(iterations):
        jac = jacobian(q)
        pinv = np.swapaxes(jac, 1, 2) @ np.linalg.inv(jac @ np.swapaxes(jac, 1, 2) + damping**2 * np.eye(6))
        null = np.eye(7) - pinv @ jac
        error = pose_error_vector(q, targets)
        step = (pinv @ error[..., None])[..., 0] + (null @ (gain * (rest - q))[..., None])[..., 0]
        q = np.clip(q + step, JOINT_LIMITS[:, 0], JOINT_LIMITS[:, 1])
    return q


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
