"""BrainCo Revo2 hands: 11 joints (6 actuated), mimic couplings, limits, fingertip and touch frames.

Joint origins, axes, inertials and the tip/touch frames are from ``BrainCoTech/brainco-description``
``revo2_system/urdf/revo2_left.urdf`` and ``revo2_right.urdf`` (commit bf114a1); limit sets, mimic ratios
and the SDK motor order from /work/shared/docs/robot-facts.md 2.2. The mount on ``{side}_wrist_yaw_link``
is BrainCo's, as used by Unitree's ``g1_29dof_mode_15_brainco_hand.urdf`` (robot-facts.md 1.4).
Collision primitives are our own. In ``{side}_hand_base_link`` the fingers point along +z and close
toward +x (the palm side); the thumb sits at -y (left) / +y (right).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from praxis_cli.robots.model import (
    Box,
    Capsule,
    Frame,
    Inertial,
    Joint,
    JointType,
    Limits,
    Link,
    Mimic,
    Primitive,
    Sphere,
    Vec3,
)

REVO2_JOINT_NAMES: tuple[str, ...] = (
    "thumb_metacarpal",
    "thumb_proximal",
    "thumb_distal",
    "index_proximal",
    "index_distal",
    "middle_proximal",
    "middle_distal",
    "ring_proximal",
    "ring_distal",
    "pinky_proximal",
    "pinky_distal",
)
"""The 11 hand joints in skill-file order (CONVENTIONS.md); URDF names are ``{side}_{name}_joint``."""

REVO2_MOTOR_JOINTS: tuple[str, ...] = (
    "thumb_proximal",
    "thumb_metacarpal",
    "index_proximal",
    "middle_proximal",
    "ring_proximal",
    "pinky_proximal",
)
"""The 6 actuated joints in the SDK's ``set_finger_positions`` order (Thumb, ThumbAux, Index, ...)."""

REVO2_MIMIC: dict[str, tuple[str, float]] = {
    "thumb_distal": ("thumb_proximal", 1.0),
    "index_distal": ("index_proximal", 1.155),
    "middle_distal": ("middle_proximal", 1.155),
    "ring_distal": ("ring_proximal", 1.155),
    "pinky_distal": ("pinky_proximal", 1.155),
}
"""distal joint -> (source joint, multiplier); offsets are zero."""

FINGERS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "pinky")

HAND_MOUNT_XYZ: Vec3 = (0.0591, 0.0, 0.0)
"""``{side}_wrist_yaw_link`` -> ``{side}_hand_base_link`` translation [m] (BrainCo mount)."""
HAND_MOUNT_RPY = {"left": (-math.pi / 2, 0.0, -math.pi / 2), "right": (math.pi / 2, 0.0, math.pi / 2)}


class Revo2LimitSet(enum.Enum):
    """Which published Revo2 joint-limit set to use.

    ``DESCRIPTION`` (default): BrainCo's own ``brainco-description`` URDF, the hand maker's published model.
    It is the tighter set for every finger and thumb flexion joint (1.41/1.63/1.03 rad against
    1.4661/1.693/1.0472); only the thumb rotation (thumb_metacarpal) is wider, 1.57 against 1.5184 rad.
    ``RETARGET``: the set in BrainCo's ``Revo-Retargeting`` and Unitree's G1+BrainCo URDF.
    """

    DESCRIPTION = "description"
    RETARGET = "retarget"


# Upper limits [rad] per joint name (lower limits are all 0), robot-facts.md 2.2.
_UPPER = {
    Revo2LimitSet.DESCRIPTION: {
        "thumb_metacarpal": 1.57,
        "thumb_proximal": 1.03,
        "thumb_distal": 1.03,
        "proximal": 1.41,
        "distal": 1.63,
    },
    Revo2LimitSet.RETARGET: {
        "thumb_metacarpal": 1.5184,
        "thumb_proximal": 1.0472,
        "thumb_distal": 1.0472,
        "proximal": 1.4661,
        "distal": 1.693,
    },
}
# (effort [N m], velocity [rad/s]) from the brainco-description URDF.
_EFFORT_VEL = {
    "thumb_metacarpal": (0.5, 2.6175),
    "thumb_proximal": (1.1, 2.5303),
    "thumb_distal": (1.1, 2.5303),
}


@dataclass(frozen=True)
class _HandJointRow:
    name: str  # REVO2_JOINT_NAMES entry
    parent: str  # link suffix
    xyz: Vec3
    rpy: Vec3
    axis: Vec3


# Per side: joint rows (parent link suffixes without "{side}_"), from the brainco-description URDFs.
_ROWS = {
    "left": (
        _HandJointRow(
            "thumb_metacarpal", "hand_base_link", (0.0045, -0.019, 0.027825), (0, 0, 0.16787), (0, 0, 1)
        ),
        _HandJointRow(
            "thumb_proximal",
            "thumb_metacarpal_link",
            (0, -0.014227, 0),
            (-0.17488, 0.23736, -0.16787),
            (-1, 0, 0),
        ),
        _HandJointRow("thumb_distal", "thumb_proximal_link", (0, -0.052, 0), (0, 0, 0), (-1, 0, 0)),
        _HandJointRow(
            "index_proximal",
            "hand_base_link",
            (-0.0021349, -0.029578, 0.080876),
            (0.11819, 0.14743, 0.17422),
            (0, 1, 0),
        ),
        _HandJointRow("index_distal", "index_proximal_link", (0, 0, 0.032), (0, 0, 0), (0, 1, 0)),
        _HandJointRow(
            "middle_proximal",
            "hand_base_link",
            (-0.0045935, -0.010061, 0.084993),
            (0.039468, 0.1483, 0.057975),
            (0, 1, 0),
        ),
        _HandJointRow("middle_distal", "middle_proximal_link", (0, 0, 0.037), (0, 0.12654, 0), (0, 1, 0)),
        _HandJointRow(
            "ring_proximal",
            "hand_base_link",
            (-0.0046877, 0.010026, 0.083982),
            (-0.039462, 0.14721, -0.057932),
            (0, 1, 0),
        ),
        _HandJointRow("ring_distal", "ring_proximal_link", (0, 0, 0.035), (0, 0.12654, 0), (0, 1, 0)),
        _HandJointRow(
            "pinky_proximal",
            "hand_base_link",
            (-0.0023733, 0.029356, 0.078694),
            (-0.11815, 0.14491, -0.17392),
            (0, 1, 0),
        ),
        _HandJointRow("pinky_distal", "pinky_proximal_link", (0, 0, 0.029), (0, 0, 0), (0, 1, 0)),
    ),
    "right": (
        _HandJointRow(
            "thumb_metacarpal", "hand_base_link", (0.005619, 0.019867, 0.027825), (0, 0, -0.16787), (0, 0, -1)
        ),
        _HandJointRow(
            "thumb_proximal",
            "thumb_metacarpal_link",
            (0, 0.014227, 0),
            (0.17488, 0.23736, 0.16787),
            (1, 0, 0),
        ),
        _HandJointRow("thumb_distal", "thumb_proximal_link", (0, 0.052, 0), (0, 0, 0), (1, 0, 0)),
        _HandJointRow(
            "index_proximal",
            "hand_base_link",
            (-0.0021181, 0.029568, 0.080876),
            (-0.11819, 0.14743, -0.17422),
            (0, 1, 0),
        ),
        _HandJointRow("index_distal", "index_proximal_link", (0, 0, 0.032), (0, 0, 0), (0, 1, 0)),
        _HandJointRow(
            "middle_proximal",
            "hand_base_link",
            (-0.0045767, 0.010051, 0.084993),
            (-0.039468, 0.1483, -0.057975),
            (0, 1, 0),
        ),
        _HandJointRow("middle_distal", "middle_proximal_link", (0, 0, 0.037), (0, 0, 0), (0, 1, 0)),
        _HandJointRow(
            "ring_proximal",
            "hand_base_link",
            (-0.0046709, -0.010037, 0.083982),
            (0.039462, 0.14721, 0.057932),
            (0, 1, 0),
        ),
        _HandJointRow("ring_distal", "ring_proximal_link", (0, 0, 0.035), (0, 0, 0), (0, 1, 0)),
        _HandJointRow(
            "pinky_proximal",
            "hand_base_link",
            (-0.0023566, -0.029366, 0.078694),
            (0.11815, 0.14491, 0.17392),
            (0, 1, 0),
        ),
        _HandJointRow("pinky_distal", "pinky_proximal_link", (0, 0, 0.029), (0, 0, 0), (0, 1, 0)),
    ),
}

# Tip and touch frames on each distal link: finger -> ((tip xyz, tip rpy), (touch xyz, touch rpy)).
_TIPS = {
    "left": {
        "thumb": (
            ((0, -0.026529, -0.0017734), (0.06675, 0, 0)),
            ((0, -0.013836, 0.0076686), (0.17488, 0, 0)),
        ),
        "index": (((0.011097, 0, 0.035739), (0, 0.48723, 0)), ((0.014497, 0, 0.023303), (0, 0.4756, 0))),
        "middle": (((0.0073534, 0, 0.041703), (0, 0.34907, 0)), ((0.012493, 0, 0.028393), (0, 0.34907, 0))),
        "ring": (((0.0071824, 0, 0.040734), (0, 0.34907, 0)), ((0.012028, 0, 0.027796), (0, 0.34907, 0))),
        "pinky": (((0.010221, 0, 0.032918), (0, 0.4756, 0)), ((0.01401, 0, 0.021124), (0, 0.4756, 0))),
    },
    "right": {
        "thumb": (
            ((0, 0.0265287811635831, -0.00177344281307929), (-0.0667504507189062, 0, 0)),
            ((0, 0.0137927522748974, 0.00767659940411662), (-0.0667504507189062, 0, 0)),
        ),
        "index": (((0.011097, 0, 0.035739), (0, 0.4756, 0)), ((0.014497, 0, 0.023303), (1.7145, 0.4756, 0))),
        "middle": (
            ((0.012558, 0, 0.040442), (0, 0.4756, 0)),
            ((0.015975871997898, 0, 0.0265894268903603), (0, 0.475602221168456, 0)),
        ),
        "ring": (
            ((0.012266, 0, 0.039501), (0, 0.4756, 0)),
            ((0.0154392324697935, 0, 0.0260561041381566), (0, 0.475602221168648, 0)),
        ),
        "pinky": (((0.010221, 0, 0.032918), (0, 0.4756, 0)), ((0.01401, 0, 0.021124), (0, 0.4756, 0))),
    },
}

# link suffix -> (mass, com, inertia) of the left hand (brainco-description, rounded to 6 significant
# digits); the right hand is its y-mirror (the right file agrees to that precision).
_INERTIALS = {
    "hand_base_link": (
        0.238,
        (-0.00500692, 0.00319515, 0.044049),
        (0.000212437, 0.000160143, 7.742e-05, -2.16058e-06, 3.61688e-06, 1.22417e-05),
    ),
    "thumb_metacarpal_link": (
        0.01,
        (5.24481e-05, -0.00641271, -0.00389993),
        (1.03914e-06, 9.91336e-07, 3.22872e-07, 2.68781e-08, 3.19947e-09, 8.07154e-08),
    ),
    "thumb_proximal_link": (
        0.05,
        (-5.35927e-07, -0.0279102, -0.00216906),
        (1.10415e-05, 1.77877e-06, 1.15656e-05, 0, 0, -2.75746e-08),
    ),
    "thumb_distal_link": (
        0.01,
        (-9.3250e-07, -0.0092217, -0.00224644),
        (4.5344e-07, 2.61012e-07, 5.20101e-07, 0, 0, -1.20091e-08),
    ),
    "index_proximal_link": (
        0.009,
        (-0.00210958, 0, 0.0174339),
        (8.07254e-07, 7.65178e-07, 2.71309e-07, 0, -1.84899e-08, 0),
    ),
    "index_distal_link": (
        0.009,
        (0.00349739, 0, 0.0140244),
        (9.57338e-07, 1.0538e-06, 2.42081e-07, 0, -2.92408e-07, 0),
    ),
    "middle_proximal_link": (
        0.009,
        (-0.00214633, 0, 0.0200863),
        (9.94839e-07, 9.63053e-07, 2.75118e-07, 0, -2.47719e-08, 0),
    ),
    "middle_distal_link": (
        0.009,
        (0.00209085, 0, 0.0167165),
        (1.25691e-06, 1.30283e-06, 1.97635e-07, 0, -2.40147e-07, 0),
    ),
    "ring_proximal_link": (
        0.009,
        (-0.00224116, 0, 0.0189746),
        (9.21961e-07, 8.79785e-07, 2.69812e-07, 0, -2.14022e-08, 0),
    ),
    "ring_distal_link": (
        0.009,
        (0.00196915, 0, 0.0162291),
        (1.2032e-06, 1.24611e-06, 1.92618e-07, 0, -2.32593e-07, 0),
    ),
    "pinky_proximal_link": (
        0.009,
        (-0.00197515, 0, 0.0158243),
        (7.07799e-07, 6.61169e-07, 2.7015e-07, 0, -1.37223e-08, 0),
    ),
    "pinky_distal_link": (
        0.009,
        (0.00325667, 0, 0.0128484),
        (8.43984e-07, 9.2771e-07, 2.29733e-07, 0, -2.57036e-07, 0),
    ),
}

_FINGER_RADIUS_M = {"proximal": 0.009, "distal": 0.008}


def hand_joint_name(side: str, joint: str) -> str:
    """URDF name of hand ``joint`` (a REVO2_JOINT_NAMES entry) on ``side``."""
    return f"{side}_{joint}_joint"


def revo2_limits(joint: str, limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION) -> Limits:
    """Limits of hand ``joint`` (a REVO2_JOINT_NAMES entry) under ``limit_set``."""
    table = _UPPER[limit_set]
    upper = table[joint] if joint in table else table[joint.split("_")[1]]
    effort, velocity = _EFFORT_VEL.get(joint, (2.0, 2.2685))
    return Limits(0.0, upper, velocity, effort)


def _sign(side: str) -> float:
    return 1.0 if side == "left" else -1.0


def _collision(side: str, suffix: str, tip: Vec3) -> tuple[Primitive, ...]:
    s = _sign(side)
    if suffix == "hand_base_link":
        return (Box((-0.004, 0.0, 0.045), (0.034, 0.078, 0.086)),)
    if suffix == "thumb_metacarpal_link":
        return (Sphere((0.0, -0.007 * s, -0.004), 0.012),)
    if suffix == "thumb_proximal_link":
        return (Capsule((0.0, -0.012 * s, 0.0), (0.0, -0.052 * s, 0.0), 0.011),)
    end = tuple(0.8 * c for c in tip)
    return (Capsule((0.0, 0.0, 0.0), end, _FINGER_RADIUS_M[suffix.split("_")[1]]),)


def _segment_end(side: str, finger: str, suffix: str) -> Vec3:
    """Where a phalanx ends in its own frame: the distal joint origin, or the tip frame."""
    if suffix.endswith("proximal_link"):
        return next(r.xyz for r in _ROWS[side] if r.parent == suffix)
    return _TIPS[side][finger][0][0]


def _inertial(side: str, suffix: str) -> Inertial:
    mass, com, (ixx, iyy, izz, ixy, ixz, iyz) = _INERTIALS[suffix]
    if side == "right":
        com, ixy, iyz = (com[0], -com[1], com[2]), -ixy, -iyz
    return Inertial(mass, com, (ixx, iyy, izz, ixy, ixz, iyz))


def revo2_links(side: str) -> tuple[Link, ...]:
    """The 12 bodies of one hand (base + 11 phalanges), parents before children."""
    links = [
        Link(
            f"{side}_hand_base_link",
            _inertial(side, "hand_base_link"),
            _collision(side, "hand_base_link", (0, 0, 0)),
        )
    ]
    for name in REVO2_JOINT_NAMES:
        suffix = f"{name}_link"
        finger = name.split("_")[0]
        tip = (0.0, 0.0, 0.0) if name == "thumb_metacarpal" else _segment_end(side, finger, suffix)
        links.append(Link(f"{side}_{suffix}", _inertial(side, suffix), _collision(side, suffix, tip)))
    return tuple(links)


def revo2_joints(
    side: str, parent: str, limit_set: Revo2LimitSet = Revo2LimitSet.DESCRIPTION
) -> tuple[Joint, ...]:
    """The fixed mount on ``parent`` and the 11 revolute hand joints of ``side``."""
    mount = Joint(
        f"{side}_hand_mount_joint",
        parent,
        f"{side}_hand_base_link",
        HAND_MOUNT_XYZ,
        HAND_MOUNT_RPY[side],
        JointType.FIXED,
    )
    joints = [mount]
    for row in _ROWS[side]:
        mimic = REVO2_MIMIC.get(row.name)
        joints.append(
            Joint(
                hand_joint_name(side, row.name),
                f"{side}_{row.parent}",
                f"{side}_{row.name}_link",
                tuple(map(float, row.xyz)),
                tuple(map(float, row.rpy)),
                JointType.REVOLUTE,
                tuple(map(float, row.axis)),
                revo2_limits(row.name, limit_set),
                Mimic(hand_joint_name(side, mimic[0]), mimic[1]) if mimic else None,
            )
        )
    return tuple(joints)


def revo2_frames(side: str) -> tuple[Frame, ...]:
    """Fingertip frames ``{side}_{finger}_tip`` and touch sites ``{side}_{finger}_touch``."""
    frames = []
    for finger, ((tip_xyz, tip_rpy), (touch_xyz, touch_rpy)) in _TIPS[side].items():
        parent = f"{side}_{finger}_distal_link"
        frames.append(
            Frame(f"{side}_{finger}_tip", parent, tuple(map(float, tip_xyz)), tuple(map(float, tip_rpy)))
        )
        frames.append(
            Frame(
                f"{side}_{finger}_touch",
                parent,
                tuple(map(float, touch_xyz)),
                tuple(map(float, touch_rpy)),
                site_radius=0.006,
            )
        )
    return tuple(frames)
