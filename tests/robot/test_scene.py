"""The pour's page and command: a self-contained page, no meshcat server left behind,
``pour --json`` and its atomic write, and the page playing in headless Chromium."""

import argparse
import io
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import apbi_lite
from apbi_lite.cli import pour as command
from apbi_lite.errors import InputError
from apbi_lite.robot import plan_pour
from apbi_lite.robot.model import GLASS_LINK
from apbi_lite.robot.physics import PARTICLES
from apbi_lite.robot.scene import EMPTY, FPS, HIDDEN, key_samples, live_servers, pour_animation, pour_page, visualizer
from apbi_lite.robot.tables import stored_outcomes
from apbi_lite.robot.water import full_volume, spill_tilt

JSON_KEYS = {"policy", "waypoints", "max_position_error_mm", "max_rotation_error_deg", "max_joint_step_deg",
             "within_limits", "landing_offset_mm", "lands_in_glass", "html_bytes", "joint_trajectory", "times_s",
             "velocity_limits_rad_s", "acceleration_limits_rad_s2", "scene", "min_clearance_mm", "landed_share"}


@pytest.fixture(scope="module")
def trajectory():
    return plan_pour({"x": 37.0, "y": 43.0, "z": 40.0})


@pytest.fixture(scope="module")
def page(trajectory, tmp_path_factory):
    html = pour_page(trajectory, apbi_lite.paper_task())
    path = tmp_path_factory.mktemp("page") / "pour.html"
    path.write_text(html)
    return path


def test_the_page_is_self_contained_and_small(page):
    html = page.read_text()
    assert len(html.encode()) <= 1_500_000
    assert not re.search(r"<(script|link|img|iframe)[^>]*\b(src|href)\s*=", html, re.I)
    assert not re.search(r"url\(\s*['\"]?(https?:)?//", html, re.I)
    fetches = re.findall(r"fetch\(\s*[\"']([^\"']{0,5})", html)
    assert fetches and set(fetches) == {"data:"}  # every scene command is inline
    assert "MeshCat.Viewer" in html


def _tracks(trajectory) -> dict[tuple[str, str], object]:
    """The animation's key frames: (node path, property) -> track (frames, values)."""
    return {(path.lower().removeprefix("/meshcat/pour/"), name): track
            for path, clip in pour_animation(trajectory).clips.items() for name, track in clip.tracks.items()}


def _key_samples(trajectory) -> np.ndarray:
    samples = key_samples(trajectory.timed.times)
    keyed = trajectory.timed.times[samples]
    assert np.all(np.abs(keyed[:-1] - np.arange(len(samples) - 1) / FPS) < 0.011)  # frame k shows k/FPS s (100 Hz)
    return samples


def test_every_animated_node_is_keyed_over_the_whole_pour(trajectory):
    """The viewer loops each node's clip over its own length: any shorter clip drifts."""
    tracks = _tracks(trajectory)
    count = len(_key_samples(trajectory))
    assert count == pytest.approx(trajectory.timed.times[-1] * FPS + 1, abs=1.5)
    assert {"stream", "stream/0", "source", "source/water/level", "target/water/level"} <= {p for p, _ in tracks}
    for (path, name), track in tracks.items():
        assert track.frames == list(range(count)), f"{path} {name} is keyed at {track.frames[0]}..{track.frames[-1]}"


def test_the_stream_shows_exactly_while_water_runs_and_never_from_an_upright_glass(trajectory):
    tracks = _tracks(trajectory)
    water, samples = trajectory.water, _key_samples(trajectory)
    shown = np.array(tracks[("stream", "visible")].values)
    flowing = np.array([water.flow[i:j + 1].max() > 0 for i, j in zip(samples, np.r_[samples[1:], samples[-1]])])
    assert np.array_equal(shown, flowing) and shown.any() and not shown.all()
    tilt = np.degrees(np.arccos(np.clip(trajectory.link_world[GLASS_LINK][samples, 2, 2], -1, 1)))
    assert np.all(tilt[shown] > np.degrees(spill_tilt(trajectory.layout.fill)) - 10)  # tilted when it shows
    first = np.array(tracks[("stream/0", "position")].values)
    assert np.allclose(first[shown], water.lips[samples[shown]], atol=1e-9)  # the stream leaves the lip


def test_a_glass_shows_its_water_only_when_it_has_some(trajectory):
    tracks = _tracks(trajectory)
    water, samples = trajectory.water, _key_samples(trajectory)
    for glass, volume in (("source", water.remaining), ("target", water.in_target)):
        fraction = volume[samples] / full_volume()
        shown = np.array(tracks[(f"{glass}/water/level", "visible")].values)
        height = np.array(tracks[(f"{glass}/water/level", "scale")].values)[:, 2]
        assert np.array_equal(shown, fraction >= EMPTY)
        assert np.allclose(height, np.maximum(fraction, HIDDEN))
    source = np.array(tracks[("source/water/level", "visible")].values)
    target = np.array(tracks[("target/water/level", "visible")].values)
    assert source[0] and not target[0] and target[-1]  # the water changes glasses
    # ... all but what the reservoir still holds when the glass tilts back (a few ml, shown if over EMPTY)
    assert source[-1] == (water.remaining[-1] / full_volume() >= EMPTY)
    assert water.remaining[-1] < 0.03 * water.remaining[0]


def test_a_visualizer_leaves_no_server_even_when_its_block_fails():
    with pytest.raises(RuntimeError):
        with visualizer() as vis:
            server = vis.window.server_proc
            assert server.poll() is None
            raise RuntimeError("drawing failed")
    assert server.poll() is not None
    assert live_servers() == []


def _pour_args(*argv: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    command.add_parser(parser.add_subparsers(dest="command", required=True))
    return parser.parse_args(["pour", *argv])


def test_pour_json_reports_a_pour_into_the_glass(tmp_path, capsys):
    out = tmp_path / "pour.html"
    assert command.run(_pour_args("--json", "--out", str(out))) == 0
    report = json.loads(capsys.readouterr().out)
    assert JSON_KEYS <= set(report)
    assert report["lands_in_glass"] is True and report["within_limits"] is True
    assert report["max_position_error_mm"] < 1 and report["max_rotation_error_deg"] < 1
    assert report["max_joint_step_deg"] <= 5
    assert report["policy"] == pytest.approx({"x": 37.0, "y": 43.0, "z": 40.0})
    assert report["html_bytes"] == out.stat().st_size <= 1_500_000
    assert report["min_clearance_mm"] >= 10 and report["landed_share"] >= 0.9
    q, times = np.array(report["joint_trajectory"]), np.array(report["times_s"])
    assert q.shape == (len(times), 7) and np.all(np.diff(times) > 0)
    assert len(report["velocity_limits_rad_s"]) == len(report["acceleration_limits_rad_s2"]) == 7
    assert np.all(np.abs(np.diff(q, axis=0)) / np.diff(times)[:, None] <= np.array(report["velocity_limits_rad_s"]))
    scene = report["scene"]
    assert set(scene) == {"table", "target_glass", "source_glass"}
    assert scene["target_glass"]["center"][2] == scene["table"]["top_z"] and scene["target_glass"]["radius"] == 0.04
    assert "physics" not in report


def test_a_failed_pour_writes_no_file(tmp_path, monkeypatch, trajectory):
    def broken_page(*args):
        raise RuntimeError("scene export failed")

    monkeypatch.setattr("apbi_lite.cli.pour.plan_pour", lambda policy: trajectory)
    monkeypatch.setattr("apbi_lite.cli.pour.pour_page", broken_page)
    with pytest.raises(RuntimeError):
        command.run(_pour_args("--out", str(tmp_path / "pour.html")))
    assert list(tmp_path.iterdir()) == []


def test_pour_bad_input_names_the_field(tmp_path, monkeypatch, trajectory):
    monkeypatch.setattr("apbi_lite.cli.pour.plan_pour", lambda policy: trajectory)
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(InputError) as caught:
        command.run(_pour_args("--out", str(blocker / "pour.html")))
    assert caught.value.field == "--out"
    with pytest.raises(InputError) as caught:
        command.run(_pour_args(str(tmp_path / "missing.json")))
    assert "missing.json" in caught.value.field


def test_the_main_cli_runs_pour(tmp_path, capsys):
    from apbi_lite import cli

    assert cli.main(["pour", "--json", "--method", "closed-form", "--out", str(tmp_path / "p.html")]) == 0
    assert json.loads(capsys.readouterr().out)["lands_in_glass"] is True


@pytest.mark.physics
def test_pour_physics_reports_the_spheres_in_the_target(tmp_path, capsys):
    from apbi_lite import cli

    assert cli.main(["pour", "--json", "--physics", "--out", str(tmp_path / "p.html")]) == 0
    physics = json.loads(capsys.readouterr().out)["physics"]
    assert set(physics) == {"particles", "in_target", "share", "in_source", "poured_share", "simulated_s", "wall_s"}
    assert physics["share"] == physics["in_target"] / physics["particles"] and physics["simulated_s"] > 5
    assert physics["poured_share"] == physics["in_target"] / (physics["particles"] - physics["in_source"])
    assert physics["particles"] == PARTICLES and 0 < physics["in_target"] <= PARTICLES
    # the default pour is the stored row of 300 samples, seed 0: this run is its recomputation
    (row,) = [r for r in stored_outcomes() if r["name"] == "300 samples (seed 0)"]
    assert (physics["in_target"], physics["in_source"]) == (row["in_target"], row["in_source"])


def test_a_pour_that_cannot_be_collision_free_is_one_line_and_status_2(tmp_path, capsys):
    from apbi_lite import cli

    low = {"x": [35, 44], "y": [40, 44], "z": [8, 12]}
    task = {"range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]}, "main": low, "observers": [low, low]}
    path = tmp_path / "low.json"
    path.write_text(json.dumps(task))
    assert cli.main(["pour", str(path), "--out", str(tmp_path / "p.html")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "collision-free" in err and "mm of the target glass" in err
    assert not (tmp_path / "p.html").exists()


def test_importing_the_package_and_building_the_pour_parser_loads_no_heavy_module():
    code = (
        "import argparse, sys, apbi_lite, apbi_lite.robot\n"
        "from apbi_lite.cli.pour import add_parser\n"
        "add_parser(argparse.ArgumentParser().add_subparsers())\n"
        "print(sorted(m for m in ('torch', 'pytorch_kinematics', 'meshcat', 'matplotlib', 'mujoco', 'fcl', 'toppra')\n"
        "             if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_committed_notebook_leaves_the_scene_out_and_stays_small():
    """Notebook 07 is committed executed with APBI_LITE_INLINE_SCENE=0 (see scene.notebook_html)."""
    path = Path(__file__).resolve().parents[2] / "notebooks" / "07_arm_pour.ipynb"
    if not path.exists():
        pytest.skip("notebook 07 not found next to the tests")
    assert path.stat().st_size < 1_000_000
    assert "MeshCat.Viewer" not in path.read_text()


def test_the_notebook_embeds_the_page_unless_told_not_to(monkeypatch):
    from apbi_lite.robot.scene import INLINE_SCENE_VARIABLE, notebook_html

    page = '<html><body>"scene" & more</body></html>'
    monkeypatch.delenv(INLINE_SCENE_VARIABLE, raising=False)
    assert 'srcdoc="<html><body>&quot;scene&quot; &amp; more</body></html>"' in notebook_html(page)
    monkeypatch.setenv(INLINE_SCENE_VARIABLE, "0")
    assert "srcdoc" not in notebook_html(page) and "apbi-lite pour" in notebook_html(page)


def test_no_meshcat_server_outlives_the_tests():
    assert live_servers() == []


# --- the page in a real browser -------------------------------------------------------

def _pixels(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)


def test_the_page_shows_the_arm_and_animates_offline_in_chromium(page, browser):
    tab = browser.new_page(viewport={"width": 640, "height": 480})
    outside = []

    def only_local(route):
        if route.request.url.startswith(("file:", "data:")):
            route.continue_()
        else:
            outside.append(route.request.url)
            route.abort()

    try:
        tab.route("**/*", only_local)
        tab.goto(page.as_uri())
        tab.wait_for_function("() => window.viewer && viewer.animator.actions.length > 0")
        tab.wait_for_timeout(1200)
        early = _pixels(tab.screenshot())
        tab.wait_for_timeout(2500)
        later = _pixels(tab.screenshot())
        tab.evaluate("() => { viewer.animator.pause(); }")
        tab.wait_for_timeout(200)
        with_arm = _pixels(tab.screenshot())
        tab.evaluate("() => { viewer.scene_tree.find(['meshcat', 'pour', 'robot']).object.visible = false;"
                     " viewer.set_dirty && viewer.set_dirty(); }")
        tab.wait_for_timeout(300)
        without_arm = _pixels(tab.screenshot())
    finally:
        tab.close()
    assert outside == []  # nothing was fetched from outside the page
    assert early.std() > 10  # the canvas is not blank
    changed = lambda a, b: float(np.mean(np.abs(a - b).max(axis=2) > 30))  # noqa: E731
    assert changed(early, later) > 0.005  # it animates
    assert changed(with_arm, without_arm) > 0.02  # what is drawn is the arm


@pytest.mark.parametrize("sensor", ["main", "observers"])
def test_a_sensor_past_the_sampling_boundary_is_refused_in_one_line(tmp_path, capsys, sensor):
    """Table 1's y range is 0-300 mm but the samples stop at 150 (Definition 1): a sensor
    seen at y 200-220 cannot be followed, and the pour says so instead of planning at 150."""
    from apbi_lite import cli

    near = {"x": [35, 44], "y": [40, 44], "z": [36, 42]}
    far = {**near, "y": [140, 220]}
    task = {"range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]}, "main": far if sensor == "main" else near,
            "observers": [near, far] if sensor == "observers" else [near, near]}
    path = tmp_path / "far.json"
    path.write_text(json.dumps(task))
    assert cli.main(["pour", str(path), "--out", str(tmp_path / "p.html")]) == 2
    err = capsys.readouterr().err.strip()
    name = "main.y" if sensor == "main" else "observers[1].y"
    assert len(err.splitlines()) == 1 and name in err
    assert "[140, 220] mm reaches past the sampling boundary [0, 150]" in err
    assert not (tmp_path / "p.html").exists()
