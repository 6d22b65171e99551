"""Adaptive point selection: budgets counted exactly, picks inside the range,
determinism per seed, the shared objective, and the two-peak task that separates the
schemes that assume one peak from the one that does not."""

import numpy as np
import pytest

from apbi_lite import adaptive as A
from apbi_lite import exercises, share_within
from apbi_lite.adaptive import objective, runs, schemes
from apbi_lite.errors import InputError
from apbi_lite.exact import axis_objectives, closed_form
from apbi_lite.readings import DEFAULT, Reading
from apbi_lite.sampling import sample_bounds, uniform_samples
from apbi_lite.task import paper_task, task_from_dict

#: Sensors on y beyond the shared sampling interval [0, 150] (Definition 1): the peak is
#: outside what may be sampled, so every scheme must push against the edge.
BEYOND = task_from_dict({
    "range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
    "main": {"x": [35, 44], "y": [250, 260], "z": [36, 42]},
    "observers": [{"x": [33, 40], "y": [251, 253], "z": [33, 40]}, {"x": [31, 47], "y": [270, 290], "z": [38, 45]}],
})
TASKS = {**{name: make() for name, make in A.TASKS.items()}, "beyond": BEYOND}

READINGS = [DEFAULT, Reading(observations="max", backup="mean", sample_sets="per-axis", rounding="none"),
            Reading(sigma="1-sigma", backup="max")]


@pytest.mark.parametrize("scheme", A.SCHEMES)
@pytest.mark.parametrize("budget", [1, 2, 3, 4, 5, 6, 7, 11, 29, 30, 31, 57])
def test_budget_is_spent_exactly_counted_by_the_objective(scheme, budget):
    problems = A.axis_problems(paper_task())
    uniforms = runs.seed_uniforms([0, 1, 2], len(problems), budget)
    for a, problem in enumerate(problems):
        trace = A.SCHEME_INFO[scheme].search(problem, budget, uniforms[:, a])
        assert problem.objective.count == budget  # evaluations per seed
        assert problem.objective.total == 3 * budget  # points evaluated over the three seeds
        assert trace.points.shape == trace.log_values.shape == (3, budget)
        assert trace.rounds.shape == (budget,) and trace.rounds[0] == 0
    result = A.run(paper_task(), scheme, budget, 4)
    assert result.evaluations == [budget] * 3


def test_counted_objective_counts_points_per_search_and_in_all():
    objective = A.axis_problems(paper_task())[0].objective
    objective(np.zeros((4, 7)))
    objective(np.zeros(3))
    assert (objective.count, objective.total) == (10, 31)
    objective.log_value(np.zeros(100))  # drawing the curve is not an evaluation
    assert objective.count == 10


def test_round_sizes_always_sum_to_the_budget():
    for budget in range(1, 200):
        for first in (1, budget // 3, budget // 2, budget):
            sizes = schemes.round_sizes(budget, first, 5)
            assert sum(sizes) == budget and min(sizes) >= 1


@pytest.mark.parametrize("scheme", A.SCHEMES)
def test_same_seed_same_points_whatever_else_runs(scheme):
    alone = A.run(paper_task(), scheme, 30, [7])
    again = A.run(paper_task(), scheme, 30, [7])
    among = A.run(paper_task(), scheme, 30, [3, 11, 7, 0])
    for a in range(3):
        np.testing.assert_array_equal(alone.traces[a].points, again.traces[a].points)
        np.testing.assert_array_equal(alone.traces[a].points[0], among.traces[a].points[2])
    other = A.run(paper_task(), scheme, 30, [8])
    assert not np.array_equal(alone.picks, other.picks)


@pytest.mark.parametrize("reading", READINGS, ids=["default", "max-mean-per-axis", "1sigma-max"])
@pytest.mark.parametrize("task_name", list(TASKS))
@pytest.mark.parametrize("scheme", A.SCHEMES)
def test_every_point_and_pick_is_inside_the_sampling_interval(scheme, task_name, reading):
    task = TASKS[task_name]
    bounds = sample_bounds(task, reading)
    for budget in (1, 9, 30):
        result = A.run(task, scheme, budget, 40, reading)
        for a, trace in enumerate(result.traces):
            assert np.all(np.isfinite(trace.points)) and np.all(np.isfinite(trace.log_values))
            assert np.all((trace.points >= bounds[a, 0]) & (trace.points <= bounds[a, 1]))
        assert np.all((result.picks >= bounds[:, 0]) & (result.picks <= bounds[:, 1]))


def test_truncated_normal_stays_inside_even_for_a_peak_far_outside():
    u = np.linspace(0, 1, 101)
    for mean, sd in [(-500.0, 1.0), (900.0, 0.1), (75.0, 1e-6), (0.0, 3.0), (150.0, 3.0)]:
        x = objective.truncated_normal(u, mean, sd, 0.0, 150.0)
        assert np.all(np.isfinite(x)) and np.all((x >= 0) & (x <= 150))
    x = objective.truncated_normal(np.random.default_rng(0).random(200_000), 2.0, 3.0, 0.0, 150.0)
    from scipy.stats import truncnorm
    assert x.mean() == pytest.approx(truncnorm.mean(-2 / 3, 148 / 3, loc=2, scale=3), abs=0.02)


@pytest.mark.parametrize("reading", READINGS, ids=["default", "max-mean-per-axis", "1sigma-max"])
def test_every_method_maximises_the_closed_forms_objective(reading):
    """The counted objective is log V of references.axis_objectives(density=None), and its
    mode is the closed form's optimum."""
    task = paper_task()
    mixtures = axis_objectives(task, reading, density=None)
    u = np.linspace(20, 60, 401)
    for problem, mix in zip(A.axis_problems(task, reading), mixtures):
        expected = np.max([m(u) for m in mix], axis=0)
        np.testing.assert_allclose(problem.objective.value(u), expected, rtol=1e-10, atol=1e-300)
    np.testing.assert_allclose([p.objective.mode() for p in A.axis_problems(task, reading)],
                               closed_form(task, reading), atol=1e-9)


def test_log_values_still_rank_where_the_value_underflows():
    objective = A.axis_problems(A.edge_task())[0].objective
    far = np.array([100.0, 140.0])
    assert np.all(objective.value(far) == 0.0)
    log_v = objective.log_value(far)
    assert np.all(np.isfinite(log_v)) and log_v[0] > log_v[1]


@pytest.mark.parametrize("scheme", A.SCHEMES)
def test_solve_adaptive_returns_the_best_evaluated_point(scheme):
    solution = A.solve_adaptive(paper_task(), scheme, 25, 3)
    assert solution.method == "adaptive" and solution.budget == 25 and solution.n_samples is None and solution.seed == 3
    problems = A.axis_problems(paper_task())
    for axis, problem in zip(paper_task().axes, problems):
        samples, values = solution.samples[axis], solution.values[axis]
        assert samples.shape == values.shape == (25,)
        np.testing.assert_allclose(values, problem.objective.value(samples), rtol=1e-12)
        assert solution.policy[axis] == samples[np.argmax(values)]
    assert solution.to_dict()["method"] == "adaptive"
    np.testing.assert_array_equal(solution.as_array(), A.run(paper_task(), scheme, 25, [3]).picks[0])


def test_study_adaptive_rows_are_the_runs_with_the_uniform_statistics():
    study = A.study_adaptive(paper_task(), budgets=[30, 10], seeds=50, scheme="refine")
    assert [r.budget for r in study.rows] == [10, 30] and all(r.samples is None for r in study.rows)
    np.testing.assert_allclose(study.optimum, closed_form(paper_task()))
    for row in study.rows:
        np.testing.assert_array_equal(row.picks, A.run(paper_task(), "refine", row.budget, 50).picks)
        assert row.drift_mm == 0.0
        assert row.within(1.0) == pytest.approx(share_within(row.errors, 1.0))
    record = study.records()[1]
    assert set(record) >= {"budget", "median_error_mm", "p95_error_mm", "within_1mm", "within_2mm"}


def test_uniform_baseline_is_the_best_of_the_papers_samples_on_the_same_objective():
    task = paper_task()
    picks = A.uniform_limit_picks(task, 60, [0, 4, 9])
    problems = A.axis_problems(task)
    for i, seed in enumerate([0, 4, 9]):
        samples = uniform_samples(task, 60, seed)
        for n in (1, 2, 20, 54, 60):
            for a, problem in enumerate(problems):
                u = samples[a][:n]
                assert picks[i, n - 1, a] == u[np.argmax(problem.objective.log_value(u))]


def test_two_peak_task_the_one_peak_schemes_fail_and_the_belief_does_not():
    """On x the broad pair's peak (35 mm) is lower than the narrow observer's (61 mm)
    but wider: refinement and the cross-entropy method settle on it, sampling from the
    belief, which seeds every observer's peak, does not."""
    task = A.two_peak_task()
    optimum = closed_form(task)
    assert optimum[0] == pytest.approx(61.0, abs=0.01)
    objective = A.axis_problems(task)[0].objective
    assert 0.5 < objective.value(35.0) / objective.value(61.0) < 0.75  # two peaks of different heights
    shares = {}
    for scheme in A.SCHEMES:
        result = A.run(task, scheme, 30, 400)
        shares[scheme] = float(np.mean(np.abs(result.errors[:, 0]) <= 1.0))
        on_lower_peak = float(np.mean(np.abs(result.picks[:, 0] - 35.0) <= 3.0))
        if A.SCHEME_INFO[scheme].peaks == "one":
            assert shares[scheme] < 0.5 and on_lower_peak > 0.5, scheme
    assert shares["belief"] >= 0.97


def test_the_issues_figure_budget_30_within_1_mm_in_95_percent_of_1000_seeds():
    for name in ("paper", "two-peak", "edge"):
        result = A.run(A.TASKS[name](), A.DEFAULT_SCHEME, A.DEFAULT_BUDGET, 1000)
        assert share_within(result.errors, 1.0) >= 0.95, name


def test_belief_sampling_fails_when_the_peak_is_outside_the_belief():
    """The apart task: on z the value's peak lies between the observers and the main
    sensor, where the observers' belief has almost no mass; refinement finds it."""
    task = A.apart_task()
    belief = A.run(task, "belief", 30, 200)
    refine = A.run(task, "refine", 30, 200)
    assert np.mean(np.abs(belief.errors[:, 2]) <= 1) < 0.05
    assert np.mean(np.abs(refine.errors[:, 2]) <= 1) > 0.95


def test_evaluations_to_needs_the_share_to_hold_from_there_on():
    assert A.first_budget_holding([10, 20, 30, 40], [0.96, 0.9, 0.95, 0.99]) == 30
    assert A.first_budget_holding([10, 20], [0.99, 0.5]) is None
    assert A.first_budget_holding([10, 20], [0.99, 0.99]) == 10


@pytest.mark.parametrize("call, field", [
    (lambda: A.solve_adaptive(scheme="grid"), "scheme"),
    (lambda: A.solve_adaptive(budget=0), "budget"),
    (lambda: A.solve_adaptive(budget=2.5), "budget"),
    (lambda: A.solve_adaptive(budget=True), "budget"),
    (lambda: A.solve_adaptive(seed=-1), "seed"),
    (lambda: A.study_adaptive(budgets=[]), "budget"),
    (lambda: A.study_adaptive(seeds=0), "seeds"),
    (lambda: A.study_adaptive(seeds=[]), "seeds"),
    (lambda: A.study_adaptive(scheme="CEM"), "scheme"),
])
def test_bad_input_names_its_field(call, field):
    with pytest.raises(InputError, match=f"^{field}:"):
        call()


def test_cem_update_check_names_the_mistake():
    def stub(points, values, n_elite):
        raise NotImplementedError

    def right(points, values, n_elite):
        elite = points[np.argsort(values)[::-1][:n_elite]]
        return elite.mean(), elite.std()

    def lowest(points, values, n_elite):
        elite = points[np.argsort(values)[:n_elite]]
        return elite.mean(), elite.std()

    def sample_sd(points, values, n_elite):
        elite = points[np.argsort(values)[::-1][:n_elite]]
        return elite.mean(), elite.std(ddof=1)

    assert "not done yet" in str(exercises.check_cem_update(stub))
    assert exercises.check_cem_update(right).passed
    assert "LOWEST" in str(exercises.check_cem_update(lowest))
    assert "ddof=1" in str(exercises.check_cem_update(sample_sd))
    assert "all the points" in str(exercises.check_cem_update(lambda p, v, n: (p.mean(), p.std())))


def test_figures_draw(monkeypatch):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from apbi_lite.adaptive import plots as P

    task = paper_task()
    two_peak = A.two_peak_task()
    figures = [P.objective_figure(task),
               P.uniform_waste_figure(task, A.uniform_limit_picks(task, 60, 50), uniform_samples(task, 54, 0)[0]),
               P.rounds_figure({s: A.run(task, s, 12, [0]) for s in A.SCHEMES}, axis=1),
               P.budget_figure(A.compare(task, (5, 10), 20)),
               P.two_peak_figure({s: A.run(two_peak, s, 12, 20) for s in A.SCHEMES})]
    for fig in figures:
        assert fig.axes and fig.get_size_inches()[0] <= 10.5
        plt.close(fig)


@pytest.mark.parametrize("m", [1, 2, 5, 10, 40, 41])
def test_the_top_points_are_a_stable_sorts_ties_and_all(m):
    """schemes._top finds what a stable sort of the negated values gives (its old form),
    on values with many ties and -inf among them."""
    rng = np.random.default_rng(m)
    for _ in range(40):
        values = np.round(rng.standard_normal((int(rng.integers(1, 30)), 40)), int(rng.integers(0, 3)))
        values[rng.random(values.shape) < 0.1] = -np.inf
        expected = np.argsort(-values, axis=-1, kind="stable")[..., :m]
        assert np.array_equal(schemes._top(values, m), expected)


def test_every_task_and_method_has_a_recorded_evaluation():
    assert set(A.RECORDED_EVALUATIONS) == set(A.TASKS)
    assert all(list(row) == list(A.EVALUATION_METHODS) for row in A.RECORDED_EVALUATIONS.values())


@pytest.mark.slow
@pytest.mark.parametrize("method", A.EVALUATION_METHODS)
def test_recorded_evaluations_are_what_the_package_computes(method):
    """Notebook 06 prints :data:`adaptive.RECORDED_EVALUATIONS` instead of recomputing it
    (about a minute a task): recompute Table 1's row here, a method a test (1-20 s each),
    over the seeds it was recorded for; ``python -m benchmarks adaptive`` recomputes every
    task's and says whether each still matches."""
    assert A.evaluations_needed(A.TASKS["paper"](), A.RECORDED_SEEDS, methods=[method]) == \
        {method: A.RECORDED_EVALUATIONS["paper"][method]}


def test_format_evaluations_says_when_a_method_never_gets_there():
    text = A.format_evaluations(A.RECORDED_EVALUATIONS)
    lines = text.splitlines()
    assert lines[0].split()[0] == "method" and lines[0].split()[1:] == list(A.TASKS)
    assert [line[:15].strip() for line in lines[1:]] == list(A.EVALUATION_METHODS)
    paper = next(line for line in lines if line.startswith("uniform, paper"))
    assert "> 1000 [> 1000, > 1000]" in paper  # never within 1 mm in 95% of seeds on the edge and apart tasks
    assert A.Threshold(None, 300, None, 400).text() == "> 400 [300, > 400]"


def test_runs_at_failures_and_its_table_agree_with_the_runs():
    tasks = {"paper": paper_task, "apart": A.apart_task}
    runs = A.runs_at(30, 200, tasks)
    assert list(runs) == list(tasks) and all(list(r) == list(A.SCHEMES) for r in runs.values())
    belief = runs["apart"]["belief"]
    per_axis = share_within(belief.errors, 1.0, per_axis=True)
    assert per_axis.shape == (3,) and per_axis[2] < 0.05  # z's peak is outside the belief
    assert np.allclose(per_axis, [np.mean(np.abs(belief.errors[:, a]) <= 1) for a in range(3)])
    fails = A.failures(runs)
    assert set(fails) == set(A.SCHEMES)
    assert fails["belief"] == ["apart (z)"] and "paper (y)" in fails["refine"]
    table = A.format_runs_at(runs).splitlines()
    assert len(table) == 1 + len(tasks) * len(A.SCHEMES)
    line = next(t for t in table if t.split()[:2] == ["apart", "belief"])
    assert line.split()[2] == f"{share_within(belief.errors, 1.0):.1%}"


def test_compare_and_format_compare():
    task = paper_task()
    studies = A.compare(task, (10, 30), 50)
    assert list(studies) == ["uniform", *A.DESIGNS, *A.SCHEMES]
    text = A.format_compare(studies, (30,))
    rows = text.splitlines()[2:]
    assert [r.split()[0] for r in rows] == list(studies) and all(r.split()[1] == "30" for r in rows)
    belief30 = studies["belief"].row(30)
    belief_row = rows[list(studies).index("belief")].split()
    assert belief_row[2] == f"{belief30.median_error_mm:.3f}"
    low, high = belief30.within_interval(1.0)
    assert belief_row[4:7] == [f"{belief30.within(1):.1%}", f"[{100 * low:.1f},", f"{100 * high:.1f}]"]


def test_peaks_finds_both_of_ys_peaks_and_the_modes_height_is_one():
    objective = A.axis_problems(paper_task())[1].objective
    where, height = objective.peaks()
    assert where[np.argmax(height)] == pytest.approx(objective.mode(), abs=1e-3)
    assert len(where) == 2 and where[0] == pytest.approx(39.0, abs=0.05) and 0.5 < height[0] < 0.75
    assert objective.count == 0  # looking at the curve is not an evaluation
