"""A physics engine's second opinion on the pour: MuJoCo (CPU) pours a few hundred small
spheres from the source glass, moved along the planned glass poses, and counts how many
end in the target glass.

The spheres are a frictionless granular flow, not a liquid (no cohesion, no surface
tension): they test the geometry of the pour (where the lip is, how the tilt throws the
water) independently of the weir model in :mod:`apbi_lite.robot.water`. The numerical
settings are fixed, because the count depends on them (measured on this project's
machine: a 2 ms step or 20 PGS iterations let spheres spray through the walls, softer
contacts let them sink in, free spheres spin up spuriously):

- ``TIMESTEP`` 1 ms, the CG solver with 100 iterations;
- each sphere moves on three slide joints (no rotation) with one-dimensional,
  frictionless contacts (condim 1), contact softness solref (0.004, 1);
- the glasses are rings of ``WALL_SEGMENTS`` thin boxes on a bottom plate; the source
  glass is a mocap body set to the planned glass pose every step.

The run starts with the spheres settled (``SETTLE_TIME``) in the glass as it stands just
before the tilt toward the pour (tilted just short of the spill), follows the tilt and
the hold, and goes on until every sphere is slower than ``SETTLED_SPEED`` or lies on the
table outside the target (at most ``MAX_SETTLE`` s more); spheres still in the source
glass count as not poured in (``in_source``).

The glass tilts to level (90 degrees, ``Layout.hold_tilt_deg``), where the water model
has emptied it, and while held turns on slowly by ``Layout.drain_tilt_deg`` (2 degrees
over 2 s): held level, a row of spheres stays lying along the glass's wall (measured
with MuJoCo 4.2.0, the lock's, and 4.1.0 alike on the 300-sample pour, held for 2 s:
level, 133 of 150 spheres end in the target and 15 stay in the source glass; turning on
by 2 degrees, 149 and 0).
mujoco is imported on first use.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from apbi_lite.robot.collision import TABLE_THICKNESS
from apbi_lite.robot.model import GLASS_HEIGHT, GLASS_LINK
from apbi_lite.robot.trajectory import PourTrajectory
from apbi_lite.robot.water import INNER_RADIUS, inside_opening

TIMESTEP = 0.001  # s
ITERATIONS = 100
SOLREF = (0.004, 1.0)
PARTICLES = 150
PARTICLE_RADIUS = 0.006  # m
WALL_SEGMENTS = 20
WALL_THICKNESS = 0.006  # m
SETTLE_TIME = 0.3  # s: the spheres settle in the glass before the pour starts
SETTLED_SPEED = 0.05  # m/s
MAX_SETTLE = 1.5  # s after the glass stops


@dataclass(frozen=True)
class PhysicsPour:
    """What MuJoCo makes of a pour: how many of ``particles`` spheres end in the target
    glass, over how many simulated seconds, at what wall-clock cost."""

    particles: int
    in_target: int
    in_source: int  # still in the source glass at the end: never poured
    simulated_s: float
    wall_s: float
    positions: np.ndarray  # (particles, 3) where the spheres end (world, m)

    @property
    def share(self) -> float:
        return self.in_target / self.particles

    @property
    def poured_share(self) -> float:
        """The share of the spheres that left the source glass that end in the target: the
        counterpart of the ballistic verdict's share of the poured volume."""
        poured = self.particles - self.in_source
        return self.in_target / poured if poured else 0.0

    def to_dict(self) -> dict:
        return {"particles": self.particles, "in_target": self.in_target, "share": self.share,
                "in_source": self.in_source, "poured_share": self.poured_share,
                "simulated_s": self.simulated_s, "wall_s": self.wall_s}


def _ring(name: str, radius: float, height: float, z_bottom: float, contype: int) -> str:
    """MJCF geoms of an open glass: ``WALL_SEGMENTS`` boxes round the inner ``radius`` and
    a bottom plate, in the body's frame with the glass axis along z."""
    half = math.pi * (radius + WALL_THICKNESS) / WALL_SEGMENTS * 1.15
    geoms = []
    for i in range(WALL_SEGMENTS):
        angle = 2 * math.pi * i / WALL_SEGMENTS
        c, s = math.cos(angle), math.sin(angle)
        r = radius + WALL_THICKNESS / 2
        geoms.append(f'<geom name="{name}_wall{i}" type="box" size="{WALL_THICKNESS / 2} {half} {height / 2}" '
                     f'pos="{r * c} {r * s} {z_bottom + height / 2}" euler="0 0 {angle}" '
                     f'contype="{contype}" conaffinity="0"/>')
    geoms.append(f'<geom name="{name}_bottom" type="cylinder" size="{radius + WALL_THICKNESS} '
                 f'{WALL_THICKNESS / 2}" pos="0 0 {z_bottom - WALL_THICKNESS / 2}" contype="{contype}" '
                 f'conaffinity="0"/>')
    return "\n".join(geoms)


def pour_model(trajectory: PourTrajectory, particles: int) -> str:
    """The MJCF scene: table, target glass, source glass (mocap) and ``particles`` spheres."""
    layout = trajectory.layout
    table = layout.table_height
    spheres = "\n".join(
        f'<body name="p{i}"><joint type="slide" axis="1 0 0"/><joint type="slide" axis="0 1 0"/>'
        f'<joint type="slide" axis="0 0 1"/><geom type="sphere" size="{PARTICLE_RADIUS}" mass="0.0005" '
        f'contype="1" conaffinity="3"/></body>'
        for i in range(particles))
    return f"""<mujoco model="pour">
  <option timestep="{TIMESTEP}" solver="CG" iterations="{ITERATIONS}" gravity="0 0 -9.81"/>
  <default><geom condim="1" solref="{SOLREF[0]} {SOLREF[1]}"/></default>
  <worldbody>
    <geom name="table" type="box" size="{(layout.table_x[1] - layout.table_x[0]) / 2} \
{(layout.table_y[1] - layout.table_y[0]) / 2} {TABLE_THICKNESS / 2}" pos="{sum(layout.table_x) / 2} \
{sum(layout.table_y) / 2} {table - TABLE_THICKNESS / 2}" contype="2" conaffinity="0"/>
    <body name="target" pos="{layout.target[0]} {layout.target[1]} {table}">
      {_ring("target", INNER_RADIUS, GLASS_HEIGHT, WALL_THICKNESS, 2)}
    </body>
    <body name="source" mocap="true">
      {_ring("source", INNER_RADIUS, GLASS_HEIGHT, -GLASS_HEIGHT / 2 + WALL_THICKNESS, 2)}
    </body>
    {spheres}
  </worldbody>
</mujoco>"""


def _start_positions(glass: np.ndarray, particles: int, rng: np.random.Generator) -> np.ndarray:
    """World sphere centres in the source glass at pose ``glass`` (4, 4): the lowest
    ``particles`` points of a lattice filling its inside (they rest against the low side
    of the tilted glass, as the water does), jittered by a fiftieth of a radius."""
    spacing = 2.1 * PARTICLE_RADIUS
    inner = INNER_RADIUS - PARTICLE_RADIUS - 0.001
    count = int(2 * inner / spacing) + 1
    grid = (np.arange(count) - (count - 1) / 2) * spacing  # centred on the axis
    heights = np.arange(-GLASS_HEIGHT / 2 + WALL_THICKNESS + PARTICLE_RADIUS + 0.001, GLASS_HEIGHT / 2, spacing)
    lattice = np.array([(x, y, z) for x in grid for y in grid for z in heights if math.hypot(x, y) <= inner])
    world = lattice @ glass[:3, :3].T + glass[:3, 3]
    # heights without the glass's micro-radian roll about its axis (the IK's), so that
    # points differing only across the tilt axis (the lattice's x) tie exactly; ties fill
    # from the middle out, so that on the centred lattice the top layer is symmetric about
    # the plane the glass tilts in (but for one sphere, when an odd number is left)
    height = lattice[:, 1:] @ glass[2, 1:3]
    lowest = world[np.lexsort((np.abs(lattice[:, 0]), height))[:particles]]
    return lowest + rng.uniform(-0.02, 0.02, lowest.shape) * PARTICLE_RADIUS


def simulate_pour(trajectory: PourTrajectory, particles: int = PARTICLES, seed: int = 0) -> PhysicsPour:
    """Run the pour in MuJoCo with ``particles`` spheres (starting lattice jittered with
    ``seed``) and count those that end inside the target glass."""
    import mujoco
    from scipy.spatial.transform import Rotation

    started = time.perf_counter()
    model = mujoco.MjModel.from_xml_string(pour_model(trajectory, particles))
    data = mujoco.MjData(model)
    timed, layout = trajectory.timed, trajectory.layout
    phases = timed.phases
    first = phases.index("tilt")
    last = len(phases) - 1 - phases[::-1].index("pour")
    glass = trajectory.link_world[GLASS_LINK][first:last + 1]
    times = timed.times[first:last + 1] - timed.times[first]
    quats = Rotation.from_matrix(glass[:, :3, :3]).as_quat(scalar_first=True)

    data.qpos[:] = _start_positions(glass[0], particles, np.random.default_rng(seed)).reshape(-1)
    data.mocap_pos[0] = glass[0, :3, 3]
    data.mocap_quat[0] = quats[0]
    for _ in range(int(round(SETTLE_TIME / TIMESTEP))):
        mujoco.mj_step(model, data)
    simulated = SETTLE_TIME
    for t in np.arange(0.0, times[-1], TIMESTEP):
        i = min(int(np.searchsorted(times, t)), len(times) - 1)
        data.mocap_pos[0] = glass[i, :3, 3]
        data.mocap_quat[0] = quats[i]
        mujoco.mj_step(model, data)
    simulated += float(times[-1])
    for _ in range(int(MAX_SETTLE / TIMESTEP)):
        mujoco.mj_step(model, data)
        simulated += TIMESTEP
        speed = np.linalg.norm(data.qvel.reshape(-1, 3), axis=1)
        where = data.qpos.reshape(-1, 3)
        radial = np.hypot(where[:, 0] - layout.target[0], where[:, 1] - layout.target[1])
        # on the table outside the target (frictionless, they slide on) or off its edge: out for good
        out = (where[:, 2] < layout.table_height + 3 * PARTICLE_RADIUS) & (radial > INNER_RADIUS + WALL_THICKNESS)
        if np.all((speed < SETTLED_SPEED) | out):
            break
    positions = data.qpos.reshape(-1, 3)
    inside = inside_opening(positions, layout.target) & (positions[:, 2] > layout.table_height) & \
             (positions[:, 2] < layout.rim_height + PARTICLE_RADIUS)
    local = (positions - glass[-1, :3, 3]) @ glass[-1, :3, :3]  # in the source glass's frame at the end
    left = inside_opening(local, (0.0, 0.0)) & (np.abs(local[:, 2]) < GLASS_HEIGHT / 2)
    return PhysicsPour(particles, int(inside.sum()), int(left.sum()), simulated, time.perf_counter() - started,
                       positions.copy())
