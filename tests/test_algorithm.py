"""APBI itself: the vectorised code against the literal transcription of Algorithms 1-4,
a hand-computed value, and properties any reading must keep."""

import itertools
import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from apbi_lite import gaussian
from apbi_lite.algorithm import AtSamples, SensorGaussians, apbi, observer_values
from apbi_lite.exact import axis_objectives
from apbi_lite.literal import LiteralTrace, apbi_literal
from apbi_lite.readings import DEFAULT, LATER_OPTIONS, OPTIONS, Reading
from apbi_lite.sampling import uniform_samples
from apbi_lite.solver import solve
from apbi_lite.task import paper_task, task_from_dict

ALL_READINGS = [Reading(*combo) for combo in itertools.product(*OPTIONS.values())]
#: The literal transcription is O(n^2) per call: every combination of the first five
#: options (the later ones at their defaults), each later option alone, and a fixed
#: sample of the full product, rather than all of its combinations.
FIRST_FIVE = [r for r in ALL_READINGS if all(getattr(r, f) == getattr(DEFAULT, f) for f in LATER_OPTIONS)]
CHECKED = FIRST_FIVE + DEFAULT.variations() + random.Random(0).sample(ALL_READINGS, 60)


def test_the_checked_readings_cover_every_option():
    for name, choices in OPTIONS.items():
        assert {getattr(r, name) for r in CHECKED} == set(choices), name


@pytest.mark.parametrize("reading", CHECKED, ids=lambda r: r.label())
def test_vectorised_picks_the_same_samples_as_the_literal_transcription(reading):
    task = paper_task()
    for seed in (0, 1):
        samples = uniform_samples(task, 25, seed, reading)
        fast = apbi(task, samples, reading)
        policy, values = apbi_literal(task, samples, reading)
        assert list(fast.policy) == policy
        for v_fast, v_literal in zip(fast.values, values):
            np.testing.assert_allclose(v_fast, v_literal, rtol=1e-12, atol=0)


@pytest.mark.parametrize("reading", [DEFAULT, *DEFAULT.variations()], ids=lambda r: r.label())
def test_gaussians_evaluated_once_for_the_largest_count_serve_every_smaller_one(reading):
    """uniform_study evaluates each seed's Gaussians at its largest count once and slices
    them for the smaller counts (nested draws): the same values, to the last bit."""
    task = paper_task()
    sensors = SensorGaussians.of(task, reading)
    samples = uniform_samples(task, 300, range(40), reading)
    once = AtSamples.of(sensors, samples)
    for n in (1, 20, 54, 299, 300):
        first = [u[:, :n] for u in samples]
        fresh, sliced = apbi(task, first, reading, sensors), apbi(task, first, reading, sensors, once.first(n))
        assert np.array_equal(fresh.index, sliced.index)
        assert all(np.array_equal(a, b) for a, b in zip(fresh.values, sliced.values))


def test_the_value_of_one_sample_by_hand():
    """Two samples, default reading: V_x(u) = sum_o b_o(u) (R(u) + gamma sum_u' R_y(u') Z_y,o(u'))."""
    task = paper_task()
    u = np.array([37.0, 60.0])
    sd = lambda lo, hi: (hi - lo) / 4  # noqa: E731 - the 2-sigma rule, written out
    n = lambda v, lo, hi: gaussian.pdf(v, (lo + hi) / 2, sd(lo, hi))  # noqa: E731
    obs_x, obs_y = [o["x"] for o in task.observers], [o["y"] for o in task.observers]
    alpha_y = [sum(n(v, 40, 44) * n(v, *oy) for v in u) for oy in obs_y]
    expected = sum(n(37.0, *ox) * (n(37.0, 35, 44) + 0.95 * a) for ox, a in zip(obs_x, alpha_y))
    v_x = observer_values(task, [u, u, u])[0].sum(axis=0)
    assert v_x[0] == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize("change", [{"next_value": "shared"}, {"reward_term": "per-sample"}, {"backup": "riemann"},
                                    {"horizon_reset": "no"}])
def test_the_value_of_one_sample_by_hand_under_each_later_reading(change):
    """As above, with each later option written out: a shared alpha' whose Z is the
    observers' mixture, the reward counted n times, the sum times the spacing 150 / n,
    or the first observer alone."""
    task, reading = paper_task(), DEFAULT.with_(**change)
    u = np.array([37.0, 60.0])
    n = lambda v, lo, hi: gaussian.pdf(v, (lo + hi) / 2, (hi - lo) / 4)  # noqa: E731 - 2-sigma rule
    obs_x, obs_y = [o["x"] for o in task.observers], [o["y"] for o in task.observers]
    if reading.horizon_reset == "no":
        obs_x, obs_y = obs_x[:1], obs_y[:1]
    alpha_y = [sum(n(v, 40, 44) * n(v, *oy) for v in u) for oy in obs_y]
    if reading.next_value == "shared":
        alpha_y = [sum(n(v, 40, 44) * sum(n(v, *oy) for oy in obs_y) / 3 for v in u)] * 3
    if reading.backup == "riemann":
        alpha_y = [a * 150 / 2 for a in alpha_y]
    reward = n(37.0, 35, 44) * (2 if reading.reward_term == "per-sample" else 1)
    expected = sum(n(37.0, *ox) * (reward + 0.95 * a) for ox, a in zip(obs_x, alpha_y))
    v_x = observer_values(task, [u, u, u], reading)[0].sum(axis=0)
    assert v_x[0] == pytest.approx(expected, rel=1e-13)


def test_the_last_axis_has_no_backup():
    task = paper_task()
    u = np.array([38.0, 39.0, 41.0])
    v_z = observer_values(task, [u, u, u])[2]
    b = np.array([gaussian.pdf(u, sum(o["z"]) / 2, (o["z"][1] - o["z"][0]) / 4) for o in task.observers])
    np.testing.assert_allclose(v_z, b * gaussian.pdf(u, 39, 1.5), rtol=1e-13)


def test_trace_records_every_horizon_and_observation():
    trace = LiteralTrace()
    apbi_literal(paper_task(), [[30.0, 40.0]] * 3, DEFAULT, trace)
    assert [(r["h"], r["axis"], r["o"]) for r in trace.rows] == [
        (h, "xyz"[3 - h], o) for o in range(3) for h in (3, 2, 1)]
    assert trace.rows[2]["alpha_next"] == 0.0  # h = 1 (z) backs up nothing


# Random tasks for the properties: intervals inside a 0..150 range on each axis.
interval = st.tuples(st.floats(10, 120), st.floats(2, 25)).map(lambda t: [t[0], t[0] + t[1]])
sensor = st.fixed_dictionaries({a: interval for a in "xyz"})
tasks = st.builds(
    lambda main, obs, gamma: task_from_dict({"range": {a: [0, 150] for a in "xyz"}, "main": main,
                                             "observers": obs, "gamma": gamma}),
    sensor, st.lists(sensor, min_size=1, max_size=4), st.floats(0, 0.99))
readings = st.sampled_from(ALL_READINGS)


@settings(max_examples=60, deadline=None)
@given(tasks, readings, st.integers(0, 2**32 - 1), st.integers(1, 120))
def test_the_policy_is_always_one_of_the_samples(task, reading, seed, n):
    result = solve(task, n_samples=n, seed=seed, reading=reading)
    for axis in task.axes:
        assert result.policy[axis] in result.samples[axis]


@settings(max_examples=40, deadline=None)
@given(tasks, st.floats(-8, 8), st.sampled_from([r for r in ALL_READINGS if r.rounding == "none"]))
def test_moving_every_interval_moves_the_optimum_by_the_same_amount(task, shift, reading):
    moved = task.to_dict()
    for key in ("main", "observers"):
        for sensor_ in ([moved[key]] if key == "main" else moved[key]):
            for a in sensor_:
                sensor_[a] = [v + shift for v in sensor_[a]]
    for a in moved["range"]:
        moved["range"][a] = [v + shift for v in moved["range"][a]]
    before = solve(task, method="closed-form", reading=reading).as_array()
    after = solve(task_from_dict(moved), method="closed-form", reading=reading).as_array()
    # shifted back, the moved task's optimum is an optimum of the original: as high as its own
    # (where two peaks tie exactly, round-off may pick either, so positions alone would not do)
    for mixtures, b, a in zip(axis_objectives(task, reading), before, after - shift):
        best = max(m(b) for m in mixtures)
        assert max(m(a) for m in mixtures) == pytest.approx(best, rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(interval, st.integers(1, 4), readings)
def test_sensors_that_all_agree_give_their_midpoint(iv, observers, reading):
    same = {a: iv for a in "xyz"}
    task = task_from_dict({"range": {a: [0, 150] for a in "xyz"}, "main": same, "observers": [same] * observers})
    np.testing.assert_allclose(solve(task, method="closed-form", reading=reading).as_array(), sum(iv) / 2, atol=1e-7)


def test_an_unknown_later_option_is_one_named_error():
    from apbi_lite.errors import InputError

    with pytest.raises(InputError, match="reading.reward_term: unknown option 'twice'"):
        Reading(reward_term="twice")
