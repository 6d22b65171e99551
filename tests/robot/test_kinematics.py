"""The WAM's kinematics against references that share no code with the package: Barrett's
DH table and joint limits typed in again here, a numpy DH chain, finite differences."""

import math

import numpy as np
import pytest

from apbi_lite.errors import InputError
from apbi_lite.robot import (
    JOINT_LIMITS,
    forward_kinematics,
    inverse_kinematics,
    jacobian,
    pose_error_vector,
    pose_errors,
)
from apbi_lite.robot.model import dh_forward_kinematics

# Barrett WAM User Manual D1001, Table 5 (a m, alpha rad, d m) and Table 6 (limits, rad).
DH = [(0, -math.pi / 2, 0), (0, math.pi / 2, 0), (0.045, -math.pi / 2, 0.55), (-0.045, math.pi / 2, 0),
      (0, -math.pi / 2, 0.3), (0, math.pi / 2, 0), (0, 0, 0.06)]
LIMITS = [(-2.6, 2.6), (-2.0, 2.0), (-2.8, 2.8), (-0.9, 3.1), (-4.76, 1.24), (-1.6, 1.6), (-3.0, 3.0)]


def dh_flange(q: np.ndarray) -> np.ndarray:
    """Standard DH, T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), for one configuration."""
    pose = np.eye(4)
    for (a, alpha, d), theta in zip(DH, q):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        pose = pose @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                                [0, sa, ca, d], [0, 0, 0, 1]])
    return pose


def random_configurations(n: int, seed: int) -> np.ndarray:
    low, high = np.array(LIMITS).T
    return np.random.default_rng(seed).uniform(low, high, (n, 7))


def test_joint_limits_are_barretts():
    assert JOINT_LIMITS.shape == (7, 2)
    np.testing.assert_array_equal(JOINT_LIMITS, LIMITS)


def test_forward_kinematics_matches_the_dh_table_to_a_micrometre():
    q = random_configurations(500, seed=1)
    reference = np.array([dh_flange(x) for x in q])
    assert np.max(np.abs(forward_kinematics(q) - reference)) < 1e-6


def test_the_packages_own_dh_chain_is_the_dh_table():
    """model.dh_forward_kinematics, which notebook 07 sets beside the URDF, against this file's chain."""
    for q in random_configurations(50, seed=6):
        np.testing.assert_allclose(dh_forward_kinematics(q), dh_flange(q), atol=1e-12)


def test_the_pose_error_vector_is_what_a_damped_jacobian_step_removes():
    """Notebook 07's IK step: e is (target - reached position, rotation vector from reached
    to target), so repeating q + J^T (J J^T + l^2 I)^-1 e at least halves it every step."""
    q_goal = random_configurations(1, seed=7)[0]
    goal = dh_flange(q_goal)
    np.testing.assert_allclose(pose_error_vector(q_goal, goal), np.zeros(6), atol=1e-6)  # the URDF and DH agree to 1e-6
    q = q_goal + np.random.default_rng(8).normal(0.0, 0.1, 7)
    e = pose_error_vector(q, goal)
    np.testing.assert_allclose(e[:3], goal[:3, 3] - dh_flange(q)[:3, 3], atol=1e-6)
    angle = np.degrees(np.arccos(np.clip((np.trace(goal[:3, :3] @ dh_flange(q)[:3, :3].T) - 1) / 2, -1, 1)))
    assert np.degrees(np.linalg.norm(e[3:])) == pytest.approx(angle, abs=1e-4)
    norms = []
    for _ in range(7):
        e = pose_error_vector(q, goal)
        norms.append(np.linalg.norm(e))
        J = jacobian(q)
        q = q + J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), e)
    assert all(after < 0.5 * before for before, after in zip(norms, norms[1:]) if before > 1e-9)
    assert norms[-1] < 1e-6


def test_forward_kinematics_keeps_batch_shape_and_the_home_pose():
    q = random_configurations(6, seed=2).reshape(2, 3, 7)
    assert forward_kinematics(q).shape == (2, 3, 4, 4)
    home = np.array([0, -2, 0, 3.13, 0, 0, 0])  # libbarrett's home: folded, flange near the shoulder
    np.testing.assert_allclose(forward_kinematics(home), dh_flange(home), atol=1e-6)
    assert np.linalg.norm(forward_kinematics(home)[:3, 3]) < 0.3


def test_jacobian_matches_finite_differences_of_the_dh_chain():
    q = random_configurations(1, seed=3)[0]
    numeric = np.zeros((6, 7))
    h = 1e-6
    for j in range(7):
        step = np.zeros(7)
        step[j] = h
        plus, minus = dh_flange(q + step), dh_flange(q - step)
        numeric[:3, j] = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
        skew = (plus[:3, :3] - minus[:3, :3]) / (2 * h) @ dh_flange(q)[:3, :3].T  # [omega]x
        numeric[3:, j] = [skew[2, 1], skew[0, 2], skew[1, 0]]
    np.testing.assert_allclose(jacobian(q), numeric, atol=1e-6)


def test_inverse_kinematics_round_trips_99_percent_of_reachable_targets():
    q_true = random_configurations(200, seed=4)
    targets = np.array([dh_flange(x) for x in q_true])
    q, converged = inverse_kinematics(targets, seed=0)
    reached = np.array([dh_flange(x) for x in q])
    position = np.linalg.norm(reached[:, :3, 3] - targets[:, :3, 3], axis=1)
    relative = np.einsum("nji,njk->nik", targets[:, :3, :3], reached[:, :3, :3])
    rotation = np.degrees(np.arccos(np.clip((np.trace(relative, axis1=1, axis2=2) - 1) / 2, -1, 1)))
    good = (position < 1e-3) & (rotation < 1.0)
    assert good.mean() >= 0.99
    np.testing.assert_array_equal(converged, good)  # the mask tells the truth
    low, high = np.array(LIMITS).T
    assert np.all((q >= low) & (q <= high))


def test_a_warm_start_stays_on_its_branch():
    q_true = random_configurations(20, seed=5)
    targets = forward_kinematics(q_true)
    q, converged = inverse_kinematics(targets, q_true + 0.02, restarts=1, rounds=1)
    assert converged.all()
    assert np.max(np.abs(q - q_true)) < 0.1


def test_an_unreachable_target_is_reported_not_converged():
    far = np.eye(4)
    far[:3, 3] = [2.0, 0.0, 0.0]  # the arm reaches about 1 m
    q, converged = inverse_kinematics(far)
    assert not converged
    assert pose_errors(q, far)[0] > 0.9


@pytest.mark.parametrize("call, field", [
    (lambda: forward_kinematics(np.zeros(6)), "q"),
    (lambda: forward_kinematics([np.nan] * 7), "q"),
    (lambda: inverse_kinematics(np.zeros((4, 4))), "poses"),
    (lambda: inverse_kinematics(np.eye(3)), "poses"),
    (lambda: inverse_kinematics(np.eye(4), initial=np.zeros(5)), "initial"),
    (lambda: inverse_kinematics(np.eye(4), restarts=0), "restarts"),
])
def test_bad_input_names_the_field(call, field):
    with pytest.raises(InputError) as caught:
        call()
    assert caught.value.field == field


def test_the_shipped_urdf_states_the_published_velocity_and_the_assumed_limits_stay_under_it():
    """The URDF follows jhu-lcsr/barrett_model, which states 2.0 rad/s for every joint
    (apbi_lite.robot.timing.PUBLISHED_VELOCITIES); the timing's limits are the project's
    assumption below it."""
    import xml.etree.ElementTree as ET

    from apbi_lite.robot.model import urdf_text
    from apbi_lite.robot.timing import PUBLISHED_VELOCITIES, VELOCITY_LIMITS

    root = ET.fromstring(urdf_text())
    stated = [float(j.find("limit").get("velocity")) for j in root.iter("joint")
              if j.get("type") == "revolute" and j.get("name", "").startswith("wam_")]
    every_joint = PUBLISHED_VELOCITIES[0][1]
    assert stated == [every_joint] * 7
    assert np.all(VELOCITY_LIMITS < every_joint)
