"""The pour trajectory and the water model, checked from the joint angles with this
file's own DH chain and by hand-worked ballistics."""

import math

import numpy as np
import pytest
from test_kinematics import LIMITS, dh_flange

import apbi_lite
from apbi_lite.errors import InputError
from apbi_lite.robot import Layout, UnreachablePoseError, plan_pour
from apbi_lite.robot.plots import joint_angle_figure, landing_figure
from apbi_lite.robot.tables import outcome_table
from apbi_lite.robot.water import GRAVITY, STREAM_SPEED, outcome

SHOULDER_HEIGHT = 0.346  # DH frame 0 above the base plate
GRASP = 0.12  # the glass axis, out along the flange z
RADIUS, HEIGHT = 0.04, 0.12
PHASES = ["start", "reach", "grasp", "lift", "carry", "tilt", "pour", "tilt back", "return", "set down",
          "release", "retreat"]


def glass_from_q(q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Glass centre, axis and sideways direction in the base frame for joint angles q:
    the glass axis lies along the flange x, its centre 0.12 m out along the flange z,
    its sideways (toward +x when it stands) along the flange y."""
    flange = dh_flange(q)
    centre = flange[:3, 3] + GRASP * flange[:3, 2] + [0, 0, SHOULDER_HEIGHT]
    return centre, flange[:3, 0], flange[:3, 1]


@pytest.fixture(scope="module")
def pour():
    return plan_pour({"x": 37.0, "y": 43.0, "z": 40.0})


def test_the_pour_stays_in_the_limits_and_moves_smoothly(pour):
    low, high = np.array(LIMITS).T
    assert np.all((pour.q >= low) & (pour.q <= high))
    assert np.degrees(np.max(np.abs(np.diff(pour.q, axis=0)))) <= 5.0
    assert pour.within_limits and math.degrees(pour.max_joint_step) <= 5.0


def test_every_waypoint_puts_the_glass_where_it_was_planned(pour):
    w = pour.waypoints
    held = w.backs == 0  # while the hand is backed off the glass stands on its own
    assert held.sum() > 100
    for q, centre, tilt in zip(pour.q[held], w.glass_centres[held], w.tilts[held]):
        reached, axis, _ = glass_from_q(q)
        assert np.linalg.norm(reached - centre) < 1e-3
        planned_axis = [math.sin(tilt), 0.0, math.cos(tilt)]  # turned about world y from upright
        assert math.degrees(math.acos(min(1.0, float(np.dot(axis, planned_axis))))) < 1.0
    assert pour.position_error.max() < 1e-3 and math.degrees(pour.rotation_error.max()) < 1.0


def test_the_phases_come_in_order_and_the_glass_tilts_past_90_degrees(pour):
    phases = list(dict.fromkeys(pour.waypoints.phases))
    assert phases == PHASES
    assert math.degrees(np.max(np.abs(pour.waypoints.tilts))) > 90.0
    closed = [c for c, p in zip(pour.waypoints.closures, pour.waypoints.phases) if p in ("lift", "carry", "pour")]
    assert min(closed) > 0.0  # the fingers hold the glass while it travels
    np.testing.assert_allclose(pour.waypoints.glass_centres[0], pour.waypoints.glass_centres[-1], atol=1e-12)


def test_the_lip_pours_from_the_policy_point(pour):
    """Policy frame: origin at the corner of the target glass's footprint, at its rim."""
    layout = Layout()
    hold = pour.waypoints.phases.index("pour")
    centre, axis, side = glass_from_q(pour.q[hold])
    # the lip: half a height up the axis, one radius toward the pour (the tilted glass's low side)
    lip = centre + HEIGHT / 2 * axis + RADIUS * layout.pour_toward * side
    corner = np.array([layout.target[0] - RADIUS, layout.target[1] - RADIUS, layout.table_height + HEIGHT])
    np.testing.assert_allclose((lip - corner) * 1000, [37.0, 43.0, 40.0], atol=1.0)
    np.testing.assert_allclose(lip, pour.lip, atol=1e-6)


def test_an_unreachable_pour_pose_says_which_and_by_how_much():
    with pytest.raises(UnreachablePoseError) as caught:
        plan_pour({"x": 40.0, "y": 40.0, "z": 40.0}, Layout(target=(1.6, 0.1)))
    message = str(caught.value)
    assert isinstance(caught.value, InputError) and caught.value.field == "policy"
    assert "lip (40, 40, 40) mm" in message and "out of reach" in message
    assert "flange at (" in message and "misses it by" in message


def test_a_pour_no_track_can_follow_says_where_it_stops(monkeypatch):
    monkeypatch.setattr("apbi_lite.robot.trajectory.MAX_JOINT_STEP", math.radians(0.01))
    with pytest.raises(UnreachablePoseError) as caught:
        plan_pour({"x": 40.0, "y": 40.0, "z": 40.0})
    message = str(caught.value)
    assert "tracks gets through" in message and "stops at waypoint" in message
    assert "flange at (" in message and "joint step" in message


@pytest.mark.parametrize("policy", [{"x": 1, "y": 2}, {"x": 1, "y": 2, "z": "high"}, {"x": 1, "y": 2, "z": math.inf}])
def test_a_malformed_policy_is_an_input_error(policy):
    with pytest.raises(InputError) as caught:
        plan_pour(policy)
    assert caught.value.field == "policy"


def test_a_level_stream_falls_the_textbook_distance():
    # the glass axis horizontal: the water leaves level at STREAM_SPEED from 40 mm above the rim
    result = outcome(np.array([0.0, 0.0, 0.16]), np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0]), rim_height=0.12)
    expected = STREAM_SPEED * math.sqrt(2 * 0.04 / GRAVITY) * 1000
    assert result.offset_mm == pytest.approx((expected, 0.0), abs=1e-9)
    assert result.lands_in_glass and result.miss_mm == 0.0


def test_a_stream_tilted_down_and_a_miss():
    axis = np.array([-math.sin(math.radians(115)), 0.0, math.cos(math.radians(115))])
    vx, vz = STREAM_SPEED * axis[0], STREAM_SPEED * axis[2]
    t = (vz + math.sqrt(vz**2 + 2 * GRAVITY * 0.1)) / GRAVITY  # the root of z(t) = 0 from 0.1 m up
    assert 0.1 + vz * t - GRAVITY * t**2 / 2 == pytest.approx(0.0, abs=1e-12)
    result = outcome(np.array([0.1, 0.0, 0.22]), axis, np.array([0.0, 0.0]), rim_height=0.12)
    assert result.offset_mm[0] == pytest.approx((0.1 + vx * t) * 1000, abs=1e-9)
    assert not result.lands_in_glass
    assert result.miss_mm == pytest.approx(result.distance_mm - 37.0)


@pytest.mark.parametrize("how", [{"n_samples": 300}, {"method": "closed-form"}])
def test_the_papers_optimum_pours_into_the_glass(how):
    policy = apbi_lite.solve(apbi_lite.paper_task(), seed=0, **how).policy
    assert plan_pour(policy).outcome.lands_in_glass


def test_the_outcome_table_reports_each_pour_by_hand_worked_ballistics(pour):
    low = plan_pour({"x": 32.0, "y": 32.0, "z": 32.0})
    lines = outcome_table({"optimum": pour, "low": low}, optimum={"x": 37.0, "y": 43.0, "z": 40.0}).splitlines()
    assert len(lines) == 3 and "off optimum" in lines[0] and "drift" in lines[0]
    tilt = math.radians(Layout().hold_tilt_deg)
    vx, vz = STREAM_SPEED * math.sin(tilt), STREAM_SPEED * math.cos(tilt)  # toward the robot, and down
    for line, (name, lip_z, off) in zip(lines[1:], [("optimum", 0.040, 0.0), ("low", 0.032, math.hypot(5, 11, 8))]):
        fields = line.split()
        assert fields[0] == name
        assert float(fields[4]) == pytest.approx(off, abs=0.05)
        t = (vz + math.sqrt(vz**2 + 2 * GRAVITY * lip_z)) / GRAVITY
        assert float(fields[5]) == pytest.approx(vx * t * 1000, abs=0.3)  # the lip as solved is within 0.1 mm
    o = pour.outcome
    assert lines[1].endswith(f"in, {37.0 - o.distance_mm:.1f} mm from the edge")


def test_the_figures_are_titled_and_labelled_with_units(pour):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        joints = joint_angle_figure(pour)
        assert len(joints.axes) == 7 and joints.get_suptitle()
        assert all("(deg)" in ax.get_ylabel() for ax in joints.axes) and joints.axes[-1].get_xlabel() == "time (s)"
        landing = landing_figure({"300 samples": pour}, apbi_lite.paper_task())
        for ax in landing.axes:
            assert ax.get_title() and "(mm)" in ax.get_xlabel() and "(mm)" in ax.get_ylabel()
        labels = landing.axes[0].get_legend_handles_labels()[1]
        assert "300 samples: lip, lands in" in labels
    finally:
        plt.close("all")
