"""Forward and inverse kinematics of the WAM through pytorch-kinematics on the shipped URDF.

Poses are 4x4 homogeneous matrices of the flange (DH frame 7) in DH frame 0 (the
shoulder), in metres, as float64 numpy arrays. torch and pytorch-kinematics are
imported on first use, never by ``import apbi_lite`` or ``import apbi_lite.robot``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import lru_cache, wraps
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from apbi_lite.errors import InputError
from apbi_lite.robot.model import ARM_JOINTS, FLANGE_LINK, JOINT_LIMITS, SHOULDER_LINK, finger_angles, urdf_text

if TYPE_CHECKING:
    import pytorch_kinematics as pk

POSITION_TOLERANCE = 1e-3  # m: a converged solution is within 1 mm ...
ROTATION_TOLERANCE = math.radians(1.0)  # ... and 1 degree of its target
# pytorch-kinematics stops a restart once it is this far inside the tolerances, so that the
# joint-limit refinement it runs afterwards still leaves the solution inside them.
_SOLVER_MARGIN = 0.5


@contextmanager
def one_torch_thread() -> Iterator[None]:
    """Run torch on one intra-op thread, then restore the caller's setting.

    The matrices here are tiny (7 joints, batches of hundreds): extra threads only add
    synchronisation, and on a 2-core machine shared with other work two threads made a
    whole pour 3-6 times slower (wall clock) than one.
    """
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def on_one_torch_thread(function: Callable) -> Callable:
    """Decorator form of :func:`one_torch_thread`."""

    @wraps(function)
    def wrapper(*args, **kwargs):
        with one_torch_thread():
            return function(*args, **kwargs)

    return wrapper


@lru_cache(maxsize=1)
def arm_chain() -> pk.SerialChain:
    """The serial chain shoulder (DH frame 0) -> flange (DH frame 7), float64."""
    import pytorch_kinematics as pk
    import torch

    chain = pk.build_serial_chain_from_urdf(urdf_text(), FLANGE_LINK, SHOULDER_LINK)
    return chain.to(dtype=torch.float64)


@lru_cache(maxsize=1)
def robot_chain() -> pk.Chain:
    """The whole URDF tree (base, arm, hand, glass frame), for drawing every link."""
    import pytorch_kinematics as pk
    import torch

    return pk.build_chain_from_urdf(urdf_text()).to(dtype=torch.float64)


def _joint_angles(q: ArrayLike, field: str) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.ndim == 0 or q.shape[-1] != len(ARM_JOINTS):
        raise InputError(field, f"expected joint angles of shape (..., 7), got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise InputError(field, "joint angles must be finite")
    return q


def _poses(poses: ArrayLike, field: str) -> np.ndarray:
    poses = np.asarray(poses, dtype=float)
    if poses.ndim < 2 or poses.shape[-2:] != (4, 4):
        raise InputError(field, f"expected poses of shape (..., 4, 4), got shape {poses.shape}")
    if not np.all(np.isfinite(poses)):
        raise InputError(field, "poses must be finite")
    rotation = poses[..., :3, :3]
    if np.max(np.abs(rotation @ np.swapaxes(rotation, -1, -2) - np.eye(3)), initial=0.0) > 1e-6:
        raise InputError(field, "the upper-left 3x3 of every pose must be a rotation matrix")
    return poses


@on_one_torch_thread
def forward_kinematics(q: ArrayLike) -> np.ndarray:
    """Flange poses (..., 4, 4) in the shoulder frame for joint angles ``q`` (..., 7) in rad."""
    import torch

    q = _joint_angles(q, "q")
    flat = torch.as_tensor(q.reshape(-1, 7), dtype=torch.float64)
    poses = arm_chain().forward_kinematics(flat).get_matrix().numpy()
    return poses.reshape(*q.shape[:-1], 4, 4)


@on_one_torch_thread
def jacobian(q: ArrayLike) -> np.ndarray:
    """Geometric Jacobian (..., 6, 7) of the flange in the shoulder frame: rows are linear
    velocity (m/rad) then angular velocity (rad/rad), the matrix IK's steps invert."""
    import torch

    q = _joint_angles(q, "q")
    flat = torch.as_tensor(q.reshape(-1, 7), dtype=torch.float64)
    return arm_chain().jacobian(flat).numpy().reshape(*q.shape[:-1], 6, 7)


def pose_error_vector(q: ArrayLike, poses: ArrayLike) -> np.ndarray:
    """What is left to do (..., 6) from the flange at ``q`` to ``poses``, in the shoulder
    frame: the position difference (m), then the rotation vector (rad) that turns the
    current orientation into the target one. The vector a Jacobian step drives to zero."""
    from scipy.spatial.transform import Rotation

    reached = forward_kinematics(q)
    poses = _poses(poses, "poses")
    reached, poses = np.broadcast_arrays(reached, poses)
    turn = poses[..., :3, :3] @ np.swapaxes(reached[..., :3, :3], -1, -2)
    rotation = Rotation.from_matrix(turn.reshape(-1, 3, 3)).as_rotvec().reshape(*turn.shape[:-2], 3)
    return np.concatenate([poses[..., :3, 3] - reached[..., :3, 3], rotation], axis=-1)


def pose_errors(q: ArrayLike, poses: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Position error (m) and rotation error (rad) of the flange at ``q`` from ``poses``."""
    error = pose_error_vector(q, poses)
    return np.linalg.norm(error[..., :3], axis=-1), np.linalg.norm(error[..., 3:], axis=-1)


def within_limits(q: ArrayLike, tolerance: float = 1e-9) -> np.ndarray:
    """Whether each configuration (..., 7) lies inside ``JOINT_LIMITS``."""
    q = np.asarray(q, dtype=float)
    return np.all((q >= JOINT_LIMITS[:, 0] - tolerance) & (q <= JOINT_LIMITS[:, 1] + tolerance), axis=-1)


@on_one_torch_thread
def inverse_kinematics(
    poses: ArrayLike,
    initial: ArrayLike | None = None,
    *,
    restarts: int = 20,
    rounds: int = 3,
    seed: int = 0,
    max_iterations: int = 15,
) -> tuple[np.ndarray, np.ndarray]:
    """Joint angles (..., 7) reaching flange ``poses`` (..., 4, 4), and which converged.

    Batched damped-least-squares IK (pytorch-kinematics' PseudoInverseIK) from ``restarts``
    start configurations per target: uniform draws inside the joint limits (seeded), the
    first of them replaced by ``initial`` (..., 7) when given, for warm starts. Targets
    still unconverged get up to ``rounds - 1`` further rounds of fresh draws. A target
    counts as converged when a solution within the joint limits reaches it within 1 mm
    and 1 degree; of those the one nearest the start (``initial``, else the middle of the
    joint ranges) is returned. Unconverged targets get their best attempt.
    """
    import torch

    poses = _poses(poses, "poses")
    batch = poses.shape[:-2]
    flat = poses.reshape(-1, 4, 4)
    n = flat.shape[0]
    for name, value in (("restarts", restarts), ("rounds", rounds), ("max_iterations", max_iterations)):
        if value < 1:
            raise InputError(name, f"must be at least 1, got {value}")
    if initial is not None:
        initial = np.broadcast_to(_joint_angles(initial, "initial"), (*batch, 7)).reshape(n, 7)
    reference = initial if initial is not None else np.broadcast_to(JOINT_LIMITS.mean(axis=1), (n, 7))
    generator = torch.Generator().manual_seed(seed)
    q = np.array(reference, dtype=float)
    badness = np.full(n, np.inf)
    converged = np.zeros(n, dtype=bool)
    for round_ in range(rounds):
        todo = np.flatnonzero(~converged)
        if todo.size == 0:
            break
        starts = JOINT_LIMITS[:, 0] + np.ptp(JOINT_LIMITS, axis=1) * torch.rand(
            todo.size, restarts, 7, generator=generator, dtype=torch.float64
        ).numpy()
        if initial is not None and round_ == 0:
            starts[:, 0] = initial[todo]
        candidates = _solve(flat[todo], starts, max_iterations)
        position, rotation = pose_errors(candidates, flat[todo, None])
        ok = (position < POSITION_TOLERANCE) & (rotation < ROTATION_TOLERANCE)
        distance = np.linalg.norm(candidates - reference[todo, None], axis=-1)
        score = np.where(ok, distance - 1e9, position / POSITION_TOLERANCE + rotation / ROTATION_TOLERANCE)
        best = np.argmin(score, axis=1)
        better = score[np.arange(todo.size), best] < badness[todo]
        q[todo[better]] = candidates[better, best[better]]
        badness[todo[better]] = score[better, best[better]]
        converged[todo] = ok.any(axis=1)
    return q.reshape(*batch, 7), converged.reshape(batch)


def _solve(targets: np.ndarray, starts: np.ndarray, max_iterations: int) -> np.ndarray:
    """pytorch-kinematics' PseudoInverseIK on targets (n, 4, 4) from starts (n, r, 7):
    the (n, r, 7) end configuration of every start, clipped to the joint limits (the
    chain's float32 limits can overshoot them by 2e-8 rad)."""
    import pytorch_kinematics as pk
    import torch

    n, r, _ = starts.shape
    solver = pk.PseudoInverseIK(
        arm_chain(),
        retry_configs=torch.as_tensor(starts[0]),
        pos_tolerance=POSITION_TOLERANCE * _SOLVER_MARGIN,
        rot_tolerance=ROTATION_TOLERANCE * _SOLVER_MARGIN,
        max_iterations=max_iterations,
        early_stopping_any_converged=True,
        enforce_joint_limits=False,
        clamp_to_limits=True,
    )
    solver.initial_config = torch.as_tensor(starts.reshape(n * r, 7))
    solution = solver.solve(pk.Transform3d(matrix=torch.as_tensor(targets)))
    return np.clip(solution.solutions.numpy(), JOINT_LIMITS[:, 0], JOINT_LIMITS[:, 1])


@on_one_torch_thread
def link_poses(q: ArrayLike, finger_closure: ArrayLike = 0.0) -> dict[str, np.ndarray]:
    """World poses (..., 4, 4) of every URDF link in the base-plate frame, for drawing.

    ``finger_closure`` (0 open .. 1 closed, broadcast against ``q``'s batch) sets the
    BarrettHand's proximal and distal joints through the hand's coupling.
    """
    import torch


    q = _joint_angles(q, "q")
    batch = q.shape[:-1]
    closure = np.broadcast_to(np.asarray(finger_closure, dtype=float), batch).reshape(-1)
    chain = robot_chain()
    names = chain.get_joint_parameter_names()
    angles = np.zeros((closure.size, len(names)))
    for i, joint in enumerate(ARM_JOINTS):
        angles[:, names.index(joint)] = q.reshape(-1, 7)[:, i]
    for joint, angle in finger_angles(closure).items():
        angles[:, names.index(joint)] = angle
    frames = chain.forward_kinematics(torch.as_tensor(angles))
    return {name: frame.get_matrix().numpy().reshape(*batch, 4, 4) for name, frame in frames.items()}
