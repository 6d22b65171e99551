"""The study's figures and tables (apbi_lite.convergence) against seed-by-seed solves, the
closed form and the 1 mm grid."""

import re

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from apbi_lite import TABLE2, TABLE2_SAMPLES, paper_task, solve, study  # noqa: E402
from apbi_lite.convergence import plots, survey, tables  # noqa: E402
from apbi_lite.convergence import study as convergence_study  # noqa: E402
from apbi_lite.exact import closed_form, dense_grid  # noqa: E402
from apbi_lite.readings import DEFAULT  # noqa: E402
from apbi_lite.results import share_text, wilson_interval  # noqa: E402

TASK = paper_task()


@pytest.fixture(scope="module")
def small():
    return study(TASK, samples=TABLE2_SAMPLES, seeds=25)


def test_convergence_figure_and_png_bytes_keep_working(small):
    fig = plots.convergence_figure(small)
    left, right = fig.axes[:2]
    assert "mm" in left.get_ylabel() and "25 seeds" in left.get_title()
    assert right.get_ylim() == (0, 100)
    assert plots.png_bytes(fig)[:8] == b"\x89PNG\r\n\x1a\n"


def test_table2_for_seed_prints_that_seeds_solves_next_to_the_paper(small):
    for seed in (0, 7):
        lines = tables.table2_for_seed(small, seed).splitlines()[2:]
        assert len(lines) == len(TABLE2_SAMPLES)
        for line, n in zip(lines, TABLE2_SAMPLES):
            numbers = [float(v) for v in re.findall(r"\d+", line)]
            assert numbers[0] == n
            np.testing.assert_array_equal(numbers[1:4], solve(TASK, n, seed).as_array())
            assert tuple(numbers[4:7]) == TABLE2[n]
            assert line.endswith("yes") == (tuple(numbers[1:4]) == TABLE2[n])
    with pytest.raises(ValueError, match="not in this study"):
        tables.table2_for_seed(small, 999)


def test_best_matching_seed_by_brute_force(small):
    matches = [sum(tuple(solve(TASK, n, seed).as_array()) == TABLE2[n] for n in TABLE2_SAMPLES)
               for seed in range(25)]
    np.testing.assert_array_equal(convergence_study.matching_rows(small), matches)
    assert convergence_study.best_matching_seed(small) == (int(np.argmax(matches)), max(matches))


def test_key_figures_report_both_senses_of_settled():
    result = study(TASK, samples=[54, 300], seeds=30)
    text = tables.key_figures(result, counts=(54, 300))
    settled = np.mean([np.abs(solve(TASK, 54, s).as_array() - solve(TASK, 300, s).as_array()).max() <= 2
                       for s in range(30)])
    near = np.mean([np.abs(solve(TASK, 54, s).as_array() - result.optimum).max() <= 2 for s in range(30)])
    line = text.splitlines()[3]
    assert line.split()[0] == "54"
    shares = re.findall(r"\d+\.\d% \[[^\]]+\]", line)  # within 1 mm, within 2 mm, settled, = Table 2
    assert shares[1:3] == [share_text(v, wilson_interval(round(30 * v), 30)) for v in (near, settled)]


def test_drift_table_targets_are_the_closed_form_and_one_per_mm_is_the_grid():
    result = study(TASK, samples=[150, 300], seeds=5)
    lines = tables.drift_table(result).splitlines()
    at_150 = [float(v) for v in lines[1].split()]
    assert at_150[:2] == [150, 1.0]
    np.testing.assert_allclose(at_150[2:5], closed_form(TASK, DEFAULT, 1.0), atol=5e-4)
    np.testing.assert_array_equal(at_150[5:8], dense_grid(TASK, 1.0)[1].policy)
    assert lines[-1].split()[0] == "limit"


def test_value_curves_pass_through_apbis_values():
    sol = solve(TASK, 54, 3)
    samples = [sol.samples[a] for a in TASK.axes]
    curves = convergence_study.value_curves(TASK, samples, DEFAULT, samples)
    for a, axis in enumerate(TASK.axes):
        np.testing.assert_allclose(curves[a], sol.values[axis], rtol=1e-12)
    fine = convergence_study.value_curves(TASK, samples, DEFAULT)
    assert all(f.max() >= sol.values[a].max() for f, a in zip(fine, TASK.axes))


def test_samples_figure_shows_the_solves_pick():
    fig = plots.samples_figure(convergence_study.sample_run(TASK, 54, 3))
    pick = solve(TASK, 54, 3).as_array()
    assert [ax.get_xlabel() for ax in fig.axes] == ["x (mm)", "y (mm)", "z (mm)"]
    assert ", ".join(f"{p:g}" for p in pick) in fig.get_suptitle()


def test_density_figure_plots_the_closed_form():
    fig = plots.density_figure(survey.density_curve(TASK))
    left = fig.axes[0]
    x, y = left.lines[0].get_data()
    i = np.argmin(np.abs(np.log(x)))  # the density nearest 1 per mm
    assert y[i] == pytest.approx(closed_form(TASK, DEFAULT, x[i])[1])
    assert "mm" in left.get_ylabel() and "mm" in fig.axes[1].get_xlabel()


def test_picks_figure_medians(small):
    fig = plots.picks_figure(small)
    assert len(fig.axes) == 3
    _, median = fig.axes[1].lines[0].get_data()
    np.testing.assert_array_equal(median, [np.median(r.picks[:, 1]) for r in small.rows])


def test_sample_explorer_has_release_sliders():
    import ipywidgets as w

    explorer = plots.sample_explorer(TASK)
    sliders = [c for c in explorer.controls.values() if isinstance(c, w.IntSlider)]
    assert [s.value for s in sliders] == [54, 0]
    assert not any(s.continuous_update for s in sliders)
    sliders[0].value = 300  # redraws without raising
    assert explorer.message.value == "" and "300 samples" in explorer.fig.get_suptitle()


def test_near_sample_share_against_the_closed_form_and_a_loop():
    share = convergence_study.near_sample_share(TASK, 54, 1.0, seeds=1000)
    p = 1 - (1 - 2 / 150) ** 54
    assert abs(share - p) < 3 * np.sqrt(p * (1 - p) / 1000)
    y_opt = closed_form(TASK)[1]
    loop = np.mean([np.any(np.abs(solve(TASK, 54, s).samples["y"] - y_opt) <= 1) for s in range(50)])
    assert convergence_study.near_sample_share(TASK, 54, 1.0, seeds=50) == pytest.approx(loop)


def test_unchanged_share_by_brute_force(small):
    same = [len({tuple(solve(TASK, n, seed).as_array()) for n in (54, 60, 80, 100)}) == 1 for seed in range(25)]
    assert convergence_study.unchanged_share(small, (54, 60, 80, 100)) == pytest.approx(np.mean(same))


def test_top_picks_counts_seeds_by_solving_each(small):
    picks = [tuple(solve(TASK, 300, seed).as_array()) for seed in range(25)]
    (best, count), = [max(((p, picks.count(p)) for p in set(picks)), key=lambda pc: (pc[1], [-v for v in pc[0]]))]
    lines = tables.top_picks(small, 300, k=1).splitlines()
    assert lines[0].endswith("(" + ", ".join(f"{v:g}" for v in best) + ") "
                             + share_text(count / 25, wilson_interval(count, 25)))
    y = [p[1] for p in picks]
    top_y = max(set(y), key=lambda v: (y.count(v), -v))
    assert lines[2].startswith(f"  y: {top_y:g} mm {y.count(top_y) / 25:.1%}")


def test_spread_table_rows_are_the_studys_statistics(small):
    lines = tables.spread_table(small, (54, 300)).splitlines()
    assert len(lines) == 3 and lines[0].split()[:4] == ["samples", "p5", "median", "p95"]
    for line, n in zip(lines[1:], (54, 300)):
        row, cells = small.row(n), line.split()
        assert cells[0] == str(n) and cells[2] == f"{row.median_error_mm:.2f}" and cells[3] == f"{row.p95_error_mm:.2f}"
        assert cells[4] == f"{row.distance.max():.2f}" and cells[5] == f"{row.within(1):.1%}"
        assert [float(v) for v in cells[-3:]] == list(np.median(row.picks, axis=0))


def test_error_slopes_figure_draws_the_reference_slopes_through_the_median(small):
    fig = plots.error_slopes_figure(small, anchor=54)
    (ax,) = fig.axes
    assert ax.get_xscale() == ax.get_yscale() == "log"
    lines = {line.get_label(): line for line in ax.get_lines()}
    n = np.array([r.evaluations for r in small.rows], dtype=float)
    median = np.array([np.median(r.distance) for r in small.rows])
    at = int(np.flatnonzero(n == 54)[0])
    np.testing.assert_allclose(lines["slope 1/n"].get_ydata() * n, median[at] * 54)
    np.testing.assert_allclose(lines["slope 1/sqrt(n)"].get_ydata() * np.sqrt(n), median[at] * np.sqrt(54))
    matplotlib.pyplot.close(fig)


def test_quantile_interval_covers_the_population_quantile_at_its_level():
    """Order-statistic intervals for the median and the 95th percentile of a uniform(0, 1)
    population cover the true 0.5 and 0.95 in at least ~95% of 400 samples of 200; the
    point estimate alone (a zero-width interval), the negative control, almost never does."""
    from apbi_lite.convergence.study import quantile_interval

    rng = np.random.default_rng(1)
    for q in (0.5, 0.95):
        hits = zero_width = 0
        for _ in range(400):
            x = rng.uniform(size=200)
            lo, hi = quantile_interval(x, q)
            hits += lo <= q <= hi
            zero_width += np.quantile(x, q) == q
        assert hits / 400 >= 0.93 and zero_width == 0


def test_noise_free_errors_against_a_loop_with_the_integral_by_trapezoid():
    """Each seed's pick with the backup replaced by n / 150 x the integral of R Z (here by
    trapezoid, not the closed form), by plain loops over axes, observers and samples; the
    study's own picks (the summed backup) differ for some seeds, so the comparison can fail."""
    from apbi_lite.algorithm import SensorGaussians
    from apbi_lite.convergence.study import noise_free_errors, uniform_study
    from apbi_lite.exact import closed_form
    from apbi_lite.sampling import uniform_samples

    task, n, seeds = paper_task(), 54, range(12)
    g = SensorGaussians.of(task)
    grid = np.linspace(0.0, 150.0, 150_001)
    optimum = closed_form(task)
    expected = []
    for seed in seeds:
        u = [np.asarray(s)[0] for s in uniform_samples(task, n, [seed])]
        pick = []
        for a in range(3):
            alpha = [0.0] * 3 if a == 2 else [
                n / 150 * np.trapezoid(g.reward(a + 1, grid) * g.belief(a + 1, grid)[o], grid) for o in range(3)]
            values = [sum(g.belief(a, u[a])[o][k] * (g.reward(a, u[a])[k] + task.gamma * alpha[o]) for o in range(3))
                      for k in range(n)]
            pick.append(u[a][int(np.argmax(values))])
        expected.append(np.linalg.norm(np.array(pick) - optimum))
    got = noise_free_errors(task, [n], seeds)[n]
    assert got == pytest.approx(expected, abs=1e-9)
    assert not np.allclose(uniform_study(task, [n], seeds).row(n).distance, expected)
