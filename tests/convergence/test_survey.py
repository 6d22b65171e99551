"""The table of readings (apbi_lite.convergence.survey) against independent references: APBI itself
on grids with repeated points or on many rounded samples, brute-force grids built from
the Gaussians directly, and seed-by-seed solves."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from apbi_lite import gaussian, paper_task, solve
from apbi_lite import task as task_module
from apbi_lite.algorithm import apbi
from apbi_lite.convergence import survey, tables
from apbi_lite.errors import InputError
from apbi_lite.exact import closed_form, dense_grid, grid_samples
from apbi_lite.readings import DEFAULT, OPTIONS, Reading
from apbi_lite.results import share_text, wilson_interval
from apbi_lite.sampling import uniform_samples
from apbi_lite.walkthrough import tables as walkthrough_tables

TASK = paper_task()


def repeated_grid(k: int, step: float = 1.0) -> list[np.ndarray]:
    """Every grid point of 0..150 mm repeated k times: a sample set of density k / step
    per mm with no randomness (APBI's summed backup sees each point k times)."""
    return [np.repeat(g, k) for g in grid_samples(TASK, step)]


# --- rounding ---------------------------------------------------------------------------

def test_round_half_up_sends_halves_up():
    np.testing.assert_array_equal(survey.round_half_up([42.5, 42.4999, 36.5, 39.902, 0.5]), [43, 42, 37, 40, 1])


@given(st.floats(min_value=-1e4, max_value=1e4, allow_nan=False))
def test_flip_margin_is_the_signed_distance_to_the_nearest_half(v):
    m = float(survey.flip_margin(v))
    assert -0.5 <= m <= 0.5  # < 0.5 but for float rounding of tiny v
    nearest_half = min((math.floor(v) + 0.5, math.floor(v) - 0.5, math.ceil(v) + 0.5), key=lambda h: abs(v - h))
    assert abs(m) == pytest.approx(abs(v - nearest_half), abs=1e-9)
    assert float(survey.round_half_up(v)) == math.floor(v) + (1 if m >= 0 else 0)


# --- the whole-millimetre optimum ---------------------------------------------------

@pytest.mark.parametrize("reading", [r for r in survey.all_readings() if r.rounding == "1mm"], ids=Reading.label)
def test_whole_mm_optimum_at_one_per_mm_is_apbi_on_the_1mm_grid(reading):
    picks, tie = survey.whole_mm_optimum(TASK, reading, density=1.0)
    _, grid = dense_grid(TASK, 1.0, reading)
    np.testing.assert_array_equal(picks[~tie], grid.policy[~tie])


def test_whole_mm_optimum_is_where_many_rounded_samples_go():
    """20000 samples rounded to 1 mm (about 133 per mm): every seed picks the limit."""
    picks = apbi(TASK, uniform_samples(TASK, 20_000, np.arange(4), DEFAULT), DEFAULT).policy
    limit, tie = survey.whole_mm_optimum(TASK, DEFAULT)
    assert not tie.any()
    np.testing.assert_array_equal(picks, np.tile(limit, (4, 1)))
    np.testing.assert_array_equal(limit, [37, 43, 40])


def test_whole_mm_crossing_density_is_where_a_repeated_grid_flips_y():
    rho = survey.whole_mm_crossing_density(TASK, "y", 42.0, 43.0)
    assert 20 < rho < 40  # thousands of samples: 150 rho
    below, above = math.floor(rho * 0.8), math.ceil(rho * 1.25)
    assert apbi(TASK, repeated_grid(below)).policy[1] == 42
    assert apbi(TASK, repeated_grid(above)).policy[1] == 43


def test_crossing_density_is_where_a_fine_grids_y_crosses_425():
    rho = survey.crossing_density(TASK, "y", 42.5)
    assert closed_form(TASK, DEFAULT, rho)[1] == pytest.approx(42.5, abs=1e-9)
    _, low = dense_grid(TASK, 1 / (0.5 * rho))
    _, high = dense_grid(TASK, 1 / (2 * rho))
    assert low.policy[1] < 42.5 < high.policy[1]


def test_crossing_density_says_when_nothing_crosses():
    with pytest.raises(InputError, match="does not change"):
        survey.crossing_density(TASK, "y", 42.5, DEFAULT.with_(backup="mean"))


# --- ties -----------------------------------------------------------------------------

def test_max_reading_ties_z_between_two_mirrored_observers():
    """Observers 1 and 2 see z as [33, 40] and [38, 45], mirror images about the main
    sensor's midpoint 39: under the max each gives the same peak, at 37.94 and 40.06."""
    reading = DEFAULT.with_(observations="max")
    assert list(survey.optimum_ties(TASK, reading)) == [False, False, True]
    assert not survey.optimum_ties(TASK, DEFAULT).any()
    u = np.linspace(30, 48, 180_001)
    g = [gaussian.from_interval(*TASK.observers[o]["z"], 4.0) for o in range(3)]
    main = gaussian.from_interval(*TASK.main["z"], 4.0)
    peaks = [gaussian.pdf(u, *g[o]) * gaussian.pdf(u, *main) for o in range(3)]
    best = [u[np.argmax(p)] for p in peaks[:2]]
    assert best == pytest.approx([37.941, 40.059], abs=1e-3)
    assert peaks[0].max() == pytest.approx(peaks[1].max(), rel=1e-8)


def test_converges_to_breaks_a_max_tie_as_finite_n_does():
    """Under the max, y's limit is observer 1's midpoint 42.5, a tie between 42 and 43;
    at every finite n the reward (main sensor, midpoint 42) tips it to 42."""
    reading = DEFAULT.with_(observations="max")
    limit, tie = survey.whole_mm_optimum(TASK, reading)
    assert tie[1]
    picks, tie = survey.converges_to(TASK, reading)
    assert picks[1] == 42 and not tie[1]
    assert apbi(TASK, repeated_grid(200), reading).policy[1] == 42


# --- the table ------------------------------------------------------------------------

def test_all_readings_cover_every_choice_once():
    readings = survey.all_readings()
    assert len(readings) == len(set(readings)) == 5 * 2 * 3 * 2
    assert {r.sample_sets for r in readings} == {"shared"}
    assert len(survey.all_readings(OPTIONS["sample_sets"])) == 120


def test_default_row():
    (row,) = survey.readings_table(TASK, [DEFAULT], seeds=0)
    np.testing.assert_allclose(row.optimum, [36.588, 42.534, 39.902], atol=1e-3)
    assert row.reproduces
    np.testing.assert_array_equal(row.converges_to, [37, 43, 40])
    np.testing.assert_array_equal(row.grid_1mm, [37, 42, 40])
    np.testing.assert_allclose(row.margin, row.optimum - [36.5, 42.5, 39.5])
    assert row.share_at_n is None


def test_share_at_300_is_the_share_of_seeds_solving_to_the_papers_optimum():
    (row,) = survey.readings_table(TASK, [DEFAULT], seeds=40)
    hits = [np.array_equal(solve(TASK, 300, seed).as_array(), [37, 43, 40]) for seed in range(40)]
    assert row.share_at_n == pytest.approx(np.mean(hits))


def test_which_readings_reproduce_the_papers_optimum():
    """Rounded half up, only the summed observations and summed backup do, with any sigma
    rule but the narrowest; no reading's 1 mm grid gives y = 43."""
    rows = survey.readings_table(TASK, seeds=0)
    reproducing = {(r.reading.sigma, r.reading.observations, r.reading.backup) for r in rows if r.reproduces}
    assert reproducing == {(s, "sum", "sum") for s in ("1.5-sigma", "2-sigma", "3-sigma", "uniform-variance")}
    assert all(r.grid_1mm[1] == 42 for r in rows)


def test_format_readings_table_has_a_line_per_row_and_marks_the_default():
    rows = survey.readings_table(TASK, seeds=0)
    text = tables.format_readings_table(rows)
    lines = text.splitlines()
    assert len(lines) == 2 + len(rows)
    assert sum(line.startswith("*") for line in lines) == 1
    assert "36.588  42.534  39.902" in next(line for line in lines if line.startswith("*"))


def test_readings_table_rejects_a_reported_optimum_of_the_wrong_size():
    with pytest.raises(InputError, match="one value per axis"):
        survey.readings_table(TASK, [DEFAULT], seeds=0, reported=(37, 43))


# --- density, gamma, horizon order, Definition 6 ------------------------------------

def test_density_sweep_rises_toward_the_limit():
    rows = survey.density_sweep(TASK)
    assert [r.density for r in rows] == list(survey.SHOWN_DENSITIES) + [None]
    assert rows[1].samples == pytest.approx(54, abs=0.5)
    y = [r.optimum[1] for r in rows]
    assert all(a < b for a, b in zip(y, y[1:]))
    np.testing.assert_array_equal(rows[-1].optimum, closed_form(TASK))
    assert "limit" in tables.format_density_sweep(rows)


def test_only_gamma_times_density_matters():
    """APBI on the 1 mm grid with every point twice and gamma 0.45 is APBI on the plain
    grid with gamma 0.9: the summed backup doubles, gamma halves."""
    twice = apbi(task_module.with_gamma(TASK, 0.45), repeated_grid(2))
    once = apbi(task_module.with_gamma(TASK, 0.9), repeated_grid(1))
    for a in range(3):
        np.testing.assert_allclose(twice.values[a][::2], once.values[a], rtol=1e-12)
    np.testing.assert_allclose(closed_form(task_module.with_gamma(TASK, 0.45), DEFAULT, 2.0),
                               closed_form(task_module.with_gamma(TASK, 0.9), DEFAULT, 1.0), atol=1e-9)


def test_gamma_sweep_limit_does_not_depend_on_gamma():
    rows = survey.gamma_sweep(TASK, (0.3, 0.6, 0.95, 0.99))
    for r in rows:
        np.testing.assert_allclose(r.limit, closed_form(TASK), atol=1e-9)
    assert rows[0].at_1_per_mm[0] > rows[-1].at_1_per_mm[0]  # less gamma, more pull from the reward
    assert "1 mm grid" in tables.format_gamma_sweep(rows)


def test_horizon_orders_last_axis_has_no_backup():
    no_backup = survey.without_backup(TASK)
    rows = survey.horizon_orders(TASK)
    assert len(rows) == 6
    for order, optimum in rows:
        last = TASK.axes.index(order[-1])
        assert optimum[last] == pytest.approx(no_backup[last], abs=1e-9)
    np.testing.assert_allclose(dict(rows)[("x", "y", "z")], closed_form(TASK), atol=1e-12)


def test_reordered_keeps_each_axis_its_sensors():
    t = task_module.reordered(TASK, ("z", "y", "x"))
    assert t.axes == ("z", "y", "x")
    assert t.main == TASK.main and t.observers == TASK.observers and t.ranges == TASK.ranges
    with pytest.raises(InputError, match="permutation"):
        task_module.reordered(TASK, ("x", "y"))


def test_without_backup_is_definition_6_read_literally():
    """V = sum_o sum_u b R + gamma alpha': the added backup is the same for every u, so
    the pick is the argmax of sum_o b_o(u) R(u), found here by brute force."""
    u = np.linspace(0, 150, 150_001)
    expected = []
    for axis in TASK.axes:
        reward = gaussian.pdf(u, *gaussian.from_interval(*TASK.main[axis], 4.0))
        belief = sum(gaussian.pdf(u, *gaussian.from_interval(*o[axis], 4.0)) for o in TASK.observers)
        expected.append(u[np.argmax(belief * reward + 0.95 * 123.0)])
    np.testing.assert_allclose(survey.without_backup(TASK), expected, atol=1e-3)


def test_sensor_table_shows_the_gaussians_apbi_uses():
    from apbi_lite.algorithm import SensorGaussians

    text = walkthrough_tables.sensor_table(TASK, DEFAULT)
    g = SensorGaussians.of(TASK, DEFAULT)
    main = text.splitlines()[2]
    assert main.startswith("main") and f"{g.main_mean[1]:.2f}" in main and f"{g.main_sd[1]:.2f}" in main
    assert "observer 2" in text and f"{g.obs_sd[1, 0]:.2f}" in text.splitlines()[4]


def test_format_horizon_orders_marks_the_orders_that_reproduce():
    text = tables.format_horizon_orders(survey.horizon_orders(TASK))
    assert sum(line.endswith("yes") for line in text.splitlines()) == 2
    assert text.splitlines()[1].startswith("x -> y -> z")


def test_format_reproducing_lists_exactly_the_reproducing_readings():
    rows = survey.readings_table(TASK, seeds=0)
    lines = tables.format_reproducing(rows).splitlines()
    listed = lines[1:-1]
    assert len(listed) == sum(r.reproduces for r in rows) > 0
    default = next(r for r in rows if r.reading == DEFAULT)
    assert any(line.split()[:2] == ["2-sigma", "sum/sum/1mm"] and f"y {default.margin[1]:+.3f}" in line
               for line in listed)
    assert lines[-1] == (f"readings whose 1 mm grid gives y = 43: {sum(r.grid_1mm[1] == 43 for r in rows)} "
                         f"of {len(rows)}")
    shared = survey.readings_table(TASK, [DEFAULT], seeds=20, samples=300)
    last = tables.format_reproducing(shared).splitlines()[-1]
    k = round(20 * shared[0].share_at_n)
    assert last.endswith(f"300-sample pick is (37, 43, 40): {share_text(k / 20, wilson_interval(k, 20))} of 20 seeds")


def test_compare_rows_sees_a_change_and_no_change():
    rows = survey.readings_table(TASK, [DEFAULT], seeds=0)
    assert survey.compare_rows(rows, rows) == (0.0, False)
    other = survey.readings_table(TASK, [DEFAULT.with_(backup="mean")], seeds=0)
    largest, changed = survey.compare_rows(rows, other)
    assert changed and largest == pytest.approx(np.abs(rows[0].optimum - other[0].optimum).max())


def test_variations_table_names_the_changed_option_and_its_closed_form():
    rows = survey.readings_table(TASK, [DEFAULT] + DEFAULT.variations(), seeds=0)
    lines = tables.format_variations_table(rows).splitlines()[2:]
    assert lines[0].startswith("* (none)") and len(lines) == 1 + len(DEFAULT.variations())
    for line, reading in zip(lines[1:], DEFAULT.variations()):
        (changed,) = [f"{k}={v}" for k, v in reading.to_dict().items() if getattr(DEFAULT, k) != v]
        assert line.split()[0] == changed
        assert [float(v) for v in line.split("|")[1].split()] == pytest.approx(closed_form(TASK, reading), abs=6e-4)


def _dense_limit_y_by_hand(task, grid):
    """y's dense-limit objective under the default reading, from the Gaussians directly:
    sum_o c_o b_{y,o}(u), with c_o = the integral of R_z Z_{z,o} over 0..150 (trapezoid),
    the reward term having vanished against the summed backup."""
    sd = lambda lo, hi: (hi - lo) / 4  # noqa: E731  (2-sigma)
    z = np.linspace(0.0, 150.0, 300_001)
    main_z = task.main["z"]
    r_z = gaussian.pdf(z, sum(main_z) / 2, sd(*main_z))
    total = np.zeros_like(grid)
    for obs in task.observers:
        c = np.trapezoid(r_z * gaussian.pdf(z, sum(obs["z"]) / 2, sd(*obs["z"])), z)
        total += c * gaussian.pdf(grid, sum(obs["y"]) / 2, sd(*obs["y"]))
    return total


def test_the_main_sensor_on_z_flips_y_between_its_two_peaks_where_a_hand_built_objective_does():
    """The jump of notebook 04: moving the main sensor's z interval moves y's optimum from
    near 42.5 to near 39.0 mm. The shift found by bisection on the closed form agrees with
    y's objective built by hand on a 0.001 mm grid, and the negative control (the mean
    backup, whose reward keeps y near its own main sensor) has no jump to find."""
    shift = survey.jump_shift(TASK, DEFAULT, "z", "y", 0.0, 1.0)
    grid = np.arange(30.0, 50.0, 0.001)
    for s, near in ((shift - 2e-3, 42.5), (shift + 2e-3, 39.0)):
        by_hand = grid[np.argmax(_dense_limit_y_by_hand(survey.moved_main(TASK, "z", s), grid))]
        assert abs(by_hand - near) < 0.1, (s, by_hand)
        assert survey.main_sensor_sweep(TASK, DEFAULT, "z", [s])[0, 1] == pytest.approx(by_hand, abs=2e-3)
    with pytest.raises(InputError, match="does not jump"):
        survey.jump_shift(TASK, DEFAULT.with_(backup="mean"), "z", "y", 0.0, 1.0)


def test_mode_heights_show_the_tie_that_observations_max_breaks_on_z():
    """Under observations=max observers 1 and 2 mirror each other about the main sensor on z:
    their peaks are equally high, and 0.01 mm of the main sensor decides between them."""
    best = DEFAULT.with_(observations="max")
    (m1, h1), (m2, h2), _ = survey.mode_heights(TASK, best, "z")
    assert h1 == pytest.approx(h2, rel=1e-9) and m2 - m1 > 2.0
    (_, k1), (_, k2), _ = survey.mode_heights(survey.moved_main(TASK, "z", 0.01), best, "z")
    assert k2 > k1 * 1.001
    assert len(survey.mode_heights(TASK, DEFAULT, "z")) == 1   # the sum: one mixture, no tie to break
