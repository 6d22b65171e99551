"""Notebook 07's explorer: a moved pour point is solved by IK and the arm moves there in
the live viewer (transforms only, no redrawn scene); an unreachable point is one line; the
joint sliders teleoperate the arm; closing stops the viewer's server."""

import base64
import io
import math
from pathlib import Path

import nbformat
import numpy as np
import pytest
from PIL import Image

import apbi_lite
from apbi_lite.robot import explorer as explorer_module
from apbi_lite.robot import plan_pour
from apbi_lite.robot.explorer import CLOSED_NOTE, PourExplorer
from apbi_lite.robot.kinematics import link_poses
from apbi_lite.robot.model import GLASS_LINK
from apbi_lite.robot.scene import drawn_links, live_servers
from apbi_lite.robot.water import INNER_RADIUS
from apbi_lite.widgets import METADATA_KEY, WIDGET_VIEW


@pytest.fixture(scope="module")
def trajectory():
    return plan_pour({"x": 37.0, "y": 43.0, "z": 40.0})


@pytest.fixture
def explorer(trajectory):
    """A fresh explorer per test: opening another (as some tests do) closes the open one."""
    opened = PourExplorer(trajectory, apbi_lite.paper_task())
    yield opened
    opened.close()


@pytest.fixture
def sent(explorer, monkeypatch):
    """The meshcat commands (type, path) the explorer sends during a test."""
    commands = []
    window = explorer.vis.window
    send = window.send

    def recording(command):
        lowered = command.lower()
        commands.append((lowered["type"], lowered["path"]))
        send(command)

    monkeypatch.setattr(window, "send", recording)
    return commands


def _lip(explorer, q) -> np.ndarray:
    layout = explorer.trajectory.layout
    return (link_poses(q, explorer._closure)[GLASS_LINK] @ np.append(layout.lip_offset(), 1.0))[:3]


def test_it_opens_at_the_planned_pour_with_its_verdict(explorer, trajectory):
    assert explorer.status.value.startswith("pour point (37, 43, 40) mm: IK reaches the pour pose")
    assert "lands 100% of its water inside (pours into the glass)" in explorer.status.value
    assert np.linalg.norm(_lip(explorer, explorer.view.q) - trajectory.layout.lip_target(trajectory.policy)) < 1e-3
    assert explorer.view.stream is not None and explorer.view.lands_inside  # pouring, into the glass
    end = explorer.view.stream[-1]  # where the drawn stream ends: on the rim's plane, inside the opening
    layout = trajectory.layout
    assert end[2] == pytest.approx(layout.rim_height, abs=1e-9)
    assert math.hypot(end[0] - layout.target[0], end[1] - layout.target[1]) < INNER_RADIUS


def test_the_committed_notebook_shows_the_arm_and_the_status_line(explorer):
    """Without a kernel (a code host, JupyterLab before a run) the output is a picture of
    the arm and the status line, marked as an explorer's (the book and the pre-save hook
    then drop the widget view, which would show "Error displaying widget")."""
    data, metadata = explorer._repr_mimebundle_()
    assert {WIDGET_VIEW, "image/png", "text/html", "text/plain"} <= set(data) and METADATA_KEY in metadata
    page = data["text/html"]  # the book's: every control disabled at its value, and why
    assert page.count("disabled") == 3 + 7 and "needs a running kernel" in page and data["image/png"] in page
    assert 'value="37"' in page and explorer.status.value in page
    assert data["text/plain"] == f"3-D pour explorer (needs a running kernel): {explorer.status.value}"
    picture = Image.open(io.BytesIO(base64.b64decode(data["image/png"])))
    assert picture.size[0] > 300 and len(np.unique(np.asarray(picture.convert("L")))) > 10  # drawn, not blank


def test_an_explorer_that_fails_to_open_stops_its_server(trajectory, monkeypatch):
    def broken(*_args, **_kwargs):
        raise RuntimeError("the scene could not be drawn")

    monkeypatch.setattr(explorer_module, "draw_scene", broken)
    with pytest.raises(RuntimeError, match="the scene could not be drawn"):
        PourExplorer(trajectory, apbi_lite.paper_task())
    assert live_servers() == [] and PourExplorer._open is None


def test_moving_the_pour_point_solves_ik_and_only_moves_the_scene(explorer, sent, trajectory):
    explorer.point["y"].value = 80.0  # as a release of the slider does
    layout = trajectory.layout
    goal = layout.lip_target({"x": 37.0, "y": 80.0, "z": 40.0})
    assert np.linalg.norm(_lip(explorer, explorer.view.q) - goal) < 1e-3  # the lip is where the slider put it
    assert math.degrees(explorer.view.tilt) == pytest.approx(layout.hold_tilt_deg, abs=1.0)  # level, as the hold starts
    assert explorer.status.value.startswith("pour point (37, 80, 40) mm: IK reaches the pour pose within")
    assert "misses the glass" in explorer.status.value  # 37 mm off sideways: the tolerance map's verdict too
    assert [c.value for c in explorer.joints] == pytest.approx(np.degrees(explorer.view.q))
    types = {t for t, _ in sent}
    assert types <= {"set_transform", "set_property"}  # nothing is redrawn
    moved = {path for t, path in sent if t == "set_transform"}
    assert {f"/meshcat/pour/robot/{link}" for link in drawn_links()} | {"/meshcat/pour/source"} <= moved


def test_an_unreachable_pour_point_is_one_line_and_leaves_the_arm(explorer, sent):
    before = explorer.view.q.copy()
    explorer.point["x"].value = explorer.point["x"].max  # 550 mm: past the arm's reach
    status = explorer.status.value
    assert "\n" not in status and "out of reach" in status and "the arm stays where it was" in status
    assert status.startswith(f"pour point ({explorer.point['x'].max:.0f}, ")
    assert np.array_equal(explorer.view.q, before) and sent == []


def test_the_joint_sliders_teleoperate_the_arm(explorer, sent):
    explorer.point["x"].value = 37.0
    explorer.point["y"].value = 43.0
    lip = explorer.view.lip
    sent.clear()
    explorer.joints[0].value -= 10.0  # the base joint turns the whole arm about the vertical axis
    turn = math.radians(-10.0)  # (away from its limit: the pour holds joint 1 at 140 of its 149 degrees)
    rotated = np.array([[math.cos(turn), -math.sin(turn), 0.0], [math.sin(turn), math.cos(turn), 0.0],
                        [0.0, 0.0, 1.0]]) @ lip
    assert np.allclose(explorer.view.lip, rotated, atol=1e-6)
    origin = explorer.trajectory.layout.policy_origin()
    shown = np.array([explorer.point[a].value for a in "xyz"])
    assert np.allclose(shown, np.clip((rotated - origin) * 1000, [c.min for c in explorer.point.values()],
                                      [c.max for c in explorer.point.values()]))
    assert explorer.status.value.startswith("lip at (")
    moved = {path for t, path in sent if t == "set_transform"}
    assert moved >= {f"/meshcat/pour/robot/{link}" for link in drawn_links()}


def test_an_upright_glass_pours_nothing(explorer, sent):
    upright = np.degrees(explorer.trajectory.timed.q[0])  # the start: the glass stands on the table, unheld
    explorer._set_controls(joints=upright[:-1])  # all but the last slider, without moving the arm
    explorer.joints[-1].value = float(upright[-1])
    assert explorer.view.stream is None and "no water leaves (it spills from 78 deg)" in explorer.status.value
    assert ("set_property", "/meshcat/pour/stream") in sent


def test_closing_stops_the_server_and_disables_the_controls(trajectory):
    first = PourExplorer(trajectory, apbi_lite.paper_task())
    server = first.vis.window.server_proc
    second = PourExplorer(trajectory, apbi_lite.paper_task())  # opening another closes the first
    assert server.poll() is not None and first.vis is None and first.viewer.value == CLOSED_NOTE
    assert all(c.disabled for c in (*first.point.values(), *first.joints))
    assert "This explorer needs a running kernel (<code>make lab</code>)" in CLOSED_NOTE
    assert len(live_servers()) == 1
    second.close()
    second.close()  # closing twice is harmless
    assert "127.0.0.1" not in second.viewer.value and live_servers() == []


def test_what_notebook_07_tells_a_student_to_try(trajectory):
    """Section 8's three suggestions give what its prose says they give."""
    tried = PourExplorer(trajectory, apbi_lite.paper_task())
    try:
        tried.point["x"].value = -3.0
        assert "lands 2% of its water inside (misses the glass)" in tried.status.value
        tried.point["x"].value = 67.0
        assert "lands 99% of its water inside (pours into the glass)" in tried.status.value
        tried.point["x"].value = 77.0
        assert "lands 18% of its water inside (misses the glass)" in tried.status.value
        tried.point["x"].value = 550.0
        assert tried.point["x"].max == 550.0 and "is out of reach" in tried.status.value
        tried.point["x"].value = 37.0
        tried.joints[6].value += 30.0
        assert "the glass tilted 60 deg: no water leaves (it spills from 78 deg)" in tried.status.value
    finally:
        tried.close()


def test_notebook_07_leaves_its_explorer_open_after_run_all():
    """Run All Cells runs every cell after the explorer's: none of them may close it, or open
    another (which closes it). Its viewer's server dies with the kernel
    (apbi_lite.robot.meshcat_server), so nothing needs closing for tidiness."""
    path = Path(__file__).resolve().parents[2] / "notebooks" / "07_arm_pour.ipynb"
    code = [c.source for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]
    opened = [i for i, source in enumerate(code) if "PourExplorer(" in source]
    assert len(opened) == 1, "notebook 07 should open one explorer"
    later = code[opened[0] + 1:]
    assert not [s for s in later if ".close()" in s or "PourExplorer(" in s], \
        "a cell after the explorer's closes it: Run All Cells leaves it closed"
