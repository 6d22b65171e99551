"""The pour: trajectory, timing, clearance and water, checked from the joint angles with
this file's own DH chain, by finite differences, by points sampled on the URDF's own
collision shapes, and by hand-worked hydraulics and ballistics."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from test_kinematics import LIMITS, dh_flange

import apbi_lite
from apbi_lite.errors import InputError
from apbi_lite.robot import Layout, UnreachablePoseError, plan_pour
from apbi_lite.robot.model import urdf_text
from apbi_lite.robot.plots import landing_figure, motion_figure, tolerance_figure
from apbi_lite.robot.timing import ACCELERATION_LIMITS, RATE_SAMPLES, VELOCITY_LIMITS, rate_limit_bounds, time_phase
from apbi_lite.robot.tolerance import fill_shares, picks_that_pour_in, share_map, shifted_shares, tolerance_radius
from apbi_lite.robot.trajectory import CollisionError
from apbi_lite.robot.water import (
    DISCHARGE_COEFFICIENT,
    GRAVITY,
    INNER_HEIGHT,
    INNER_RADIUS,
    crest_width,
    drain,
    head_for_flow,
    pour_water,
    sheet_inside,
    spill_tilt,
    tilt_of,
    volume_below_lip,
    volume_below_plane,
    weir_flow,
    weir_speed,
)

SHOULDER_HEIGHT = 0.346  # DH frame 0 above the base plate
GRASP = 0.12  # the glass axis, out along the flange z
RADIUS, HEIGHT = 0.04, 0.20
PHASES = ["start", "reach", "grasp", "lift", "carry", "lower", "tilt", "pour", "tilt back", "raise", "return",
          "set down", "release", "retreat"]
POLICY = {"x": 37.0, "y": 42.0, "z": 40.0}


def glass_from_q(q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Glass centre, axis and sideways direction (toward +x when it stands) in the base
    frame for joint angles q: the glass axis lies along -flange x, its centre 0.12 m out
    along the flange z, its sideways direction along -flange y."""
    flange = dh_flange(q)
    centre = flange[:3, 3] + GRASP * flange[:3, 2] + [0, 0, SHOULDER_HEIGHT]
    return centre, -flange[:3, 0], -flange[:3, 1]


@pytest.fixture(scope="module")
def pour():
    return plan_pour(POLICY)


def test_the_pour_stays_in_the_limits_and_moves_smoothly(pour):
    low, high = np.array(LIMITS).T
    assert np.all((pour.q >= low) & (pour.q <= high))
    assert np.all((pour.timed.q >= low - 1e-9) & (pour.timed.q <= high + 1e-9))
    assert np.degrees(np.max(np.abs(np.diff(pour.q, axis=0)))) <= 5.0
    assert pour.within_limits and math.degrees(pour.max_joint_step) <= 5.0


def test_every_waypoint_puts_the_glass_where_it_was_planned(pour):
    w = pour.waypoints
    held = w.backs == 0  # while the hand is backed off the glass stands on its own
    assert held.sum() > 80
    for q, centre, tilt in zip(pour.q[held], w.glass_centres[held], w.tilts[held]):
        reached, axis, _ = glass_from_q(q)
        assert np.linalg.norm(reached - centre) < 1e-3
        planned_axis = [math.sin(tilt), 0.0, math.cos(tilt)]  # turned about world y from upright
        assert math.degrees(math.acos(min(1.0, float(np.dot(axis, planned_axis))))) < 1.0


def test_the_phases_come_in_order_and_the_same_pose_gets_the_same_posture(pour):
    assert list(dict.fromkeys(pour.waypoints.phases)) == PHASES
    assert list(dict.fromkeys(pour.timed.phases)) == PHASES[1:]
    np.testing.assert_allclose(pour.waypoints.glass_centres[0], pour.waypoints.glass_centres[-1], atol=1e-12)
    # the null-space term: the same flange pose at the start and the end, the same joint angles
    assert np.degrees(np.max(np.abs(pour.q[0] - pour.q[-1]))) < 0.5
    assert np.degrees(np.max(np.abs(pour.timed.q[0] - pour.timed.q[-1]))) < 0.5


def test_the_timed_motion_keeps_the_limits_by_finite_differences(pour):
    t, q = pour.timed.times, pour.timed.q
    dt = np.diff(t)
    within = dt > 1e-6
    velocity = np.diff(q, axis=0)[within] / dt[within, None]
    assert np.all(np.abs(velocity) <= VELOCITY_LIMITS * 1.01)
    middle = t[1:][within]
    acceleration = np.diff(velocity, axis=0) / np.diff(middle)[:, None]
    assert np.all(np.abs(acceleration) <= ACCELERATION_LIMITS * 1.05)
    # no velocity jump: consecutive finite-difference velocities differ by at most a_max * dt
    assert np.all(np.abs(np.diff(velocity, axis=0)) <= ACCELERATION_LIMITS * 0.011 + 1e-3)
    assert np.abs(pour.timed.qd[0]).max() < 1e-9 and np.abs(pour.timed.qd[-1]).max() < 1e-6


def _policy_origin(layout: Layout) -> np.ndarray:
    """The policy frame's origin (world, m), worked out by quadrature: the demonstrator's
    lip at the middle of the main sensor's ranges (39.5, 42, 39) mm throws a 25 ml/s
    stream along -x at the flux-weighted speed of the head that passes 25 ml/s over the
    mouth of a quarter-full glass at its spill tilt, for sqrt(2 * 0.039 / g) s, and the
    target's axis stands where it lands."""
    from scipy.optimize import brentq

    theta = spill_tilt(0.25)
    head = brentq(lambda h: _weir_by_quadrature(h, theta)[0] - 25e-6, 1e-5, 0.03, xtol=1e-12)
    throw = _weir_by_quadrature(head, theta)[1] * math.sqrt(2 * 0.039 / 9.81)
    axis = np.array([0.0395 - throw, 0.042])
    return np.array([*(np.array(layout.target) - axis), layout.table_height + HEIGHT])


def test_the_rate_limit_holds_a_kinked_quantity_from_either_side():
    # v(s) = 0 up to s = 0.35, between grid points, then 2 per unit s: at most rate / 2 of
    # path speed wherever either neighbouring interval has the slope anywhere in it, and
    # the cap (10^4 lengths per second) where neither has. Sampled only at the grid
    # points, the interval holding the kink would seem half as steep.
    grid = np.linspace(0.0, 1.0, 11)
    fine = np.linspace(0.0, 1.0, 10 * RATE_SAMPLES + 1)
    bounds = rate_limit_bounds(fine, 2.0 * np.maximum(fine - 0.35, 0.0), 1.0)
    assert bounds.shape == grid.shape
    np.testing.assert_allclose(bounds[3:], 0.25)
    np.testing.assert_allclose(bounds[:3], 1e8)


@pytest.mark.parametrize("rate", [np.inf, 0.0, -1.0])
def test_a_rate_limit_needs_a_positive_finite_rate(rate):
    path = np.linspace(0.0, 0.5, 5)[:, None] * np.ones(7)
    with pytest.raises(ValueError, match="^rate: must be positive and finite"):
        time_phase(path, quantity=lambda q: q[:, 0], rate=rate)


def test_the_target_stands_where_the_demonstrators_stream_lands():
    layout = Layout()
    np.testing.assert_allclose(layout.policy_origin(), _policy_origin(layout), atol=1e-5)
    demonstrated = plan_pour({"x": 39.5, "y": 42.0, "z": 39.0})
    assert demonstrated.outcome.distance_mm < 3.0  # the poured volume's mean landing is on the axis


def test_the_lip_stays_at_the_policy_point_while_the_glass_tilts(pour):
    layout = Layout()
    origin = _policy_origin(layout)
    tilting = [i for i, p in enumerate(pour.timed.phases) if p in ("tilt", "pour", "tilt back")]
    tilts = []
    for i in tilting:
        centre, axis, side = glass_from_q(pour.timed.q[i])
        lip = centre + HEIGHT / 2 * axis + RADIUS * layout.pour_toward * side
        np.testing.assert_allclose((lip - origin) * 1000, [37.0, 42.0, 40.0], atol=2.0)
        tilts.append(math.degrees(math.acos(axis[2])))
    assert max(tilts) == pytest.approx(layout.hold_tilt_deg + layout.drain_tilt_deg, abs=0.5)
    assert min(tilts) < math.degrees(spill_tilt(layout.fill))


def _surface_points(kind, size, pose, n=24):
    """Points on a primitive's surface (world), from the URDF's <collision> numbers."""
    if kind == "sphere":
        u = np.random.default_rng(0).normal(size=(400, 3))
        local = size[0] * u / np.linalg.norm(u, axis=1, keepdims=True)
    elif kind == "cylinder":
        r, length = size
        a, z = np.meshgrid(np.linspace(0, 2 * np.pi, n, endpoint=False), np.linspace(-length / 2, length / 2, 9))
        side = np.column_stack([r * np.cos(a).ravel(), r * np.sin(a).ravel(), z.ravel()])
        rr, aa = np.meshgrid(np.linspace(0, r, 5), np.linspace(0, 2 * np.pi, n, endpoint=False))
        caps = [np.column_stack([(rr * np.cos(aa)).ravel(), (rr * np.sin(aa)).ravel(),
                                 np.full(rr.size, s * length / 2)]) for s in (-1, 1)]
        local = np.vstack([side, *caps])
    else:
        g = np.linspace(-0.5, 0.5, 7)
        cube = np.array([(x, y, z) for x in g for y in g for z in g if max(abs(x), abs(y), abs(z)) == 0.5])
        local = cube * np.array(size)
    return local @ pose[:3, :3].T + pose[:3, 3]


def _collision_shapes_from_xml():
    """The <collision> primitives straight from the URDF text (not through the package)."""
    shapes = []
    for link in ET.fromstring(urdf_text()).iter("link"):
        for collision in link.iter("collision"):
            origin = collision.find("origin")
            xyz = [float(v) for v in origin.get("xyz").split()] if origin is not None else [0.0, 0.0, 0.0]
            geometry = next(iter(collision.find("geometry")))
            if geometry.tag == "box":
                size = tuple(float(v) for v in geometry.get("size").split())
            elif geometry.tag == "cylinder":
                size = (float(geometry.get("radius")), float(geometry.get("length")))
            else:
                size = (float(geometry.get("radius")),)
            assert origin is None or origin.get("rpy") in (None, "1.5707963267948966 0 0")
            rpy = origin.get("rpy") if origin is not None else None
            pose = np.eye(4)
            if rpy:
                pose[1:3, 1:3] = [[0.0, -1.0], [1.0, 0.0]]
            pose[:3, 3] = xyz
            shapes.append((link.get("name"), geometry.tag, size, pose))
    return shapes


def test_the_clearance_holds_by_fcl_and_by_points_on_the_urdf_shapes(pour):
    assert pour.clearance.min_mm >= 10.0
    layout = Layout()
    every = slice(None, None, 5)  # every 50 ms
    held, lifted = pour.timed.held[every], pour.timed.lifted[every]
    worst = np.inf
    for link, kind, size, origin in _collision_shapes_from_xml():
        poses = pour.link_world[link][every]
        for i, pose in enumerate(poses):
            if link == "glass" and not held[i]:
                continue
            points = _surface_points(kind, size, pose @ origin)
            if link != "glass" or lifted[i]:
                worst = min(worst, float((points[:, 2] - layout.table_height).min()))
            radial = np.hypot(points[:, 0] - layout.target[0], points[:, 1] - layout.target[1]) - RADIUS
            above = points[:, 2] - (layout.table_height + HEIGHT)
            to_glass = np.where(above > 0, np.hypot(np.maximum(radial, 0), above), radial)
            worst = min(worst, float(to_glass.min()))
    assert worst * 1000 >= 10.0
    assert worst * 1000 == pytest.approx(pour.clearance.min_mm, abs=3.0)  # sampling points and 50 ms


def test_the_volume_below_the_lip_matches_hand_worked_and_sampled_volumes():
    # no bottom cut: the plane's mean height is H - r tan(theta)
    theta = math.radians(30)
    assert float(volume_below_lip(theta)) == pytest.approx(math.pi * INNER_RADIUS**2 *
                                                           (INNER_HEIGHT - INNER_RADIUS * math.tan(theta)))
    assert float(volume_below_lip(0.0)) == pytest.approx(math.pi * INNER_RADIUS**2 * INNER_HEIGHT)
    assert float(volume_below_lip(math.pi / 2)) == 0.0
    # cut through the bottom: Monte Carlo over the cylinder
    theta = math.radians(80)
    rng = np.random.default_rng(1)
    p = rng.uniform([-INNER_RADIUS, -INNER_RADIUS, 0], [INNER_RADIUS, INNER_RADIUS, INNER_HEIGHT], (1_000_000, 3))
    inside = np.hypot(p[:, 0], p[:, 1]) < INNER_RADIUS
    height = p[:, 2] * math.cos(theta) - p[:, 0] * math.sin(theta)
    lip = INNER_HEIGHT * math.cos(theta) - INNER_RADIUS * math.sin(theta)
    sampled = (inside & (height < lip)).mean() * 4 * INNER_RADIUS**2 * INNER_HEIGHT
    assert float(volume_below_lip(theta)) == pytest.approx(sampled, rel=0.02)
    # a glass 80% full spills where H - r tan(theta) = 0.8 H
    assert spill_tilt(0.8) == pytest.approx(math.atan(0.2 * INNER_HEIGHT / INNER_RADIUS), abs=1e-6)


def _sampled_volume(theta: float, head: float, low: float = -INNER_RADIUS, points: int = 1_000_000) -> float:
    """Monte Carlo: the glass's inside below the horizontal plane ``head`` above the lip,
    sampled in the part of the glass from ``low`` to r toward the lip (where all of it is)."""
    rng = np.random.default_rng(1)
    p = rng.uniform([low, -INNER_RADIUS, 0], [INNER_RADIUS, INNER_RADIUS, INNER_HEIGHT], (points, 3))
    inside = np.hypot(p[:, 0], p[:, 1]) < INNER_RADIUS
    height = p[:, 2] * math.cos(theta) - p[:, 0] * math.sin(theta)
    lip = INNER_HEIGHT * math.cos(theta) - INNER_RADIUS * math.sin(theta)
    box = (INNER_RADIUS - low) * 2 * INNER_RADIUS * INNER_HEIGHT
    return float((inside & (height < lip + head)).mean() * box)


@pytest.mark.parametrize("degrees, head_mm, low_mm", [(30, 3.0, -37.0), (80, 5.0, -37.0), (92, 4.0, 22.0)])
def test_the_volume_below_a_plane_above_the_lip_matches_sampled_volumes(degrees, head_mm, low_mm):
    """Above the lip the rim caps the water on the far side (30 degrees), the bottom cuts
    the plane (80), and past level only a strip by the lip holds any (92: within 11 mm of
    the lip side, sampled there so that its few per cent of the glass get enough points)."""
    theta, head = math.radians(degrees), head_mm / 1000
    sampled = _sampled_volume(theta, head, low_mm / 1000)
    assert float(volume_below_plane(theta, head)) == pytest.approx(sampled, rel=0.02)


def _weir_by_quadrature(head: float, theta: float) -> tuple[float, float]:
    """The flow and the flux-weighted speed over the mouth's ellipse (half-axes r, r sin theta), by scipy's quad."""
    from scipy.integrate import quad

    b = INNER_RADIUS * math.sin(theta)

    def width(z):
        return 2 * INNER_RADIUS * math.sqrt(max(0.0, z / b * (2 - z / b))) if z < 2 * b else 0.0

    flux = quad(lambda z: math.sqrt(head - z) * width(z), 0, head, limit=200)[0]
    momentum = quad(lambda z: (head - z) * width(z), 0, head, limit=200)[0]
    return DISCHARGE_COEFFICIENT * math.sqrt(2 * GRAVITY) * flux, math.sqrt(2 * GRAVITY) * momentum / flux


def test_the_weir_over_the_tilted_mouth_by_hand_and_by_quadrature():
    theta = math.radians(80)
    b = INNER_RADIUS * math.sin(theta)
    # a head small next to b: w(z) = 2 r sqrt(2 z / b), so Q = C_d sqrt(2 g) 2 r sqrt(2 / b) (pi / 8) h^2 (not h^1.5)
    head = 1e-4 * b
    by_hand = DISCHARGE_COEFFICIENT * math.sqrt(2 * GRAVITY) * 2 * INNER_RADIUS * math.sqrt(2 / b) * math.pi / 8
    by_hand *= head**2
    assert float(weir_flow(head, theta)) == pytest.approx(by_hand, rel=1e-3)
    # ... and the flux-weighted speed is B(3/2, 2) / B(3/2, 3/2) = 32 / (15 pi) of the lowest streamline's
    lowest = math.sqrt(2 * GRAVITY * head)
    assert float(weir_speed(head, theta)) == pytest.approx(32 / (15 * math.pi) * lowest, rel=1e-3)
    for head, degrees in [(0.005, 78), (0.005, 90), (0.0005, 85), (0.02, 10)]:
        flow, speed = _weir_by_quadrature(head, math.radians(degrees))
        assert float(weir_flow(head, math.radians(degrees))) == pytest.approx(flow, rel=1e-4)
        assert float(weir_speed(head, math.radians(degrees))) == pytest.approx(speed, rel=1e-4)
        assert float(head_for_flow(flow, math.radians(degrees))) == pytest.approx(head, rel=1e-3)


def _reservoir_by_scipy(theta: float, water: float, times: np.ndarray) -> np.ndarray:
    """The water in a glass held at ``theta``: dW/dt = -Q(h(W)), h from W by brentq on the
    volume below the plane, Q by quadrature, integrated by solve_ivp."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    floor = float(volume_below_plane(theta, 0.0))

    def rate(_t, w):
        if w[0] <= floor * (1 + 1e-12):
            return [0.0]
        head = brentq(lambda h: float(volume_below_plane(theta, h)) - w[0], 0.0, 0.05, xtol=1e-12)
        return [-_weir_by_quadrature(head, theta)[0]] if head > 0 else [0.0]

    return solve_ivp(rate, (times[0], times[-1]), [water], t_eval=times, rtol=1e-6, atol=1e-12).y[0]


def _drains_like(model: np.ndarray, reference: np.ndarray, excess: float) -> bool:
    """The comparison: the water left agrees at every sample within 2% of the water that starts above the lip."""
    return bool(np.max(np.abs(model - reference)) <= 0.02 * excess)


def test_the_reservoir_drains_as_scipy_integrates_it_and_the_quasi_static_model_is_rejected():
    """A glass a quarter full (spilling from 78 degrees) held at 82: the water above the lip
    drains over seconds. The quasi-static model (the negative control: it lets all
    of it go at once) fails the same comparison."""
    theta, water = math.radians(82), 0.25 * math.pi * INNER_RADIUS**2 * INNER_HEIGHT
    times = np.arange(0.0, 3.0, 0.01)
    excess = water - float(volume_below_plane(theta, 0.0))
    reference = _reservoir_by_scipy(theta, water, times)
    model, _ = drain(times, np.full(len(times), theta), water)
    assert _drains_like(model, reference, excess)
    above = reference - float(volume_below_plane(theta, 0.0))
    assert times[np.argmax(above < 0.5 * excess)] > 0.5  # seconds, not the quasi-static reading's one sample
    quasi_static = np.minimum.accumulate(np.minimum(volume_below_lip(np.full(len(times), theta)), water))
    assert not _drains_like(quasi_static, reference, excess)


def test_the_sheet_lands_inside_by_the_length_of_it_over_the_opening():
    r = INNER_RADIUS
    target = (0.5, 0.1)
    at = lambda dx, dy: np.array([[target[0] + dx, target[1] + dy]])  # noqa: E731
    assert sheet_inside(at(0, 0), np.array([r]), target)[0] == pytest.approx(1.0)
    assert sheet_inside(at(0, r), np.array([2 * r]), target)[0] == pytest.approx(0.5)  # centred on the rim
    assert sheet_inside(at(0.6 * r, 0), np.array([2 * r]), target)[0] == pytest.approx(0.8)  # the chord is 1.6 r
    assert sheet_inside(at(1.1 * r, 0), np.array([r]), target)[0] == 0.0
    assert sheet_inside(at(0.9 * r, 0), np.array([0.0]), target)[0] == 1.0  # no width: a point


def test_the_water_is_conserved_and_lands_where_ballistics_says(pour):
    water, layout = pour.water, Layout()
    start = layout.fill * math.pi * INNER_RADIUS**2 * INNER_HEIGHT
    assert water.remaining[0] == pytest.approx(start)
    assert water.poured_volume == pytest.approx(start - water.remaining[-1])
    assert water.in_target[-1] + ((1 - water.inside) * water.poured).sum() == pytest.approx(water.poured_volume)
    # the tilt is timed so that it brings no more than the pour rate over the lip (the outflow lags behind it)
    axes = pour.link_world["glass"][:, :3, 2]
    brought = -np.diff(np.minimum.accumulate(np.minimum(volume_below_lip(tilt_of(axes)), start)))
    assert np.max(brought / np.diff(water.times)) <= layout.pour_rate_ml_s * 1e-6 * 1.001
    running = water.poured > 0
    assert np.all(water.speed[running] < np.sqrt(2 * GRAVITY * water.head[running]))  # flux-weighted, below the lowest
    # one sample by hand: fall from the lip to the rim plane, at the speed of the head that drove it
    i = int(np.argmax(water.poured))
    v, lip = water.velocity[i], water.lips[i]
    t = (v[2] + math.sqrt(v[2] ** 2 + 2 * GRAVITY * (lip[2] - layout.rim_height))) / GRAVITY
    np.testing.assert_allclose(water.landing[i, :2], lip[:2] + v[:2] * t, atol=1e-12)
    assert water.speed[i] == pytest.approx(float(weir_speed(water.head[i], tilt_of(axes[i - 1]))))
    assert water.width[i] == pytest.approx(float(crest_width(water.head[i], tilt_of(axes[i - 1]))))


def test_the_default_pour_lands_in_the_glass(pour):
    assert pour.outcome.landed_share >= 0.9 and pour.outcome.lands_in_glass


def test_moving_the_whole_pour_matches_a_full_plan_of_the_moved_policy(pour):
    moved = plan_pour({"x": 47.0, "y": 42.0, "z": 40.0})
    assert shifted_shares(pour, np.array([[10.0, 0.0, 0.0]]))[0] == pytest.approx(moved.outcome.landed_share,
                                                                                  abs=0.01)
    assert shifted_shares(pour, np.zeros((1, 3)))[0] == pytest.approx(pour.outcome.landed_share)


def test_the_tolerance_map_and_the_picks(pour):
    errors, shares = share_map(pour, span_mm=20, step_mm=5)
    assert shares.shape == (len(errors), len(errors)) and shares[len(errors) // 2, len(errors) // 2] >= 0.9
    radius = tolerance_radius(pour)
    ring = np.array([[radius * math.cos(a), radius * math.sin(a), 0.0] for a in np.linspace(0, 2 * math.pi, 72,
                                                                                            endpoint=False)])
    assert np.all(shifted_shares(pour, ring) >= 0.9)
    picks = np.array([[37.0, 42.0, 40.0], [37.0, 42.0, 40.0], [37.0, 92.0, 40.0]])
    result = picks_that_pour_in(pour, picks)
    assert result["pour_in"] == 2 and result["interval"][0] < 2 / 3 < result["interval"][1]
    assert result["farthest"] == 2 and result["farthest_mm"] == pytest.approx(50.0)  # the pour is at (37, 42)


def test_more_water_than_planned_leaves_earlier_and_faster_but_still_lands(pour):
    """With the reservoir the outflow lags behind the tilt: a glass up to 60% full, poured
    as planned for 25%, still lands at least 90% inside, though from 60% water leaves
    while the glass is carried and lowered, at a higher peak flow."""
    layout = pour.layout
    assert fill_shares(pour, [layout.fill])[0] == pytest.approx(pour.outcome.landed_share)
    assert np.all(fill_shares(pour, [0.1, 0.4, 0.6]) >= 0.9)
    assert spill_tilt(0.6) < abs(layout.pre_tilt) < spill_tilt(layout.fill)
    axes = pour.link_world["glass"][:, :3, 2]
    full = pour_water(pour.water.times, pour.water.lips, axes, 0.6, layout.target, layout.rim_height)
    early = np.isin(pour.timed.phases, ["lift", "carry", "lower"])
    assert full.poured[early].sum() > 0 and pour.water.poured[early].sum() == 0
    assert full.peak_flow() > 2 * pour.water.peak_flow()


@pytest.mark.physics
def test_a_pour_50_mm_off_lands_outside_in_both_verdicts():
    from apbi_lite.robot.physics import simulate_pour

    off = plan_pour({"x": 37.0, "y": -8.0, "z": 40.0})  # 50 mm off in y
    # the sheet, as wide as the crest (up to 48 mm), reaches the opening with its near edge:
    # 18.5% lands in (the quasi-static stream's 0% before the reservoir model)
    assert 0.0 < off.outcome.landed_share < 0.5 and not off.outcome.lands_in_glass
    # the spheres leave as a sheet as wide as the mouth, whose near edge reaches the
    # opening: 18 of 60 land in (the lock's MuJoCo 4.2.0), a miss by the verdict's 90%
    assert simulate_pour(off, particles=60).share < 0.5


@pytest.mark.physics
def test_held_level_a_row_of_spheres_stays_and_turning_on_past_level_drains_it(pour):
    from apbi_lite.robot.physics import simulate_pour

    level = plan_pour(POLICY, Layout(drain_tilt_deg=0.0))  # held level for the same 2 s
    held, drained = simulate_pour(level), simulate_pour(pour)
    assert held.in_source >= 10  # a row along the level glass's wall (physics.py: 15 of 150 on the 300-sample pour)
    assert drained.in_source == 0 and drained.share >= 0.9


@pytest.mark.physics
def test_the_physics_run_is_deterministic_for_a_seed(pour):
    from apbi_lite.robot.physics import simulate_pour

    first, again = simulate_pour(pour, particles=40, seed=3), simulate_pour(pour, particles=40, seed=3)
    assert first.in_target == again.in_target
    np.testing.assert_array_equal(first.positions, again.positions)


def test_an_unreachable_pour_pose_says_which_and_by_how_much():
    with pytest.raises(UnreachablePoseError) as caught:
        plan_pour(POLICY, Layout(target=(1.6, 0.1)))
    message = str(caught.value)
    assert isinstance(caught.value, InputError) and caught.value.field == "policy"
    assert "lip (37, 42, 40) mm" in message and "out of reach" in message
    assert "flange at (" in message and "misses it by" in message


def test_a_pour_into_the_glass_itself_names_the_obstacle():
    with pytest.raises(CollisionError) as caught:
        plan_pour({"x": 37.0, "y": 42.0, "z": 10.0})
    message = str(caught.value)
    assert isinstance(caught.value, InputError) and "\n" not in message
    assert "lip (37, 42, 10) mm" in message and "target glass" in message and "collision-free" in message


def test_a_pour_no_track_can_follow_says_where_it_stops(monkeypatch):
    monkeypatch.setattr("apbi_lite.robot.trajectory.MAX_JOINT_STEP", math.radians(0.01))
    with pytest.raises(UnreachablePoseError) as caught:
        plan_pour(POLICY)
    message = str(caught.value)
    assert "tracks gets through" in message and "stops at waypoint" in message
    assert "flange at (" in message and "joint step" in message


@pytest.mark.parametrize("policy", [{"x": 1, "y": 2}, {"x": 1, "y": 2, "z": "high"}, {"x": 1, "y": 2, "z": math.inf}])
def test_a_malformed_policy_is_an_input_error(policy):
    with pytest.raises(InputError) as caught:
        plan_pour(policy)
    assert caught.value.field == "policy"


def test_the_figures_are_titled_and_labelled_with_units(pour):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        motion = motion_figure(pour)
        assert len(motion.axes) == 3 and motion.get_suptitle() and motion.axes[-1].get_xlabel() == "time (s)"
        assert all("(deg" in ax.get_ylabel() for ax in motion.axes)
        landing = landing_figure({"300 samples": pour}, apbi_lite.paper_task())
        assert "(mm)" in landing.axes[0].get_xlabel() and landing.axes[1].get_xlabel() == "time (s)"
        from matplotlib.patches import Circle

        glass = next(p for p in landing.axes[0].patches if isinstance(p, Circle))
        layout = Layout()
        axis = layout.target_in_policy()
        np.testing.assert_allclose(glass.center, axis, atol=1e-6)  # drawn where it stands
        (x0, x1), (y0, y1) = landing.axes[0].get_xlim(), landing.axes[0].get_ylim()
        r = RADIUS * 1000
        assert x0 < axis[0] - r and x1 > axis[0] + r and y0 < axis[1] - r and y1 > axis[1] + r
        errors, shares = share_map(pour, span_mm=10, step_mm=5)
        tolerance = tolerance_figure(errors, shares, pour, {"300": np.array([[37.0, 42.0, 40.0]])},
                                     {1.0: shares[1]})
        assert all(ax.get_title() for ax in tolerance.axes[:1]) and "(mm)" in tolerance.axes[0].get_xlabel()
    finally:
        plt.close("all")


@pytest.mark.parametrize("z", [-200.0, -300.0])
def test_a_pour_point_on_or_in_the_table_names_the_table_not_the_timing(z):
    """The lip on the table top (z = -200 mm: the rim is 200 mm up) or below it: the held
    glass as planned meets the table, found before IK or timing can fail on it."""
    with pytest.raises(CollisionError) as caught:
        plan_pour({"x": 37.0, "y": 42.0, "z": z})
    message = str(caught.value)
    assert "\n" not in message and "held glass" in message and "the table" in message
    assert "toppra" not in message and "timing" not in message


def test_when_toppra_finds_no_timing_a_blocked_arm_is_named_and_a_clear_one_is_not_called_a_limit(pour, monkeypatch):
    from apbi_lite.robot import trajectory

    def fails(*args):
        raise RuntimeError("toppra's solver returns no timing for this path (the tilt phase)")

    monkeypatch.setattr(trajectory, "time_waypoints", fails)
    raised = Layout(table_height=0.0)  # 50 mm higher: the arm's lowest link (32 mm clear today) cuts into it
    with pytest.raises(CollisionError) as caught:
        trajectory._time_and_pour(pour.policy, raised, pour.waypoints, pour.q)
    assert "cuts" in str(caught.value) and "mm into the table" in str(caught.value)
    with pytest.raises(UnreachablePoseError) as caught:
        trajectory._time_and_pour(pour.policy, pour.layout, pour.waypoints, pour.q)
    message = str(caught.value)
    assert "returns no timing for this path (the tilt phase)" in message
    assert "finds no timing within the joint limits" not in message
    assert "every waypoint is within the joint limits and at least" in message
