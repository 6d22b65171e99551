"""The pour in meshcat: the table, arm and hand (drawn from the URDF's own shapes at the
poses pytorch-kinematics solves), both glasses and their water, the stream, the sensor
intervals, the policy frame and the pour point, animated over the whole trajectory and
exported as one self-contained static HTML page.

A meshcat ``Visualizer`` starts a server subprocess; :func:`visualizer` is the only way
this package opens one, and it kills the server on exit (meshcat 0.3.2's own
``Visualizer.close`` fails: its window has no ``close``).
"""

from __future__ import annotations

import contextlib
import io
import os
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from apbi_lite.robot.kinematics import on_one_torch_thread
from apbi_lite.robot.model import GLASS_HEIGHT, GLASS_LINK, GLASS_RADIUS, link_shapes
from apbi_lite.robot.trajectory import Layout, PourTrajectory
from apbi_lite.robot.water import INNER_HEIGHT, INNER_RADIUS, full_volume, stream_points

if TYPE_CHECKING:
    import meshcat

    from apbi_lite.task import Task

FPS = 6  # key frames per second of the animation (the viewer interpolates between them)
DROPS = 8  # spheres drawn along the stream
TABLE_HEIGHT_ABOVE_FLOOR = 0.75
HIDDEN = 1e-4  # meshcat cannot hide by animation: shrink to (almost) nothing instead
SENSOR_COLOURS = (0xD62728, 0x1F77B4, 0x2CA02C, 0x9467BD)  # main (the demonstrator), observers 1-3


def live_servers() -> list[int]:
    """pids of meshcat server processes started by this process and still running."""
    found = []
    for entry in Path("/proc").iterdir() if Path("/proc").is_dir() else ():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            parent = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            continue  # gone meanwhile, or not ours to read
        if parent == os.getpid() and ("meshcat.servers.zmqserver" in cmdline or "meshcat-server" in cmdline):
            found.append(int(entry.name))
    return found


@contextlib.contextmanager
def visualizer() -> Iterator[meshcat.Visualizer]:
    """A meshcat Visualizer whose server subprocess is killed, and whose socket is
    closed, when the block ends, however it ends. Its banner (the URL) is not printed."""
    import meshcat

    with contextlib.redirect_stdout(io.StringIO()):
        vis = meshcat.Visualizer()
    window = vis.window
    try:
        yield vis
    finally:
        window.zmq_socket.close(linger=0)
        window.server_proc.kill()
        window.server_proc.wait()
        for pipe in (window.server_proc.stdout, window.server_proc.stderr):
            pipe.close()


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


def _add_robot(vis: meshcat.Visualizer) -> list[str]:
    """Every URDF <visual>, under one node per link; returns the link names drawn."""
    import meshcat.geometry as g

    links: list[str] = []
    for i, shape in enumerate(link_shapes()):
        node = vis["robot"][shape.link][str(i)]
        node.set_object(_geometry(shape.kind, shape.size),
                        g.MeshLambertMaterial(color=_rgb(shape.rgba), opacity=shape.rgba[3]))
        node.set_transform(shape.origin @ (_rotation_y_to_z() if shape.kind == "cylinder" else np.eye(4)))
        if shape.link not in links:
            links.append(shape.link)
    return links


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
    """A glass (frame at mid-height on its axis) with a water column whose height is the
    ``level`` node's z scale: 1 = the glass's inner height."""
    import meshcat.geometry as g

    glass = vis[name]
    glass["shell"].set_object(g.Cylinder(GLASS_HEIGHT, GLASS_RADIUS),
                              g.MeshPhongMaterial(color=0xC8D2DC, opacity=0.35, depthWrite=False))
    glass["shell"].set_transform(_rotation_y_to_z())
    level = glass["level"]
    level.set_transform(_translation([0.0, 0.0, -GLASS_HEIGHT / 2 + 0.002]))
    level["water"].set_object(g.Cylinder(INNER_HEIGHT, INNER_RADIUS - 0.001),
                              g.MeshLambertMaterial(color=0x1565C0, opacity=0.85))
    level["water"].set_transform(_translation([0.0, 0.0, INNER_HEIGHT / 2]) @ _rotation_y_to_z())
    level.set_property("scale", [1.0, 1.0, max(fill, HIDDEN)])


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
    """Drops along the stream (moved every frame while water runs, hidden otherwise) and
    a puddle on the table for water that misses (grown with the missed volume)."""
    import meshcat.geometry as g

    material = g.MeshLambertMaterial(color=0x1565C0, opacity=0.9)
    for i in range(DROPS):
        vis["stream"][str(i)].set_object(g.Sphere(0.004), material)
    vis["stream"].set_property("scale", [HIDDEN] * 3)
    vis["puddle"]["water"].set_object(g.Cylinder(0.002, 0.06), material)
    vis["puddle"]["water"].set_transform(_rotation_y_to_z())
    vis["puddle"].set_property("scale", [HIDDEN] * 3)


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


@on_one_torch_thread
def draw_pour(vis: meshcat.Visualizer, trajectory: PourTrajectory, task: Task) -> None:
    """Draw the pour into ``vis`` and attach its animation (looping), key frames at
    ``FPS`` from the timed trajectory's samples."""
    import meshcat.animation as animation

    layout, timed, water = trajectory.layout, trajectory.timed, trajectory.water
    scene = vis["pour"]
    _add_furniture(scene, layout)
    links = _add_robot(scene)
    _add_glass(scene, "source", layout.fill)
    _add_glass(scene, "target", 0.0)
    standing = _translation([*layout.source, layout.table_height + GLASS_HEIGHT / 2])
    scene["target"].set_transform(_translation([*layout.target, layout.table_height + GLASS_HEIGHT / 2]))
    origin = layout.policy_origin()
    _add_sensors(scene, task, origin)
    _add_policy_frame(scene, task, origin, layout.lip_target(trajectory.policy))
    _add_stream(scene)
    _set_camera(vis, scene, np.array([0.45, 0.0, layout.table_height + 0.2]))

    poses = trajectory.link_world
    held = timed.held
    glass = np.where(held[:, None, None], poses[GLASS_LINK], standing)
    missed = np.cumsum(np.where(water.inside, 0.0, water.poured))
    missed_at = water.landing[~water.inside & (water.poured > 0)]
    if len(missed_at):
        scene["puddle"].set_transform(_translation([*missed_at.mean(axis=0)[:2], layout.table_height + 0.001]))
    for link in links:
        scene["robot"][link].set_transform(poses[link][0])
    scene["source"].set_transform(glass[0])

    anim = animation.Animation(default_framerate=FPS)
    step = max(1, int(round(1.0 / (FPS * np.diff(timed.times[:2])[0]))))
    frames = np.r_[np.arange(0, len(timed.times), step), len(timed.times) - 1]
    for frame_index, i in enumerate(frames):
        frame = anim.at_frame(scene, frame_index)
        for link in links:
            frame["robot"][link].set_transform(poses[link][i])
        frame["source"].set_transform(glass[i])
        frame["source"]["level"].set_property("scale", "vector3",
                                              [1.0, 1.0, max(water.remaining[i] / full_volume(), HIDDEN)])
        frame["target"]["level"].set_property("scale", "vector3",
                                              [1.0, 1.0, max(water.in_target[i] / full_volume(), HIDDEN)])
        running = water.flow[i] > 0 or water.flow[min(i + step, len(timed.times) - 1)] > 0
        frame["stream"].set_property("scale", "vector3", [1.0 if running else HIDDEN] * 3)
        if running:
            floor = layout.rim_height if water.inside[i] else layout.table_height
            for k, point in enumerate(stream_points(water.lips[i], water.velocity[i], floor, DROPS)):
                frame["stream"][str(k)].set_transform(_translation(point))
        if len(missed_at):
            frame["puddle"].set_property("scale", "vector3",
                                         [max(min(1.0, 5 * missed[i] / full_volume()), HIDDEN)] * 2 + [1.0])
    vis.set_animation(anim, play=True, repetitions=1000)


def pour_page(trajectory: PourTrajectory, task: Task) -> str:
    """The animated pour as one self-contained HTML page (viewer script inlined, no server)."""
    with visualizer() as vis:
        draw_pour(vis, trajectory, task)
        return vis.static_html()


INLINE_SCENE_VARIABLE = "APBI_LITE_INLINE_SCENE"


def notebook_html(page: str, height: int = 480) -> str:
    """What notebook 07 displays for the static page ``page``: the page itself in an
    iframe (:func:`embed`), which survives nbconvert's HTML export and plays offline,
    unless the environment variable ``APBI_LITE_INLINE_SCENE`` is ``0``, when a short
    note stands in for it. The page is about 1.3 MB: set the variable to 0 when executing
    the notebook in place for committing (committed notebooks stay under 1 MB); the book,
    built with the variable unset, carries the animation."""
    if os.environ.get(INLINE_SCENE_VARIABLE) == "0":
        return (f"<p><em>The 3-D animation ({len(page.encode()) / 1e6:.1f} MB) is left out of this copy "
                f"({INLINE_SCENE_VARIABLE}=0). Run the notebook to see it here, or write it to a file with "
                "<code>apbi-lite pour --out pour.html</code> and open that in a browser.</em></p>")
    return embed(page, height)


def embed(html: str, height: int = 480) -> str:
    """HTML that shows ``html`` (a static page) in an iframe ``srcdoc``: it survives
    notebook-to-HTML export; the leading div avoids IPython's iframe warning."""
    escaped = html.replace("&", "&amp;").replace('"', "&quot;")
    return (f'<div style="height: {height}px; width: 100%"><iframe srcdoc="{escaped}" '
            f'style="width: 100%; height: 100%; border: none"></iframe></div>')
