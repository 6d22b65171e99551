"""The ablation (``prior``), the non-adaptive designs, distinct points, and the
evaluations-to-95% thresholds with their bootstrap intervals, each against an
independent computation."""

import json

import numpy as np
import pytest
from scipy import stats
from scipy.stats import qmc

from apbi_lite import adaptive as A
from apbi_lite import share_within, study
from apbi_lite.adaptive import runs, schemes
from apbi_lite.cli import main
from apbi_lite.errors import InputError
from apbi_lite.exact import closed_form
from apbi_lite.results import wilson_interval
from apbi_lite.sampling import uniform_samples
from apbi_lite.task import paper_task


def test_prior_is_belief_s_first_stage_alone():
    """Given the same random numbers, the ablation's k points are the belief scheme's
    first round at a budget of 2k, and it spends its whole budget in one round."""
    uniforms = runs.seed_uniforms(range(30), 3, 30)
    for a, problem in enumerate(A.axis_problems(paper_task())):
        prior = schemes.search_prior(problem, 15, uniforms[:, a])
        belief = schemes.search_belief(problem, 30, uniforms[:, a])
        assert np.all(prior.rounds == 0) and prior.points.shape == (30, 15)
        np.testing.assert_array_equal(prior.points, belief.points[:, belief.rounds == 0])


def test_prior_draws_follow_the_observers_belief():
    """Many draws on one axis against the truncated belief mixture's CDF written with
    scipy.stats.norm (a Kolmogorov-Smirnov test): the ablation samples what it says."""
    problem = A.axis_problems(paper_task())[1]
    trace = schemes.search_prior(problem, 4000, runs.seed_uniforms([7], 1, 4000)[:, 0])

    def cdf(x):
        parts = [(stats.norm.cdf(x, m, s) - stats.norm.cdf(problem.lo, m, s))
                 / (stats.norm.cdf(problem.hi, m, s) - stats.norm.cdf(problem.lo, m, s))
                 for m, s in zip(problem.belief_means, problem.belief_sds)]
        return np.mean(parts, axis=0)
    assert stats.kstest(trace.points[0], cdf).pvalue > 0.01


def test_designs_place_their_points_as_documented():
    n = 12
    unit = A.unit_design("stratified", n, [4, 5], 3)
    assert unit.shape == (2, 3, n) and np.all(np.floor(unit * n) == np.arange(n))  # one point per stratum
    lattice = A.unit_design("lattice", n, [4], 3)[0]
    np.testing.assert_allclose(np.diff(np.sort(lattice, axis=-1), axis=-1), 1 / n)  # a comb, shifted as a whole
    with pytest.warns(UserWarning):  # scipy's own engine, drawn here directly (12 is not a power of 2)
        expected = qmc.Sobol(d=3, scramble=True, seed=4).random(n).T
    np.testing.assert_array_equal(A.unit_design("sobol", n, [4], 3)[0], expected)
    np.testing.assert_array_equal(A.unit_design("sobol", n, [4, 9], 3)[0], expected)  # not moved by other seeds
    with pytest.raises(InputError, match="^method:"):
        A.unit_design("halton", n, [0], 3)


@pytest.mark.parametrize("design", A.DESIGNS)
def test_a_design_s_study_picks_the_best_of_its_points_on_the_limit_objective(design):
    task = paper_task()
    result = A.study_design(task, [7, 20], [0, 1, 2], design)
    problems = A.axis_problems(task)
    for row in result.rows:
        unit = A.unit_design(design, row.samples, [0, 1, 2], 3)
        for a, problem in enumerate(problems):
            x = problem.lo + unit[:, a] * (problem.hi - problem.lo)
            best = x[np.arange(3), problem.objective.value(x).argmax(axis=1)]
            np.testing.assert_allclose(row.picks[:, a], best)
    np.testing.assert_allclose(result.optimum, closed_form(task))
    assert result.method == design and result.rows[0].samples == 7


def test_study_dispatches_the_designs_and_the_cli_runs_them_and_the_ablation(capsys):
    direct = A.study_design(paper_task(), [30], 20, "lattice")
    via = study(paper_task(), [30], 20, method="lattice")
    np.testing.assert_array_equal(direct.rows[0].picks, via.rows[0].picks)
    assert main(["study", "--method", "sobol", "--samples", "20,40", "--seeds", "10", "--json"]) == 0
    assert [r["samples"] for r in json.loads(capsys.readouterr().out)] == [20, 40]
    assert main(["study", "--method", "adaptive", "--scheme", "prior", "--budget", "20", "--seeds", "10",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)[0]["budget"] == 20
    with pytest.raises(SystemExit) as exit_:
        main(["study", "--method", "halton"])
    assert exit_.value.code == 2 and "--method" in capsys.readouterr().err


def test_distinct_points_of_whole_mm_draws_match_the_occupancy_formula():
    """n uniform draws on 0..150 rounded half up to whole mm land on 151 cells, the two
    end ones half a millimetre wide: the expected number of distinct values is
    sum over cells of 1 - (1 - p_cell)^n, about 131 at n = 306."""
    mean = A.distinct_points(uniform_samples(paper_task(), 306, range(2000))[0]).mean()
    cells = np.full(151, 1.0 / 150)
    cells[[0, -1]] = 0.5 / 150
    assert mean == pytest.approx(np.sum(1 - (1 - cells) ** 306), abs=0.3)
    np.testing.assert_array_equal(A.distinct_points(np.array([[1.0, 1.0, 2.0], [3.0, 4.0, 5.0]])), [2, 3])


def test_share_text_is_the_share_with_its_wilson_interval():
    errors = np.zeros((40, 3))
    errors[:4, 1] = 2.0  # 36 of 40 within 1 mm on every axis
    low, high = wilson_interval(36, 40)
    assert A.share_text(errors) == f"90.0% [{100 * low:.1f}, {100 * high:.1f}]"
    assert share_within(errors, 1.0) == 0.9
    # 40 of 40 by hand: z = 1.96, centre (40 + z^2/2) / (40 + z^2), half-width z sqrt(z^2/4) / (40 + z^2)
    z = 1.959963984540054
    lower = (40 + z * z / 2 - z * np.sqrt(z * z / 4)) / (40 + z * z)
    assert A.share_text(errors, per_axis=True).split(" / ")[0] == f"100.0% [{100 * lower:.1f}, 100.0]"


def test_threshold_is_the_first_budget_held_from_there_on_with_a_bootstrap_interval():
    budgets = [10, 20, 30, 40]
    everyone = np.ones((200, 4), bool)
    assert A.threshold(budgets, everyone) == A.Threshold(10, 10, 10, 40)
    success = everyone.copy()
    success[:5, 1] = False  # 97.5% at 20
    success[:40, 0] = False  # 80% at 10
    assert A.threshold(budgets, success).evaluations == 20
    success[:60, 3] = False  # 70% at 40: the share does not stay up, so nothing holds
    assert A.threshold(budgets, success) == A.Threshold(None, None, None, 40)


def test_bootstrap_interval_agrees_with_resampling_seeds_by_index():
    """The package resamples seeds as multinomial counts; resampling seed indices one at
    a time (an independent route, another generator) gives the same interval to a step."""
    rng = np.random.default_rng(3)
    budgets = list(range(1, 41))
    success = rng.random((500, 40)) < np.clip(np.linspace(0.5, 1.04, 40), 0, 1)  # crosses 95% near 33
    got = A.threshold(budgets, success)
    other = np.random.default_rng(99)
    firsts = []
    for _ in range(2000):
        first = A.first_budget_holding(budgets, list(success[other.integers(0, 500, 500)].mean(axis=0)))
        firsts.append(np.inf if first is None else first)
    low, high = np.quantile(firsts, [0.025, 0.975], method="inverted_cdf")
    assert got.low is not None and got.high is not None and got.evaluations is not None
    assert abs(got.low - low) <= 1 and abs(got.high - high) <= 1
    assert got.low <= got.evaluations <= got.high


def test_successes_agree_with_the_studies_they_summarise():
    task, seeds = paper_task(), 40
    for method, counts in [("uniform, limit", [30, 300]), ("sobol", [30, 64]), ("prior", [10, 20])]:
        got = A.successes(task, method, counts, seeds)
        if method == "uniform, limit":
            rows = A.study_uniform_limit(task, counts, seeds).rows
        elif method in A.DESIGNS:
            rows = A.study_design(task, counts, seeds, method).rows
        else:
            rows = A.study_adaptive(task, counts, seeds, method).rows
        np.testing.assert_allclose(got.mean(axis=0), [r.within(1.0) for r in rows])
