"""The arm as data: the shipped URDF, Barrett's DH table, the joint limits, the drawable
shapes and the grasp, read with the standard library only (no torch), so that the
limits and geometry cost nothing to import and the drawing uses the very file that
pytorch-kinematics solves.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np
from numpy.typing import ArrayLike

URDF_RESOURCE = "wam7.urdf"
ARM_JOINTS = tuple(f"wam_j{i}" for i in range(1, 8))
SHOULDER_LINK = "wam_shoulder"  # DH frame 0
FLANGE_LINK = "wam_flange"  # DH frame 7
GLASS_LINK = "glass"
FINGER_JOINTS = tuple(f"bhand_finger{f}_j{k}" for f in (1, 2, 3) for k in (2, 3))

# Barrett WAM standard DH table (User Manual D1001, Table 5): rows (a m, alpha rad, d m);
# T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), theta_i the joint angle, no offsets.
DH_TABLE = np.array(
    [
        [0.0, -math.pi / 2, 0.0],
        [0.0, math.pi / 2, 0.0],
        [0.045, -math.pi / 2, 0.55],
        [-0.045, math.pi / 2, 0.0],
        [0.0, -math.pi / 2, 0.30],
        [0.0, math.pi / 2, 0.0],
        [0.0, 0.0, 0.06],
    ]
)

# The glass both the arm and the table hold (metres): a plain tumbler.
GLASS_RADIUS = 0.04
GLASS_HEIGHT = 0.20
GLASS_WALL = 0.003
# BarrettHand coupling: the distal joint follows the proximal one at 48/140 of its travel.
DISTAL_PER_PROXIMAL = 48.0 / 140.0
FINGER_HALF_THICKNESS = 0.0075


def dh_forward_kinematics(q: ArrayLike) -> np.ndarray:
    """The flange pose (4, 4) in DH frame 0 straight from ``DH_TABLE``, for one
    configuration ``q`` (7,): the product of T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)."""
    pose = np.eye(4)
    for (a, alpha, d), theta in zip(DH_TABLE, np.asarray(q, dtype=float)):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        pose = pose @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                                [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]])
    return pose


def urdf_text() -> str:
    """The shipped URDF (package data ``apbi_lite/data/wam7.urdf``)."""
    return resources.files("apbi_lite.data").joinpath(URDF_RESOURCE).read_text()


@lru_cache(maxsize=1)
def _root() -> ET.Element:
    return ET.fromstring(urdf_text())


def _child(element: ET.Element, tag: str) -> ET.Element:
    """The first ``tag`` child of a URDF element; the shipped file always has it."""
    found = element.find(tag)
    if found is None:
        raise ValueError(f"{URDF_RESOURCE}: <{element.tag} name={element.get('name')!r}> has no <{tag}>")
    return found


def _attribute(element: ET.Element, name: str) -> str:
    """A URDF element's attribute; the shipped file always has it."""
    value = element.get(name)
    if value is None:
        raise ValueError(f"{URDF_RESOURCE}: <{element.tag}> has no {name!r} attribute")
    return value


def _floats(text: str | None, default: tuple[float, ...]) -> np.ndarray:
    return np.array([float(v) for v in text.split()]) if text else np.array(default, dtype=float)


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (f(a) for a in (roll, pitch, yaw) for f in (math.cos, math.sin))
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _origin(element: ET.Element) -> np.ndarray:
    origin = element.find("origin")
    xyz = _floats(origin.get("xyz") if origin is not None else None, (0, 0, 0))
    rpy = _floats(origin.get("rpy") if origin is not None else None, (0, 0, 0))
    pose = np.eye(4)
    pose[:3, :3] = rpy_matrix(*rpy)
    pose[:3, 3] = xyz
    return pose


def _joint_limits(names: tuple[str, ...]) -> np.ndarray:
    joints = {j.get("name"): j for j in _root().iter("joint")}
    return np.array([[float(_attribute(_child(joints[n], "limit"), k)) for k in ("lower", "upper")] for n in names])


def _proximal_limit() -> float:
    return float(_joint_limits(("bhand_finger1_j2",))[0, 1])


JOINT_LIMITS: np.ndarray = _joint_limits(ARM_JOINTS)
"""(7, 2) lower and upper limits of joints 1-7 in radians, read from the URDF."""
JOINT_LIMITS.setflags(write=False)


@dataclass(frozen=True)
class Shape:
    """One primitive <visual> or <collision> of a link: kind "box" (size = x, y, z extents), "cylinder"
    (size = radius, length along the local z) or "sphere" (size = radius), placed at
    ``origin`` (4x4) in the link frame, coloured ``rgba``."""

    link: str
    kind: str
    size: tuple[float, ...]
    origin: np.ndarray
    rgba: tuple[float, float, float, float]


def _geometry_size(link: ET.Element, geometry: ET.Element) -> tuple[float, ...]:
    if geometry.tag == "box":
        return tuple(float(v) for v in _floats(geometry.get("size"), ()))
    if geometry.tag == "cylinder":
        return (float(_attribute(geometry, "radius")), float(_attribute(geometry, "length")))
    if geometry.tag == "sphere":
        return (float(_attribute(geometry, "radius")),)
    raise ValueError(f"{URDF_RESOURCE}: link {link.get('name')} has unsupported geometry {geometry.tag}")


@lru_cache(maxsize=1)
def link_shapes() -> tuple[Shape, ...]:
    """Every <visual> of every link in the URDF (pytorch-kinematics keeps only the first)."""
    root = _root()
    colours = {_attribute(m, "name"): _attribute(_child(m, "color"), "rgba")
               for m in root.iter("material") if m.find("color") is not None}
    shapes = []
    for link in root.iter("link"):
        for visual in link.iter("visual"):
            geometry = next(iter(_child(visual, "geometry")))
            material = _child(visual, "material")
            colour = material.find("color")
            rgba = _attribute(colour, "rgba") if colour is not None else colours[_attribute(material, "name")]
            r, g, b, alpha = _floats(rgba, ())
            shapes.append(Shape(_attribute(link, "name"), geometry.tag, _geometry_size(link, geometry),
                                _origin(visual), (r, g, b, alpha)))
    return tuple(shapes)


@lru_cache(maxsize=1)
def collision_shapes() -> tuple[Shape, ...]:
    """Every <collision> of every link in the URDF: the visuals' primitives 3 mm larger all
    round, and the grasped glass (``rgba`` is unused, all zero)."""
    return tuple(Shape(_attribute(link, "name"), geometry.tag, _geometry_size(link, geometry), _origin(collision),
                       (0.0, 0.0, 0.0, 0.0))
                 for link in _root().iter("link") for collision in link.iter("collision")
                 for geometry in [next(iter(_child(collision, "geometry")))])


def fixed_offset(child_link: str) -> np.ndarray:
    """The 4x4 origin of the joint whose child is ``child_link`` (in its parent's frame)."""
    joint = next(j for j in _root().iter("joint") if _attribute(_child(j, "child"), "link") == child_link)
    return _origin(joint)


def _finger_centreline(closure: float) -> np.ndarray:
    """Points along finger 1's centre line in the plane across the glass axis, as
    (offset across the palm, height above the palm) in metres, at a closure of 0..1."""
    knuckle = fixed_offset("bhand_finger1_proximal")[1:3, 3]
    proximal_length = fixed_offset("bhand_finger1_distal")[2, 3]
    distal_length = 2 * next(s.origin[2, 3] for s in link_shapes() if s.link == "bhand_finger1_distal")
    proximal = closure * _proximal_limit()
    distal = proximal * (1 + DISTAL_PER_PROXIMAL)
    joint = knuckle + proximal_length * np.array([-math.sin(proximal), math.cos(proximal)])
    tip = joint + distal_length * np.array([-math.sin(distal), math.cos(distal)])
    s = np.linspace(0.0, 1.0, 25)[:, None]
    return np.vstack([knuckle + s * (joint - knuckle), joint + s * (tip - joint)])


@lru_cache(maxsize=1)
def grasp_closure() -> float:
    """The finger closure (0 open .. 1 fully closed) at which the fingers touch the glass.

    The glass axis crosses the hand's y-z plane at the grasp point; the closure grows until
    a finger's centre line comes within the glass radius plus half the finger thickness.
    """
    centre = fixed_offset(GLASS_LINK)[2, 3] - fixed_offset("bhand_palm")[2, 3]
    contact = GLASS_RADIUS + FINGER_HALF_THICKNESS

    def clearance(closure: float) -> float:
        points = _finger_centreline(closure)
        return float(np.min(np.hypot(points[:, 0], points[:, 1] - centre)) - contact)

    low, high = 0.0, 1.0
    if clearance(low) <= 0:
        raise ValueError(f"{URDF_RESOURCE}: the open fingers already cut into the glass")
    for _ in range(40):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if clearance(mid) > 0 else (low, mid)
    return low


def finger_angles(closure: ArrayLike) -> dict[str, np.ndarray]:
    """Proximal and distal angles (rad) of all three fingers at closures of 0..1."""
    proximal = np.asarray(closure, dtype=float) * _proximal_limit()
    return {name: proximal * (1.0 if name.endswith("j2") else DISTAL_PER_PROXIMAL) for name in FINGER_JOINTS}
