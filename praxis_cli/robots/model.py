"""The robot description as plain immutable data: the one source both the URDF and the MJCF come from.

A :class:`RobotModel` is a tree of :class:`Link` s joined by :class:`Joint` s, plus extra named
:class:`Frame` s (camera optical frame, end effectors, fingertips, touch sites) rigidly attached to links.
Collision and visual geometry are primitives (:class:`Capsule`, :class:`Box`, :class:`Sphere`) placed in
their link's frame. Lengths are in [m], angles in [rad], masses in [kg], inertias in [kg m^2].
"""

from __future__ import annotations

import enum
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Inertial:
    """Mass properties of a link, about its centre of mass, in the link frame.

    Attributes:
        mass: Mass in [kg].
        com: Centre of mass in the link frame [m].
        inertia: (ixx, iyy, izz, ixy, ixz, iyz) about the centre of mass, link-frame axes [kg m^2].
    """

    mass: float
    com: Vec3
    inertia: tuple[float, float, float, float, float, float]


@dataclass(frozen=True)
class Capsule:
    """A capsule: the points within ``radius`` of the segment ``a``-``b`` (link frame, [m])."""

    a: Vec3
    b: Vec3
    radius: float


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in the link frame: ``center`` and full ``size`` (x, y, z) in [m]."""

    center: Vec3
    size: Vec3


@dataclass(frozen=True)
class Sphere:
    """A sphere: ``center`` in the link frame and ``radius``, both in [m]."""

    center: Vec3
    radius: float


Primitive = Capsule | Box | Sphere


@dataclass(frozen=True)
class Link:
    """A rigid body with optional mass properties and collision primitives (also drawn as visuals)."""

    name: str
    inertial: Inertial | None = None
    collision: tuple[Primitive, ...] = ()


class JointType(enum.Enum):
    """Kinds of joint the description uses."""

    REVOLUTE = "revolute"
    FIXED = "fixed"


@dataclass(frozen=True)
class Limits:
    """Joint limits: position [rad], velocity [rad/s], effort [N m]."""

    lower: float
    upper: float
    velocity: float
    effort: float


@dataclass(frozen=True)
class Mimic:
    """``q_joint = multiplier * q_source + offset`` [rad]."""

    joint: str
    multiplier: float
    offset: float = 0.0


@dataclass(frozen=True)
class Joint:
    """A joint from ``parent`` to ``child``; ``xyz``/``rpy`` place the child frame at zero (URDF origin)."""

    name: str
    parent: str
    child: str
    xyz: Vec3
    rpy: Vec3 = (0.0, 0.0, 0.0)
    type: JointType = JointType.REVOLUTE
    axis: Vec3 = (0.0, 0.0, 1.0)
    limits: Limits | None = None
    mimic: Mimic | None = None


@dataclass(frozen=True)
class Frame:
    """A named frame rigidly attached to ``parent`` (a link) at ``xyz`` [m], ``rpy`` [rad].

    ``site`` marks frames that are also MuJoCo sites with a small sphere (touch sites), drawn in MJCF.
    """

    name: str
    parent: str
    xyz: Vec3
    rpy: Vec3 = (0.0, 0.0, 0.0)
    site_radius: float = 0.0


@dataclass(frozen=True)
class RobotModel:
    """A kinematic tree rooted at ``root`` (the first link), with its extra frames.

    Attributes:
        name: Model name written into URDF and MJCF.
        links: All links, parents before children.
        joints: All joints, in the order generators emit them.
        frames: Extra frames (emitted as massless links in URDF, sites in MJCF).
        root_height: Nominal height of the root above the floor [m] (MJCF spawn height).
    """

    name: str
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    frames: tuple[Frame, ...] = ()
    root_height: float = 0.0
    _by_name: dict[str, Joint] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_by_name", {j.name: j for j in self.joints})

    @property
    def root(self) -> str:
        """Name of the root link."""
        return self.links[0].name

    @property
    def movable_joints(self) -> tuple[Joint, ...]:
        """Revolute joints, in declaration order."""
        return tuple(j for j in self.joints if j.type is JointType.REVOLUTE)

    def joint(self, name: str) -> Joint:
        """The joint called ``name`` (KeyError if absent)."""
        return self._by_name[name]

    def children_of(self, link: str) -> Iterator[Joint]:
        """Joints whose parent is ``link``, in declaration order."""
        return (j for j in self.joints if j.parent == link)

    def frames_on(self, link: str) -> Iterator[Frame]:
        """Extra frames attached to ``link``."""
        return (f for f in self.frames if f.parent == link)


def rpy_matrix(rpy: Vec3) -> np.ndarray:
    """Rotation matrix (3, 3) of URDF roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def origin_matrix(xyz: Vec3, rpy: Vec3) -> np.ndarray:
    """Homogeneous transform (4, 4) of a URDF origin."""
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(rpy)
    T[:3, 3] = xyz
    return T


def axis_angle_matrix(axis: Vec3, angle: float) -> np.ndarray:
    """Rotation matrix (3, 3) of ``angle`` [rad] about the unit ``axis`` (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def matrix_rpy(R: np.ndarray) -> Vec3:
    """URDF roll-pitch-yaw [rad] of a rotation matrix (3, 3); inverse of :func:`rpy_matrix`."""
    pitch = float(np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0])))
    if abs(abs(pitch) - np.pi / 2) < 1e-9:  # gimbal lock: put everything in yaw
        return (0.0, pitch, float(np.arctan2(-R[0, 1], R[1, 1])))
    return (float(np.arctan2(R[2, 1], R[2, 2])), pitch, float(np.arctan2(R[1, 0], R[0, 0])))


def z_to_direction(direction: np.ndarray) -> np.ndarray:
    """A rotation matrix (3, 3) whose z column is the unit vector along ``direction`` (3,)."""
    z = direction / np.linalg.norm(direction)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])
