"""apbi-lite corridor: the JSON fields, the text report, progress on stderr, and one line
with exit status 2 for bad arguments."""

import json

import pytest

from tests.test_cli import _assert_one_clean_line, run, run_process

FIELDS = {"value_start", "discrete_value_start", "return_mean", "return_ci", "discrete_return_mean",
          "discrete_return_ci", "random_return_mean", "inner_product_max_error", "components", "wall_s",
          "stages", "discrete_stages", "converged", "discrete_converged", "value_mean", "discrete_value_mean",
          "value_curve", "discrete_value_curve", "rejected", "discrete_rejected", "compression",
          "long_return_mean", "long_return_ci", "discrete_long_return_mean", "discrete_long_return_ci",
          "discount_at_steps"}
#: A tolerance so small that both loops run all 8 stages; few, short runs.
RUNS = ["--runs", "10", "--steps", "10", "--long-steps", "40"]
QUICK = [*RUNS, "--beliefs", "20", "--components", "5", "--max-stages", "8", "--tolerance", "1e-12", "--grid-points",
         "60"]


def test_json_has_the_fields_and_progress_goes_to_stderr():
    result = run("corridor", "--json", *QUICK, "--seed", "2")
    assert result.returncode == 0, result.stderr
    d = json.loads(result.stdout)
    assert FIELDS <= set(d)
    assert d["components"] == 5 and d["seed"] == 2 and d["beliefs"] == 20 and d["grid_points"] == 60
    assert d["return_ci"][0] <= d["return_mean"] <= d["return_ci"][1]
    assert d["inner_product_max_error"] < 1e-3
    assert "stage 8 (at most 8)" in result.stderr and "{" not in result.stderr
    assert d["stages"] == d["discrete_stages"] == 8 and not d["converged"] and not d["discrete_converged"]
    assert len(d["value_curve"]) == len(d["discrete_value_curve"]) == 9 and len(d["rejected"]) == 8
    assert d["compression"] == "goldberger-roweis" and abs(d["discount_at_steps"] - 0.95 ** 10) < 1e-15
    assert d["runs"] == 10 and d["long_steps"] == 40


def test_a_loose_tolerance_stops_both_loops_early_and_says_so():
    result = run("corridor", "--json", *RUNS, "--beliefs", "20", "--components", "5", "--max-stages", "200",
                 "--tolerance", "0.05", "--grid-points", "60")
    d = json.loads(result.stdout)
    assert d["converged"] and d["discrete_converged"]
    assert d["stages"] < 200 and d["discrete_stages"] < 200
    # converged: the last stage moved no belief's value by the tolerance, so not the mean either
    assert abs(d["value_curve"][-1] - d["value_curve"][-2]) < 0.5


def test_text_report_names_both_solvers():
    result = run("corridor", *QUICK)
    assert result.returncode == 0
    assert "continuous (K = 5, goldberger-roweis)" in result.stdout and "discrete (60 points)" in result.stdout
    assert "random policy" in result.stdout


@pytest.mark.parametrize("args, expected", [
    (["corridor", "--beliefs", "0"], "beliefs: must be a whole number of at least 2, got 0"),
    (["corridor", "--beliefs", "1"], "beliefs: must be a whole number of at least 2, got 1"),
    (["corridor", "--max-stages", "0"], "max-stages: must be a whole number of at least 1, got 0"),
    (["corridor", "--tolerance", "-1"], "tolerance: must be a number of at least 0 (0: every stage), got -1.0"),
    (["corridor", "--compression", "kmeans"], "--compression: invalid choice"),
    (["corridor", "--components", "many"], "--components: invalid int value"),
    (["corridor", "--grid-points", "1"], "grid-points: must be a whole number of at least 2"),
    (["corridor", "--max-stages", "-1"], "max-stages: must be a whole number of at least 1"),
    (["corridor", "nofile.json"], "nofile.json: no such file"),
])
def test_bad_arguments_are_one_line_and_exit_2(args, expected):
    _assert_one_clean_line(run(*args), expected)


def test_bad_argument_as_a_real_process():
    _assert_one_clean_line(run_process("corridor", "--seed", "-3"), "seed: must be a whole number")
