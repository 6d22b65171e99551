"""Notebook 07's explorer: drag the pour point (x, y, z) and watch inverse kinematics put
the glass there in the live meshcat viewer and the stream land, or turn the joints one at
a time (teleoperation) and watch the lip and the stream follow.

The scene is drawn once (:func:`apbi_lite.robot.scene.draw_scene`); a move only sends
the links', the glass's and the stream's new transforms. A moved pour point is solved at
the start of the pour's hold (the glass level), warm-started from the arm's current
posture, and its verdict is the planned pour moved rigidly there (:func:`apbi_lite.robot.tolerance.shifted_shares`),
as in the tolerance map. The stream drawn leaves the lip along the glass's axis at the
pour's peak exit speed whenever the glass is tilted past the spill tilt of its fill (the
project's reading, for the picture; the planned pour's water is in ``water``).

The viewer is a meshcat server of its own on 127.0.0.1 (see :mod:`apbi_lite.robot.meshcat_server`):
it needs a running kernel. Where widgets do not render (a committed notebook, a code host,
the static book) the output is the arm drawn from the side and from above
(:meth:`PourExplorer.still_figure`) with the status line. :meth:`PourExplorer.close` stops it and leaves the controls
disabled beside a note that says so; opening a new explorer closes the previous one.
"""

from __future__ import annotations

import base64
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from apbi_lite.robot.kinematics import inverse_kinematics, link_poses, pose_errors
from apbi_lite.robot.model import GLASS_LINK, JOINT_LIMITS
from apbi_lite.robot.scene import (
    DROPS,
    close_visualizer,
    draw_scene,
    drawn_links,
    open_visualizer,
    pose_arm,
    show_stream,
)
from apbi_lite.robot.tolerance import shifted_shares
from apbi_lite.robot.trajectory import POLICY_AXES, PourTrajectory, Waypoints, flange_targets
from apbi_lite.robot.water import (
    INNER_RADIUS,
    LANDS_IN,
    exit_direction,
    inside_opening,
    rim_crossings,
    spill_tilt,
    stream_points,
    tilt_of,
)
from apbi_lite.widgets import METADATA_KEY, NEEDS_KERNEL, fixed_control, png, slider, static_markup

if TYPE_CHECKING:
    import meshcat
    from matplotlib.figure import Figure

    from apbi_lite.task import Task

#: IK starts per move: the current posture (the solution nearest it wins, so a small move
#: stays on its branch) and random ones (a long move may need another branch).
RESTARTS = 20
#: How far (mm) the pour-point sliders reach beyond the task's range (not below its z:
#: the table is there), so that a student finds where the arm's reach ends.
BEYOND_RANGE_MM = 400.0
CLOSED_NOTE = ("<p><em>This explorer needs a running kernel (<code>make lab</code>): its 3-D view is a meshcat "
               "server of the kernel's own, stopped now. Run the cell again to reopen it.</em></p>")


@dataclass(frozen=True)
class ArmView:
    """What the scene shows for one arm posture ``q`` (rad): every link's world pose, the
    source glass's lip (world, m) and tilt (rad from upright), and the stream's points
    (None when no water leaves) with whether it lands inside the target's opening."""

    q: np.ndarray
    link_world: dict[str, np.ndarray]
    lip: np.ndarray
    tilt: float
    stream: np.ndarray | None
    lands_inside: bool


class PourExplorer:
    """Controls (the pour point in mm, the seven joints in degrees) and a live meshcat view
    of ``trajectory``'s scene, starting at its hold (the glass level)."""

    _open: ClassVar[PourExplorer | None] = None

    def __init__(self, trajectory: PourTrajectory, task: Task, height: int = 420):

        if PourExplorer._open is not None:
            PourExplorer._open.close()
        self.trajectory = trajectory
        layout, water = trajectory.layout, trajectory.water
        hold = trajectory.timed.phases.index("pour")
        self._closure = float(trajectory.timed.closures[hold])
        self._speed = float(water.speed[np.argmax(water.flow)])  # the pour's peak exit speed (m/s)
        self._spill = spill_tilt(layout.fill)
        self.policy = {a: float(trajectory.policy[a]) for a in POLICY_AXES}
        self.vis: meshcat.Visualizer | None = open_visualizer()
        try:
            self._open_view(trajectory, task, hold, height)
        except BaseException:  # a half-open explorer must not leave its server running
            close_visualizer(self.vis)
            self.vis = None
            raise
        PourExplorer._open = self

    def _open_view(self, trajectory: PourTrajectory, task: Task, hold: int, height: int) -> None:
        """Draw the scene, pose the arm at the hold and build the controls."""
        import ipywidgets as w

        assert self.vis is not None
        self._scene = draw_scene(self.vis, trajectory, task)
        self.view = self.arm_view(trajectory.timed.q[hold])
        self._show(self.view)

        spans = {a: (min(task.ranges[a][0] - (BEYOND_RANGE_MM if a != "z" else 0.0), self.policy[a]),
                     max(task.ranges[a][1] + BEYOND_RANGE_MM, self.policy[a])) for a in POLICY_AXES}
        self.point = {a: slider(f"pour point {a} (mm)", self.policy[a], *spans[a], 1.0) for a in POLICY_AXES}
        self.joints = [slider(f"joint {j + 1} (deg)", float(np.degrees(self.view.q[j])),
                              float(np.degrees(low)), float(np.degrees(high)), 0.5)
                       for j, (low, high) in enumerate(JOINT_LIMITS)]
        self.status = w.HTML()
        self.viewer = w.HTML(f'<iframe src="{self.vis.url()}" style="width: 100%; height: {height}px; '
                             'border: none"></iframe>')
        self._syncing = False
        for control in self.point.values():
            control.observe(self._on_point, names="value")
        for control in self.joints:
            control.observe(self._on_joint, names="value")
        self.widget = w.VBox([self.viewer, w.HBox(list(self.point.values()), layout=w.Layout(flex_flow="row wrap")),
                              w.HBox(self.joints, layout=w.Layout(flex_flow="row wrap")), self.status])
        self.status.value = self.move_point(self.policy)

    # --- what a move computes ---------------------------------------------------------

    def pour_pose(self, policy: dict[str, float]) -> np.ndarray:
        """The flange pose (shoulder frame) that holds the glass level with its
        lip at ``policy`` (mm, policy frame): the pour's own hold pose, moved."""
        layout = self.trajectory.layout
        centre = layout.centre_for_lip(layout.lip_target(policy), layout.hold_tilt)
        hold = Waypoints(["pour"], centre[None], np.array([layout.hold_tilt]), np.zeros(1),
                         np.array([self._closure]))
        return flange_targets(layout, hold)[0]

    def solve(self, policy: dict[str, float]) -> tuple[np.ndarray, bool, float, float]:
        """IK for the pour point ``policy``: joint angles, whether they reach the pose within
        1 mm and 1 degree inside the limits, and the position (m) and rotation (rad) error."""
        target = self.pour_pose(policy)
        q, ok = inverse_kinematics(target, self.view.q, restarts=RESTARTS, rounds=1)
        position, rotation = pose_errors(q, target)
        return q, bool(ok), float(position), float(rotation)

    def arm_view(self, q: np.ndarray) -> ArmView:
        """The scene for posture ``q``: links, lip, tilt and the stream (see the module)."""
        layout = self.trajectory.layout
        link_world = link_poses(q, self._closure)
        glass = link_world[GLASS_LINK]
        lip = layout.lip_of(glass)
        axis = glass[:3, 2]
        tilt = float(tilt_of(axis))
        if tilt < self._spill:
            return ArmView(np.array(q, dtype=float), link_world, lip, tilt, None, False)
        velocity = self._speed * exit_direction(axis)
        landing = rim_crossings(lip[None], velocity[None], layout.rim_height)[0]
        inside = bool(inside_opening(landing, layout.target))
        floor = layout.rim_height if inside else layout.table_height
        return ArmView(np.array(q, dtype=float), link_world, lip, tilt, stream_points(lip, velocity, floor, DROPS),
                       inside)

    def landed_share(self, policy: dict[str, float]) -> float:
        """The planned pour, moved to ``policy``: the share of its water landing inside."""
        offset = np.array([policy[a] - self.trajectory.policy[a] for a in POLICY_AXES])
        return float(shifted_shares(self.trajectory, offset[None])[0])

    # --- what it says ---------------------------------------------------------------

    @staticmethod
    def _point_text(policy: dict[str, float]) -> str:
        return "({:.0f}, {:.0f}, {:.0f}) mm".format(*(policy[a] for a in POLICY_AXES))

    def describe_point(self, policy: dict[str, float], reached: bool, position: float = 0.0,
                       rotation: float = 0.0) -> str:
        """One line on a moved pour point: reached (and the pour's verdict) or out of reach."""
        where = self._point_text(policy)
        if not reached:
            return (f"pour point {where} is out of reach: the best in-limit IK solution misses the pour pose by "
                    f"{position * 1000:.0f} mm and {math.degrees(rotation):.0f} deg; the arm stays where it was")
        share = self.landed_share(policy)
        verdict = "pours into the glass" if share >= LANDS_IN else "misses the glass"
        return (f"pour point {where}: IK reaches the pour pose within {position * 1000:.2f} mm and "
                f"{math.degrees(rotation):.2f} deg; the pour moved there lands {share:.0%} of its water inside "
                f"({verdict})")

    def describe_arm(self, view: ArmView) -> str:
        """One line on a teleoperated posture: where the lip is, the tilt, the stream."""
        lip = (view.lip - self.trajectory.layout.policy_origin()) * 1000
        text = (f"lip at ({lip[0]:.0f}, {lip[1]:.0f}, {lip[2]:.0f}) mm in the policy frame, the glass tilted "
                f"{math.degrees(view.tilt):.0f} deg: ")
        if view.stream is None:
            return text + f"no water leaves (it spills from {math.degrees(self._spill):.0f} deg)"
        return text + ("the stream lands inside the target's opening" if view.lands_inside
                       else "the stream misses the target's opening")

    # --- the moves --------------------------------------------------------------------

    def _show(self, view: ArmView) -> None:
        if self.vis is None:
            raise RuntimeError("this explorer is closed: open a new one")
        pose_arm(self._scene, view.link_world)
        self._scene["source"].set_transform(view.link_world[GLASS_LINK])
        show_stream(self._scene, view.stream)

    def move_point(self, policy: dict[str, float]) -> str:
        """Solve the pour point ``policy``, pose the arm there (if reachable) and return the
        status line."""
        q, reached, position, rotation = self.solve(policy)
        if reached:
            self.view = self.arm_view(q)
            self._show(self.view)
            self._set_controls(joints=np.degrees(q))
        return self.describe_point(policy, reached, position, rotation)

    def move_joints(self, degrees: np.ndarray) -> str:
        """Pose the arm at the joint angles ``degrees`` and return the status line."""
        self.view = self.arm_view(np.radians(degrees))
        self._show(self.view)
        lip = (self.view.lip - self.trajectory.layout.policy_origin()) * 1000
        self._set_controls(point=lip)
        return self.describe_arm(self.view)

    def _set_controls(self, joints: np.ndarray | None = None, point: np.ndarray | None = None) -> None:
        """Show a move's result on the other controls without moving the arm again."""
        self._syncing = True
        try:
            for control, value in zip(self.joints, joints if joints is not None else ()):
                control.value = float(value)
            for axis, value in zip(POLICY_AXES, point if point is not None else ()):
                control = self.point[axis]
                control.value = float(np.clip(value, control.min, control.max))
        finally:
            self._syncing = False

    def _on_point(self, _change: dict) -> None:
        if not self._syncing:
            self.status.value = self.move_point({a: self.point[a].value for a in POLICY_AXES})

    def _on_joint(self, _change: dict) -> None:
        if not self._syncing:
            self.status.value = self.move_joints(np.array([c.value for c in self.joints]))

    # --- display and close --------------------------------------------------------------

    def still_figure(self) -> Figure:
        """The arm as it is now, seen from the side (x, z) and from above (x, y), with the
        lip, the stream and the target glass's opening: what a notebook opened without a
        kernel shows in the live viewer's place."""
        from matplotlib.figure import Figure

        layout, view = self.trajectory.layout, self.view
        chain = [link for link in drawn_links() if not link.startswith("bhand_finger")] + [GLASS_LINK]
        joints = np.array([view.link_world[link][:3, 3] for link in chain] + [view.lip]) * 1000
        fingers = np.array([view.link_world[link][:3, 3] for link in drawn_links()
                            if link.startswith("bhand_finger")]) * 1000
        fig = Figure(figsize=(10.0, 3.6), layout="constrained")
        side, top = fig.subplots(1, 2)
        for ax, (i, j), name in ((side, (0, 2), "z"), (top, (0, 1), "y")):
            ax.plot(joints[:, i], joints[:, j], "o-", color="0.35", label="arm to glass (link origins)")
            ax.plot(fingers[:, i], fingers[:, j], ".", color="0.55", label="fingers")
            ax.plot(*joints[-1, [i, j]], "s", color="tab:orange", label="lip")
            if view.stream is not None:
                ax.plot(view.stream[:, i] * 1000, view.stream[:, j] * 1000, ".", color="tab:blue", label="stream")
            ax.set_xlabel("x (mm, world)")
            ax.set_ylabel(f"{name} (mm, world)")
            ax.set_aspect("equal", adjustable="datalim")
        target = np.asarray(layout.target) * 1000
        side.plot(target[0] + np.array([-1.0, 1.0]) * INNER_RADIUS * 1000, [layout.rim_height * 1000] * 2,
                  color="tab:green", lw=3, label="target's opening")
        side.axhline(layout.table_height * 1000, color="0.6", lw=1, label="table")
        angle = np.linspace(0.0, 2 * np.pi, 60)
        top.plot(target[0] + INNER_RADIUS * 1000 * np.cos(angle), target[1] + INNER_RADIUS * 1000 * np.sin(angle),
                 color="tab:green", lw=2)
        side.set_title("from the side")
        top.set_title("from above")
        top.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize="small",
                   handles=side.get_legend_handles_labels()[0])
        fig.suptitle("3-D pour explorer: the arm at the pour point; the live 3-D view needs a running kernel")
        return fig

    def static_html(self, picture: str) -> str:
        """The explorer as the static book shows it: the controls disabled at their values,
        the caption that it needs a kernel, the picture (base64 PNG) and the status line."""
        rows = [fixed_control(c.description, c.value) for c in (*self.point.values(), *self.joints)]
        return static_markup(rows, NEEDS_KERNEL, "3-D pour explorer", picture, after=f"<p>{self.status.value}</p>")

    def _repr_mimebundle_(self, include=None, exclude=None):
        """The controls and the viewer; where widgets do not render (a committed notebook,
        a code host), the arm drawn from the side and above and the status line."""
        data = dict(self.widget._repr_mimebundle_(include=include, exclude=exclude) or {})
        data["image/png"] = base64.b64encode(png(self.still_figure())).decode()
        data["text/html"] = self.static_html(data["image/png"])
        data["text/plain"] = f"3-D pour explorer (needs a running kernel): {self.status.value}"
        return data, {METADATA_KEY: {"explorer": "3-D pour explorer"}}

    def close(self) -> None:
        """Stop the viewer's server; the controls stay, disabled, beside a note (idempotent)."""
        if self.vis is None:
            return
        close_visualizer(self.vis)
        self.vis = None
        self.viewer.value = CLOSED_NOTE
        for control in (*self.point.values(), *self.joints):
            control.disabled = True
        if PourExplorer._open is self:
            PourExplorer._open = None
