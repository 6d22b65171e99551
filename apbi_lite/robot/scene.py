"""The pour in meshcat: the table, arm and hand (drawn from the URDF's own shapes at the
poses pytorch-kinematics solves), both glasses and their water, the stream, the sensor
intervals, the policy frame and the pour point, animated over the whole trajectory and
exported as one self-contained static HTML page; and the scene's parts posed one at a
time, for the explorer (:mod:`apbi_lite.robot.explorer`).

A visualizer needs a server: :func:`open_visualizer` starts the package's own
(:mod:`apbi_lite.robot.meshcat_server`: on 127.0.0.1 only, gone with the process that
started it) and :func:`close_visualizer` stops it; :func:`visualizer` does both around a
block. meshcat 0.3.2's ``Visualizer()`` would start its own server, which listens on
every interface and outlives a parent killed with SIGKILL.

A notebook that shows the page inline is 1.3 MB bigger: :func:`strip_scenes`, part of the
Jupyter server's pre-save hook (``jupyter-config/``, :mod:`apbi_lite.saving`), saves a
short note in its place.
"""

from __future__ import annotations

import contextlib
import os
import select
import subprocess
import sys
import time
from collections.abc import Iterator
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from apbi_lite.robot.model import GLASS_HEIGHT, GLASS_LINK, GLASS_RADIUS, link_shapes
from apbi_lite.robot.trajectory import Layout, PourTrajectory
from apbi_lite.robot.water import INNER_HEIGHT, INNER_RADIUS, full_volume, stream_points

if TYPE_CHECKING:
    import meshcat
    import meshcat.animation

    from apbi_lite.task import Task

FPS = 6  # key frames per second of the animation (the viewer interpolates between them)
DROPS = 8  # spheres drawn along the stream
TABLE_HEIGHT_ABOVE_FLOOR = 0.75
HIDDEN = 1e-4  # the smallest scale drawn (a zero scale makes a singular matrix); hidden parts are also made invisible
EMPTY = 0.005  # a water column below this share of the glass's inner height (1 mm) is not drawn
SENSOR_COLOURS = (0xD62728, 0x1F77B4, 0x2CA02C, 0x9467BD)  # main (the demonstrator), observers 1-3
SERVER_SCRIPT = Path(__file__).with_name("meshcat_server.py")
SCENE_PATH = ("meshcat", "pour")  # the scene's root in the viewer's tree
START_TIMEOUT_S = 30.0  # the longest a meshcat server may take to print its URLs


def live_servers() -> list[int]:
    """pids of meshcat server processes started by this process and still running."""
    found = []
    for entry in Path("/proc").iterdir() if Path("/proc").is_dir() else ():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except (OSError, ValueError, IndexError):
            continue  # gone meanwhile, or not ours to read
        running = fields[0] != "Z"
        ours = int(fields[1]) == os.getpid()
        if running and ours and any(name in cmdline for name in (SERVER_SCRIPT.name, "meshcat.servers.zmqserver")):
            found.append(int(entry.name))
    return found


def start_server() -> tuple[subprocess.Popen, str, str]:
    """Start the package's meshcat server (:mod:`apbi_lite.robot.meshcat_server`) as a
    child of this process, in a session of its own (a kernel interrupt does not stop it);
    return it with its zmq and web URLs. A server that has not printed them within
    ``START_TIMEOUT_S`` is killed, and the error says so (a hung server must not hang the
    kernel)."""
    server = subprocess.Popen([sys.executable, "-u", str(SERVER_SCRIPT), str(os.getpid())],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, start_new_session=True)
    assert server.stdout is not None
    urls: dict[str, str] = {}
    pending = b""
    deadline = time.monotonic() + START_TIMEOUT_S
    while len(urls) < 2:
        ready, _, _ = select.select([server.stdout], [], [], max(0.0, deadline - time.monotonic()))
        chunk = os.read(server.stdout.fileno(), 4096) if ready else b""
        if not chunk:  # end of output (the server has exited) or the deadline passed
            server.kill()
            server.wait()
            server.stdout.close()
            why = f"exited (status {server.returncode})" if ready else f"printed no URLs within {START_TIMEOUT_S:g} s"
            raise RuntimeError(f"the meshcat server {why} before it started serving")
        *lines, pending = (pending + chunk).split(b"\n")
        for line in lines:
            key, _, value = line.decode(errors="replace").strip().partition("=")
            if key in ("zmq_url", "web_url"):
                urls[key] = value
    return server, urls["zmq_url"], urls["web_url"]


def open_visualizer() -> meshcat.Visualizer:
    """A meshcat Visualizer connected to a server of its own (:func:`start_server`);
    :func:`close_visualizer` stops it."""
    import meshcat
    from meshcat.visualizer import ViewerWindow

    server, zmq_url, web_url = start_server()
    # ViewerWindow's __init__ would start meshcat's own server, or ask ours for the URL it printed
    window = ViewerWindow.__new__(ViewerWindow)
    window.server_proc, window.zmq_url, window.web_url = server, zmq_url, web_url
    window.connect_zmq()
    return meshcat.Visualizer(window=window)


def close_visualizer(vis: meshcat.Visualizer) -> None:
    """Close the visualizer's socket and kill its server (meshcat 0.3.2's own
    ``Visualizer.close`` fails: its window has no ``close``)."""
    window = vis.window
    window.zmq_socket.close(linger=0)
    window.server_proc.kill()
    window.server_proc.wait()
    window.server_proc.stdout.close()


@contextlib.contextmanager
def visualizer() -> Iterator[meshcat.Visualizer]:
    """A meshcat Visualizer whose server is killed, and whose socket is closed, when the
    block ends, however it ends."""
    vis = open_visualizer()
    try:
        yield vis
    finally:
        close_visualizer(vis)


def _rotation_y_to_z() -> np.ndarray:
    """three.js cylinders lie along y; URDF and our glasses along z."""
    turn = np.eye(4)
    turn[1:3, 1:3] = [[0.0, -1.0], [1.0, 0.0]]
    return turn


def _geometry(kind: str, size: tuple[float, ...]):
    import meshcat.geometry as g

    if kind == "box":
        return g.Box(list(size))
    if kind == "cylinder":
        return g.Cylinder(size[1], size[0])
    return g.Sphere(size[0])


def _rgb(rgba: tuple[float, ...]) -> int:
    r, g, b = (int(round(255 * c)) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


def _translation(xyz) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, 3] = xyz
    return pose


def _add_robot(vis: meshcat.Visualizer) -> None:
    """Every URDF <visual>, under one node per link (:func:`drawn_links`)."""
    import meshcat.geometry as g

    for i, shape in enumerate(link_shapes()):
        node = vis["robot"][shape.link][str(i)]
        node.set_object(_geometry(shape.kind, shape.size),
                        g.MeshLambertMaterial(color=_rgb(shape.rgba), opacity=shape.rgba[3]))
        node.set_transform(shape.origin @ (_rotation_y_to_z() if shape.kind == "cylinder" else np.eye(4)))


def _add_furniture(vis: meshcat.Visualizer, layout: Layout) -> None:
    """The table (its top at ``layout.table_height``, with legs) and the pedestal under the
    arm's base."""
    import meshcat.geometry as g

    wood, steel = g.MeshLambertMaterial(color=0xB08A5A), g.MeshLambertMaterial(color=0x5A5E66)
    top = layout.table_height
    floor = top - TABLE_HEIGHT_ABOVE_FLOOR
    size = (layout.table_x[1] - layout.table_x[0], layout.table_y[1] - layout.table_y[0], 0.04)
    centre = (sum(layout.table_x) / 2, sum(layout.table_y) / 2)
    vis["table"]["top"].set_object(g.Box(list(size)), wood)
    vis["table"]["top"].set_transform(_translation([*centre, top - size[2] / 2]))
    leg = TABLE_HEIGHT_ABOVE_FLOOR - size[2]
    for i, (sx, sy) in enumerate(((-1, -1), (-1, 1), (1, -1), (1, 1))):
        corner = [centre[0] + sx * (size[0] / 2 - 0.04), centre[1] + sy * (size[1] / 2 - 0.04)]
        vis["table"][f"leg{i}"].set_object(g.Box([0.04, 0.04, leg]), wood)
        vis["table"][f"leg{i}"].set_transform(_translation([*corner, floor + leg / 2]))
    vis["pedestal"].set_object(g.Box([0.3, 0.3, -floor]), steel)
    vis["pedestal"].set_transform(_translation([0.0, 0.0, floor / 2]))


def _add_glass(vis: meshcat.Visualizer, name: str, fill: float) -> None:
    """A glass (frame at mid-height on its axis) with a water column standing on its
    bottom (``water``) whose height is the ``water/level`` node's z scale: 1 = the glass's
    inner height (:func:`set_water`). The level node has no transform of its own: a static
    page replays a node's properties before its transform, which would reset the scale."""
    import meshcat.geometry as g

    glass = vis[name]
    glass["shell"].set_object(g.Cylinder(GLASS_HEIGHT, GLASS_RADIUS),
                              g.MeshPhongMaterial(color=0xC8D2DC, opacity=0.35, depthWrite=False))
    glass["shell"].set_transform(_rotation_y_to_z())
    glass["water"].set_transform(_translation([0.0, 0.0, -GLASS_HEIGHT / 2 + 0.002]))
    column = glass["water"]["level"]["column"]
    column.set_object(g.Cylinder(INNER_HEIGHT, INNER_RADIUS - 0.001),
                      g.MeshLambertMaterial(color=0x1565C0, opacity=0.85))
    column.set_transform(_translation([0.0, 0.0, INNER_HEIGHT / 2]) @ _rotation_y_to_z())
    set_water(vis, name, fill)


def _add_sensors(vis: meshcat.Visualizer, task: Task, origin: np.ndarray) -> None:
    """Table 1's intervals as translucent boxes in the policy frame: main sensor first."""
    import meshcat.geometry as g

    for i, sensor in enumerate((task.main, *task.observers)):
        low = np.array([sensor[a][0] for a in ("x", "y", "z")]) / 1000.0
        high = np.array([sensor[a][1] for a in ("x", "y", "z")]) / 1000.0
        node = vis["sensors"]["main" if i == 0 else f"observer{i}"]
        node.set_object(g.Box(list(np.maximum(high - low, 0.0005))),
                        g.MeshLambertMaterial(color=SENSOR_COLOURS[i % len(SENSOR_COLOURS)], opacity=0.25))
        node.set_transform(_translation(origin + (low + high) / 2))


def _add_policy_frame(vis: meshcat.Visualizer, task: Task, origin: np.ndarray, lip: np.ndarray) -> None:
    """The policy frame's axes at its origin, its range as a wireframe box, the pour point."""
    import meshcat.geometry as g

    span = np.array([task.ranges[a][1] - task.ranges[a][0] for a in ("x", "y", "z")]) / 1000.0
    start = np.array([task.ranges[a][0] for a in ("x", "y", "z")]) / 1000.0
    vis["policy"]["axes"].set_object(g.triad(0.05))
    vis["policy"]["axes"].set_transform(_translation(origin))
    vis["policy"]["range"].set_object(g.Box(list(span)),
                                      g.MeshBasicMaterial(color=0x888888, wireframe=True, opacity=0.5))
    vis["policy"]["range"].set_transform(_translation(origin + start + span / 2))
    vis["policy"]["pour point"].set_object(g.Sphere(0.004), g.MeshLambertMaterial(color=0xFFB000))
    vis["policy"]["pour point"].set_transform(_translation(lip))


def _add_stream(vis: meshcat.Visualizer) -> None:
    """Drops along the stream (shown while water runs) and a puddle on the table for
    water that misses (grown with the missed volume), both hidden to begin with."""
    import meshcat.geometry as g

    material = g.MeshLambertMaterial(color=0x1565C0, opacity=0.9)
    for i in range(DROPS):
        vis["stream"][str(i)].set_object(g.Sphere(0.004), material)
    vis["stream"].set_property("visible", False)
    vis["puddle"]["spread"]["water"].set_object(g.Cylinder(0.002, 0.06), material)
    vis["puddle"]["spread"]["water"].set_transform(_rotation_y_to_z())
    vis["puddle"]["spread"].set_property("visible", False)  # scaled and shown by the animation


def _set_camera(vis: meshcat.Visualizer, scene: meshcat.Visualizer, look_at: np.ndarray) -> None:
    """Aim the camera at ``look_at`` (world). This viewer's orbit controls always look at
    the origin, so the scene is shifted to put ``look_at`` there."""
    scene.set_transform(_translation(-look_at))
    # the camera's position is in three.js' y-up frame: world (x, y, z) is (x, z, -y) there
    vis["/Cameras/default/rotated/<object>"].set_property("position", [0.25, 0.22, -0.62])
    for hidden in ("/Axes", "/Grid"):
        vis[hidden].set_property("visible", False)
    vis["/Background"].set_property("top_color", [0.97, 0.97, 0.98])
    vis["/Background"].set_property("bottom_color", [0.78, 0.80, 0.84])


@lru_cache(maxsize=1)
def drawn_links() -> tuple[str, ...]:
    """The links the scene draws (those with a URDF <visual>), in the URDF's order."""
    return tuple(dict.fromkeys(shape.link for shape in link_shapes()))


def standing_pose(layout: Layout, where: tuple[float, float]) -> np.ndarray:
    """The pose of a glass standing on the table at ``where`` (x, y)."""
    return _translation([*where, layout.table_height + GLASS_HEIGHT / 2])


def draw_scene(vis: meshcat.Visualizer, trajectory: PourTrajectory, task: Task) -> meshcat.Visualizer:
    """Draw the pour's scene into ``vis`` with the arm and the source glass at the
    trajectory's first sample, no stream; return the scene's root node."""
    layout = trajectory.layout
    scene = vis[SCENE_PATH[-1]]
    _add_furniture(scene, layout)
    _add_robot(scene)
    _add_glass(scene, "source", layout.fill)
    _add_glass(scene, "target", 0.0)
    scene["target"].set_transform(standing_pose(layout, layout.target))
    origin = layout.policy_origin()
    _add_sensors(scene, task, origin)
    _add_policy_frame(scene, task, origin, layout.lip_target(trajectory.policy))
    _add_stream(scene)
    _set_camera(vis, scene, np.array([0.45, 0.0, layout.table_height + 0.2]))
    missed_at = trajectory.water.landing[(trajectory.water.inside < 1.0) & (trajectory.water.poured > 0)]
    if len(missed_at):
        scene["puddle"].set_transform(_translation([*missed_at.mean(axis=0)[:2], layout.table_height + 0.001]))
    pose_arm(scene, {link: poses[0] for link, poses in trajectory.link_world.items()})
    scene["source"].set_transform(standing_pose(layout, layout.source))
    return scene


def pose_arm(scene: meshcat.Visualizer, link_world: dict[str, np.ndarray]) -> None:
    """Put every drawn link at its world pose (4, 4) in ``link_world``."""
    for link in drawn_links():
        scene["robot"][link].set_transform(link_world[link])


def set_water(scene: meshcat.Visualizer, glass: str, fraction: float) -> None:
    """Fill the glass ``glass`` ("source" or "target") to ``fraction`` of its inner height;
    an empty glass draws no water (not a flat disc)."""
    level = scene[glass]["water"]["level"]
    level.set_property("scale", [1.0, 1.0, max(fraction, HIDDEN)])
    level.set_property("visible", bool(fraction >= EMPTY))


def show_stream(scene: meshcat.Visualizer, points: np.ndarray | None) -> None:
    """Draw the stream's drops at ``points`` (DROPS, 3), or hide it (None)."""
    if points is not None:
        for k, point in enumerate(points):
            scene["stream"][str(k)].set_transform(_translation(point))
    scene["stream"].set_property("visible", points is not None)


def key_samples(times: np.ndarray) -> np.ndarray:
    """The sample each key frame shows: the first at or after every 1/FPS s of ``times``
    (the viewer plays key frame k at k/FPS s), and the last sample."""
    keys = np.r_[np.arange(0.0, times[-1], 1.0 / FPS), times[-1]]
    return np.minimum(np.searchsorted(times, keys - 1e-9), len(times) - 1)


def pour_animation(trajectory: PourTrajectory) -> meshcat.animation.Animation:
    """The pour as meshcat key frames at ``FPS`` from the timed trajectory's samples
    (:func:`key_samples`); the stream shows in a frame when water runs before the next.

    Every animated node is keyed at every frame, from the first to the last: the viewer
    loops each node's clip over its own length, so a clip that ended early (the stream's
    drops, keyed only while water ran) would drift out of step from the second loop on.
    What is not there is made invisible (``visible`` keys): the stream while no water
    runs, a glass's water while it is empty, the puddle while nothing has missed.
    """
    import meshcat.animation as animation
    from meshcat.path import Path as NodePath

    layout, timed, water = trajectory.layout, trajectory.timed, trajectory.water
    poses = trajectory.link_world
    glass = np.where(timed.held[:, None, None], poses[GLASS_LINK], standing_pose(layout, layout.source))
    missed = np.cumsum((1.0 - water.inside) * water.poured)
    any_missed = bool(missed[-1] > 0)
    frames = key_samples(timed.times)
    following = np.r_[frames[1:], frames[-1]]
    running = np.array([water.flow[i:j + 1].max() > 0 for i, j in zip(frames, following)])
    drops: list[np.ndarray | None] = [
        stream_points(water.lips[i], water.velocity[i],
                      layout.rim_height if water.inside[i] >= 0.5 else layout.table_height, DROPS) if run else None
        for i, run in zip(frames, running)]
    held_drops = _hold_nearest(drops)

    anim = animation.Animation(default_framerate=FPS)
    root = NodePath(SCENE_PATH)
    for frame_index, i in enumerate(frames):
        frame = animation.AnimationFrameVisualizer(anim, root, frame_index)
        for link in drawn_links():
            frame["robot"][link].set_transform(poses[link][i])
        frame["source"].set_transform(glass[i])
        for name, volume in (("source", water.remaining[i]), ("target", water.in_target[i])):
            fraction = volume / full_volume()
            frame[name]["water"]["level"].set_property("scale", "vector3", [1.0, 1.0, max(fraction, HIDDEN)])
            frame[name]["water"]["level"].set_property("visible", "boolean", bool(fraction >= EMPTY))
        frame["stream"].set_property("visible", "boolean", bool(running[frame_index]))
        points = held_drops[frame_index]
        if points is not None:
            for k, point in enumerate(points):  # drops are spheres: no rotation to key
                frame["stream"][str(k)].set_property("position", "vector3", [float(v) for v in point])
        if any_missed:
            grown = max(min(1.0, 5 * missed[i] / full_volume()), HIDDEN)
            frame["puddle"]["spread"].set_property("scale", "vector3", [grown, grown, 1.0])
            frame["puddle"]["spread"].set_property("visible", "boolean", bool(missed[i] > 0))
    return anim


def _hold_nearest(values: list[np.ndarray | None]) -> list[np.ndarray | None]:
    """Each None replaced by the last value before it (before the first value: by that one)."""
    known = [v for v in values if v is not None]
    held, current = [], known[0] if known else None
    for value in values:
        current = value if value is not None else current
        held.append(current)
    return held


def draw_pour(vis: meshcat.Visualizer, trajectory: PourTrajectory, task: Task) -> None:
    """Draw the pour into ``vis`` and attach its animation (looping)."""
    draw_scene(vis, trajectory, task)
    vis.set_animation(pour_animation(trajectory), play=True, repetitions=1000)


def pour_page(trajectory: PourTrajectory, task: Task) -> str:
    """The animated pour as one self-contained HTML page (viewer script inlined, no server)."""
    with visualizer() as vis:
        draw_pour(vis, trajectory, task)
        return vis.static_html()


INLINE_SCENE_VARIABLE = "APBI_LITE_INLINE_SCENE"
#: The class of the element that holds an embedded page: :func:`strip_scenes` finds it by this.
SCENE_CLASS = "apbi-lite-scene"


def left_out_note(megabytes: float, why: str) -> str:
    """What stands in for an embedded scene of ``megabytes`` MB in a saved notebook."""
    return (f"<p><em>The 3-D animation ({megabytes:.1f} MB) is left out of this copy ({why}). Run the notebook "
            "to see it here, or write it to a file with <code>apbi-lite pour --out pour.html</code> and open "
            "that in a browser.</em></p>")


def notebook_html(page: str, height: int = 480) -> str:
    """What notebook 07 displays for the static page ``page``: the page itself in an
    iframe (:func:`embed`), which survives nbconvert's HTML export and plays offline,
    unless the environment variable ``APBI_LITE_INLINE_SCENE`` is ``0``, when a short
    note stands in for it. The page is about 1.3 MB: set the variable to 0 when executing
    the notebook in place for committing (committed notebooks stay under 1 MB); the book,
    built with the variable unset, carries the animation. A notebook saved from
    ``make lab`` drops the page too (:func:`strip_scenes`)."""
    if os.environ.get(INLINE_SCENE_VARIABLE) == "0":
        return left_out_note(len(page.encode()) / 1e6, f"{INLINE_SCENE_VARIABLE}=0")
    return embed(page, height)


def embed(html: str, height: int = 480) -> str:
    """HTML that shows ``html`` (a static page) in an iframe ``srcdoc``: it survives
    notebook-to-HTML export; the leading div (class ``SCENE_CLASS``) avoids IPython's
    iframe warning."""
    escaped = html.replace("&", "&amp;").replace('"', "&quot;")
    return (f'<div class="{SCENE_CLASS}" style="height: {height}px; width: 100%"><iframe srcdoc="{escaped}" '
            f'style="width: 100%; height: 100%; border: none"></iframe></div>')


def strip_scenes(model: dict, **_: object) -> None:
    """Part of the Jupyter pre-save hook (:mod:`apbi_lite.saving`): in a notebook about to
    be saved, replace every output that embeds a scene (:func:`embed`) by
    :func:`left_out_note`, so that running notebook 07 and saving it keeps the file
    small. The notebook open in the browser keeps showing the scene."""
    if model.get("type") != "notebook" or not isinstance(model.get("content"), dict):
        return
    for cell in model["content"].get("cells", []):
        for output in cell.get("outputs", []):
            html = output.get("data", {}).get("text/html")
            text = "".join(html) if isinstance(html, list) else html
            if isinstance(text, str) and f'class="{SCENE_CLASS}"' in text:
                note = left_out_note(len(text.encode()) / 1e6, "saved without it")
                output["data"] = {"text/html": note, "text/plain": "<the 3-D animation, left out of the saved copy>"}
