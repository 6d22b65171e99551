"""Clearance along the pour, through FCL (python-fcl): the distance from every <collision>
shape of the arm and hand (``apbi_lite/data/wam7.urdf``) to the table and to the target
glass, and from the held glass to the target glass (always) and to the table (while it
is lifted), at every sample of the timed trajectory.

The hand is allowed to touch the glass it holds, and the held glass to stand on the table
at the start and end; nothing else. FCL is imported on first use.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from apbi_lite.robot.model import GLASS_HEIGHT, GLASS_LINK, GLASS_RADIUS, Shape, collision_shapes

TABLE_THICKNESS = 0.04


@dataclass(frozen=True)
class Obstacle:
    """A fixed collision object of the scene: ``kind`` box (size x, y, z) or cylinder
    (radius, length along z), centred at ``centre`` (world, m), axis-aligned."""

    name: str
    kind: str
    size: tuple[float, ...]
    centre: tuple[float, float, float]


def scene_obstacles(table_x: tuple[float, float], table_y: tuple[float, float], table_top: float,
                    target: tuple[float, float]) -> tuple[Obstacle, Obstacle]:
    """The table (its top at ``table_top``) and the target glass standing on it at ``target``."""
    table = Obstacle("table", "box", (table_x[1] - table_x[0], table_y[1] - table_y[0], TABLE_THICKNESS),
                     (sum(table_x) / 2, sum(table_y) / 2, table_top - TABLE_THICKNESS / 2))
    glass = Obstacle("target glass", "cylinder", (GLASS_RADIUS, GLASS_HEIGHT),
                     (target[0], target[1], table_top + GLASS_HEIGHT / 2))
    return table, glass


def _fcl_geometry(kind: str, size: tuple[float, ...]):
    import fcl

    if kind == "box":
        return fcl.Box(*size)
    if kind == "cylinder":
        return fcl.Cylinder(size[0], size[1])
    return fcl.Sphere(size[0])


@dataclass(frozen=True)
class Clearance:
    """Per sample: the smallest distance (m; negative: penetration depth) between a robot
    part and an obstacle, and which pair it is."""

    distance: np.ndarray
    part: list[str]
    obstacle: list[str]

    @property
    def worst(self) -> int:
        return int(np.argmin(self.distance))

    @property
    def min_mm(self) -> float:
        return float(self.distance.min() * 1000)


def robot_parts(link_world: dict[str, np.ndarray]) -> list[tuple[Shape, np.ndarray]]:
    """Every <collision> shape of the links given, with its world poses (n, 4, 4), from the
    links' world poses (the held glass alone: ``{GLASS_LINK: poses}``)."""
    return [(shape, link_world[shape.link] @ shape.origin) for shape in collision_shapes() if shape.link in link_world]


def clearance(link_world: dict[str, np.ndarray], held: np.ndarray, lifted: np.ndarray,
              obstacles: tuple[Obstacle, ...]) -> Clearance:
    """The clearance at each of n samples, given every link's world pose (n, 4, 4), whether
    the hand holds the glass (n,) and whether the held glass is off the table (n,)."""
    import fcl

    request = fcl.DistanceRequest(enable_signed_distance=True)
    fixed = [(o, fcl.CollisionObject(_fcl_geometry(o.kind, o.size), fcl.Transform(np.eye(3), np.array(o.centre))))
             for o in obstacles]
    parts = [(shape, poses, fcl.CollisionObject(_fcl_geometry(shape.kind, shape.size)))
             for shape, poses in robot_parts(link_world)]
    n = len(held)
    best = np.full(n, np.inf)
    part_names, obstacle_names = [""] * n, [""] * n
    for i in range(n):
        for shape, poses, body in parts:
            is_glass = shape.link == GLASS_LINK
            if is_glass and not held[i]:
                continue
            body.setTransform(fcl.Transform(poses[i, :3, :3], poses[i, :3, 3]))
            for obstacle, fixed_body in fixed:
                if is_glass and obstacle.name == "table" and not lifted[i]:
                    continue
                distance = fcl.distance(body, fixed_body, request, fcl.DistanceResult())
                if distance < best[i]:
                    best[i] = distance
                    part_names[i] = "held glass" if is_glass else shape.link
                    obstacle_names[i] = obstacle.name
    return Clearance(best, part_names, obstacle_names)
