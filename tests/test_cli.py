"""The apbi-lite command: its outputs, and one clear line for every bad input."""

import contextlib
import io
import json
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from apbi_lite import paper_task, solve
from apbi_lite.cli import main


def run(*args):
    """The command in this process (fast); ``run_process`` runs it as a real process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in args])
        except SystemExit as exc:
            code = exc.code
    return SimpleNamespace(returncode=code, stdout=out.getvalue(), stderr=err.getvalue())


def run_process(*args):
    return subprocess.run([sys.executable, "-m", "apbi_lite", *map(str, args)], capture_output=True, text=True)


def test_solve_json_closed_form_rounds_to_the_papers_optimum():
    out = run_process("solve", "--method", "closed-form", "--json")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert {"policy", "method", "samples", "seed"} <= set(result)
    assert [np.floor(result["policy"][a] + 0.5) for a in "xyz"] == [37, 43, 40]


def test_solve_json_uniform_is_the_api_result(tmp_path):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(paper_task().to_dict()))
    out = run("solve", path, "--samples", 54, "--seed", 3, "--json")
    result = json.loads(out.stdout)
    assert result["samples"] == 54 and result["seed"] == 3 and result["method"] == "uniform"
    assert result["policy"] == solve(n_samples=54, seed=3).policy


def test_solve_reading_options_reach_the_solver():
    out = json.loads(run("solve", "--method", "dense", "--step", "0.5", "--backup", "mean", "--json").stdout)
    assert out["reading"]["backup"] == "mean" and out["step_mm"] == 0.5
    assert out["policy"] == solve(method="dense", step=0.5, reading=solve().reading.with_(backup="mean")).policy


def test_study_text_json_and_csv():
    text = run("study", "--seeds", 20)
    assert text.returncode == 0 and "Paper (mm)" in text.stdout and "   54  " in text.stdout
    records = json.loads(run("study", "--seeds", 20, "--samples", "20,300", "--json").stdout)
    assert [r["samples"] for r in records] == [20, 300]
    assert {"median_error_mm", "p95_error_mm", "within_1mm", "within_2mm"} <= set(records[0])
    assert run("study", "--seeds", 5, "--samples", "54", "--csv").stdout.count("\n") == 2


def test_adaptive_solve_and_study():
    out = json.loads(run("solve", "--method", "adaptive", "--scheme", "cem", "--budget", 40, "--seed", 2,
                         "--json").stdout)
    assert out["method"] == "adaptive" and out["scheme"] == "cem" and out["budget"] == 40 and out["samples"] is None
    assert out["policy"] == solve(method="adaptive", scheme="cem", budget=40, seed=2).policy
    records = json.loads(run("study", "--method", "adaptive", "--budget", "10,30", "--seeds", 50, "--json").stdout)
    assert [r["budget"] for r in records] == [10, 30] and all("samples" not in r for r in records)
    assert {"median_error_mm", "p95_error_mm", "within_1mm", "within_2mm"} <= set(records[0])
    assert records[1]["within_1mm"] >= records[0]["within_1mm"]
    assert "Budget" in run("study", "--method", "adaptive", "--seeds", 20).stdout


def test_study_writes_the_plot(tmp_path):
    png = tmp_path / "out" / "c.png"
    assert run("study", "--seeds", 10, "--plot", png).returncode == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _task_with(**changes):
    data = paper_task().to_dict()
    for path, value in changes.items():
        *parents, last = path.split("__")
        node = data
        for p in parents:
            node = node[int(p)] if p.isdigit() else node[p]
        if value is KeyError:
            del node[last]
        else:
            node[last] = value
    return json.dumps(data)


BAD_FILES = {
    "malformed JSON": ('{"range": {', "not valid JSON"),
    "not an object": ("[1, 2]", "task: must be a JSON object"),
    "missing key": (_task_with(main=KeyError), "main: missing"),
    "missing axis": (_task_with(main__y=KeyError), "main.y: missing"),
    "unknown axis": (_task_with(observers__1__w=[1, 2]), "observers[1].w: unknown axis"),
    "unknown key": (_task_with(sensors=[]), "sensors: unknown key"),
    "non-number": (_task_with(main__x=[35, "44"]), 'main.x[1]: must be a number, got "44"'),
    "bool": (_task_with(gamma=True), "gamma: must be a number"),
    "NaN": (_task_with(main__x=[35, 44]).replace("[35, 44]", "[NaN, 44]"), "main.x[0]: must be finite"),
    "infinity": (_task_with(range__y=[0, 300]).replace("[0, 300]", "[0, Infinity]"), "range.y[1]: must be finite"),
    "min > max": (_task_with(observers__0__z=[40, 33]), "observers[0].z: min 40 is greater than max 33"),
    "zero width": (_task_with(main__z=[40, 40]), "main.z: has zero width"),
    "outside range": (_task_with(main__x=[140, 160]), "main.x: [140, 160] lies outside the range [0, 150]"),
    "gamma 1": (_task_with(gamma=1.0), "gamma: must be in [0, 1)"),
    "gamma negative": (_task_with(gamma=-0.1), "gamma: must be in [0, 1)"),
    "short interval": (_task_with(main__x=[35]), "main.x: must be a list of two numbers"),
    "no observers": (_task_with(observers=[]), "observers: must be a non-empty list"),
}


def _assert_one_clean_line(out, expected):
    assert out.returncode == 2
    assert out.stdout == ""
    lines = out.stderr.splitlines()
    assert len(lines) == 1, out.stderr
    assert expected in lines[0]
    assert "Traceback" not in out.stderr


@pytest.mark.parametrize("case", BAD_FILES)
def test_bad_task_file(tmp_path, case):
    content, expected = BAD_FILES[case]
    path = tmp_path / "task.json"
    path.write_text(content)
    for command in ("solve", "study"):
        _assert_one_clean_line(run(command, path), expected)


@pytest.mark.parametrize("args, expected", [
    (["solve", "--samples", "0"], "samples: must be at least 1, got 0"),
    (["solve", "--samples", "-3"], "samples: must be at least 1"),
    (["solve", "--samples", "many"], "--samples: invalid int value"),
    (["solve", "--seed", "-1"], "seed: must be a whole number >= 0"),
    (["solve", "--method", "grid"], "--method: invalid choice: 'grid'"),
    (["solve", "--method", "dense", "--step", "0"], "step: must be a positive number"),
    (["solve", "--method", "dense", "--step", "nan"], "step: must be a positive number"),
    (["solve", "--sigma", "2sd"], "--sigma: invalid choice"),
    (["solve", "--next-value", "both"], "--next-value: invalid choice: 'both'"),
    (["study", "--horizon-reset", "maybe"], "--horizon-reset: invalid choice"),
    (["solve", "missing.json"], "missing.json: no such file"),
    (["study", "--samples", "20,x"], "--samples: must be whole numbers"),
    (["study", "--samples", "20,0"], "samples: must be at least 1"),
    (["study", "--seeds", "0"], "seeds: must be at least 1"),
    (["study", "--json", "--csv"], "not allowed with argument"),
    (["solve", "--method", "adaptive", "--budget", "0"], "budget: must be at least 1, got 0"),
    (["solve", "--method", "adaptive", "--scheme", "random"], "--scheme: invalid choice: 'random'"),
    (["study", "--method", "adaptive", "--budget", "30,0"], "budget: must be at least 1"),
    (["study", "--method", "dense"], "--method: invalid choice: 'dense'"),
    (["fly"], "invalid choice: 'fly'"),
])
def test_bad_command_line(args, expected):
    _assert_one_clean_line(run(*args), expected)


@pytest.mark.parametrize("args", [["solve", "--samples", "0"], ["solve", "--method", "grid"], ["study", "nofile.json"]])
def test_bad_input_as_a_real_process_exits_2_with_one_line(args):
    _assert_one_clean_line(run_process(*args), args[-1] if args[-1] != "0" else "samples")


def test_a_failed_plot_leaves_no_file(tmp_path):
    target = tmp_path / "c.png"
    bad = tmp_path / "t.json"
    bad.write_text(_task_with(gamma=2))
    assert run("study", bad, "--plot", target).returncode == 2
    assert list(tmp_path.iterdir()) == [bad]


def test_new_reading_flags_reach_the_solver():
    flags = ["--next-value", "shared", "--reward-term", "per-sample", "--horizon-reset", "no", "--backup", "riemann"]
    out = json.loads(run("solve", "--samples", 54, *flags, "--json").stdout)
    reading = solve().reading.with_(next_value="shared", reward_term="per-sample", horizon_reset="no",
                                    backup="riemann")
    assert out["reading"] == reading.to_dict()
    assert out["policy"] == solve(n_samples=54, reading=reading).policy
    help_text = run("solve", "--help").stdout
    assert all(flag in help_text for flag in flags[::2])


def test_solve_fusion_text_and_json_by_hand():
    """x under the 2-sigma rule: midpoints 39.5, 36.5, 39, 37 with sd 9/4, 7/4, 16/4, 10/4."""
    from fractions import Fraction as F

    means, sds = [F(79, 2), F(73, 2), F(39), F(37)], [F(9, 4), F(7, 4), F(4), F(10, 4)]
    precision = [1 / s**2 for s in sds]
    fused_x = sum(m * p for m, p in zip(means, precision)) / sum(precision)
    out = json.loads(run("solve", "--method", "fusion", "--json").stdout)
    assert out["method"] == "fusion" and out["policy"]["x"] == pytest.approx(float(fused_x), rel=1e-13)
    c = out["comparison"]
    assert c["fused_sd_mm"]["x"] == pytest.approx(float(sum(precision)) ** -0.5, rel=1e-13)
    optimum = solve(method="closed-form").policy
    for a in "xyz":
        assert c["apbi_minus_fusion_mm"][a] == pytest.approx(optimum[a] - out["policy"][a], abs=1e-12)
        assert c["apbi_minus_fusion_sd"][a] == pytest.approx(c["apbi_minus_fusion_mm"][a] / c["fused_sd_mm"][a])
    text = run("solve", "--method", "fusion").stdout
    assert "Bayesian answer" in text and f"{out['policy']['x']:8.3f} mm" in text and "sd)" in text


@pytest.mark.parametrize("flags, drifts", [(["--backup", "riemann"], False), (["--reward-term", "per-sample"], False),
                                           (["--next-value", "shared"], True), (["--horizon-reset", "no"], True)])
def test_study_honours_the_later_readings(flags, drifts):
    """The riemann backup and the per-sample reward make the objective independent of n:
    no drift; the others keep the summed backup's drift."""
    records = json.loads(run("study", "--seeds", 20, "--samples", "54,300", *flags, "--json").stdout)
    assert all((r["drift_mm"] > 0.1) == drifts for r in records)
    reading = solve().reading.with_(**{flags[0][2:].replace("-", "_"): flags[1]})
    picks = [solve(n_samples=300, seed=s, reading=reading).as_array() for s in range(20)]
    optimum = solve(method="closed-form", reading=reading).as_array()
    within = np.mean([np.all(np.abs(p - optimum) <= 1 + 1e-9) for p in picks])
    assert records[1]["within_1mm"] == pytest.approx(within)
