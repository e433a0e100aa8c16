"""Unitree G1 29-DoF rev 1.0: joints, links, inertials and our collision primitives.

Numbers, unless noted, are from ``unitreerobotics/unitree_ros``
``robots/g1_description/g1_29dof_rev_1_0.urdf``
(joint origins, axes, limits, masses, inertia tensors), checked against /work/shared/docs/robot-facts.md
sections 1.2-1.5. Right-side joints are the left ones mirrored in y (``_mirror``), which reproduces the
official file exactly except the right shoulder pitch origin y (-0.10021, listed explicitly). Right-side
inertials are mirrored from the left (the official file agrees except one off-diagonal sign on the knee).
Collision primitives are our own, sized from the joint offsets and Menagerie's arm cylinders.
"""

from __future__ import annotations

from praxis_cli.robots.model import (
    Box,
    Capsule,
    Frame,
    Inertial,
    Joint,
    JointType,
    Limits,
    Link,
    Primitive,
    Sphere,
    Vec3,
)

G1_JOINT_NAMES: tuple[str, ...] = (
    "left_hip_pitch_joint",
    "left_hip_roll_joint",
    "left_hip_yaw_joint",
    "left_knee_joint",
    "left_ankle_pitch_joint",
    "left_ankle_roll_joint",
    "right_hip_pitch_joint",
    "right_hip_roll_joint",
    "right_hip_yaw_joint",
    "right_knee_joint",
    "right_ankle_pitch_joint",
    "right_ankle_roll_joint",
    "waist_yaw_joint",
    "waist_roll_joint",
    "waist_pitch_joint",
    "left_shoulder_pitch_joint",
    "left_shoulder_roll_joint",
    "left_shoulder_yaw_joint",
    "left_elbow_joint",
    "left_wrist_roll_joint",
    "left_wrist_pitch_joint",
    "left_wrist_yaw_joint",
    "right_shoulder_pitch_joint",
    "right_shoulder_roll_joint",
    "right_shoulder_yaw_joint",
    "right_elbow_joint",
    "right_wrist_roll_joint",
    "right_wrist_pitch_joint",
    "right_wrist_yaw_joint",
)
"""The 29 body joints in DDS ``motor_cmd`` index order (robot-facts.md 1.2)."""

WAIST_JOINT_NAMES: tuple[str, ...] = G1_JOINT_NAMES[12:15]
LEFT_ARM_JOINT_NAMES: tuple[str, ...] = G1_JOINT_NAMES[15:22]
RIGHT_ARM_JOINT_NAMES: tuple[str, ...] = G1_JOINT_NAMES[22:29]

NOMINAL_PELVIS_HEIGHT_M = 0.793
"""Pelvis spawn height, legs straight (unitree_ros ``g1_29dof_rev_1_0.xml``; robot-facts.md 1.5)."""

D435_XYZ: Vec3 = (0.0576235, 0.01753, 0.42987)
D435_RPY: Vec3 = (0.0, 0.8307767239493009, 0.0)
"""``d435_joint``: torso_link -> d435_link (robot-facts.md 1.3)."""

OPTICAL_RPY: Vec3 = (-1.5707963267948966, 0.0, -1.5707963267948966)
"""d435_link -> d435_optical_frame (x right, y down, z forward; CONVENTIONS.md)."""


# (name, parent, child, xyz, rpy, axis, (lower, upper, velocity, effort)) of the left leg, the waist and the
# left arm, from g1_29dof_rev_1_0.urdf.
_LEFT_LEG = (
    (
        "left_hip_pitch_joint",
        "pelvis",
        "left_hip_pitch_link",
        (0, 0.064452, -0.1027),
        (0, 0, 0),
        (0, 1, 0),
        (-2.5307, 2.8798, 32, 88),
    ),
    (
        "left_hip_roll_joint",
        "left_hip_pitch_link",
        "left_hip_roll_link",
        (0, 0.052, -0.030465),
        (0, -0.1749, 0),
        (1, 0, 0),
        (-0.5236, 2.9671, 20, 139),
    ),
    (
        "left_hip_yaw_joint",
        "left_hip_roll_link",
        "left_hip_yaw_link",
        (0.025001, 0, -0.12412),
        (0, 0, 0),
        (0, 0, 1),
        (-2.7576, 2.7576, 32, 88),
    ),
    (
        "left_knee_joint",
        "left_hip_yaw_link",
        "left_knee_link",
        (-0.078273, 0.0021489, -0.17734),
        (0, 0.1749, 0),
        (0, 1, 0),
        (-0.087267, 2.8798, 20, 139),
    ),
    (
        "left_ankle_pitch_joint",
        "left_knee_link",
        "left_ankle_pitch_link",
        (0, -9.4445e-05, -0.30001),
        (0, 0, 0),
        (0, 1, 0),
        (-0.87267, 0.5236, 30, 35),
    ),
    (
        "left_ankle_roll_joint",
        "left_ankle_pitch_link",
        "left_ankle_roll_link",
        (0, 0, -0.017558),
        (0, 0, 0),
        (1, 0, 0),
        (-0.2618, 0.2618, 30, 35),
    ),
)
_WAIST = (
    ("waist_yaw_joint", "pelvis", "waist_yaw_link", (0, 0, 0), (0, 0, 0), (0, 0, 1), (-2.618, 2.618, 32, 88)),
    (
        "waist_roll_joint",
        "waist_yaw_link",
        "waist_roll_link",
        (-0.0039635, 0, 0.044),
        (0, 0, 0),
        (1, 0, 0),
        (-0.52, 0.52, 30, 35),
    ),
    (
        "waist_pitch_joint",
        "waist_roll_link",
        "torso_link",
        (0, 0, 0),
        (0, 0, 0),
        (0, 1, 0),
        (-0.52, 0.52, 30, 35),
    ),
)
_LEFT_ARM = (
    (
        "left_shoulder_pitch_joint",
        "torso_link",
        "left_shoulder_pitch_link",
        (0.0039563, 0.10022, 0.24778),
        (0.27931, 5.4949e-05, -0.00019159),
        (0, 1, 0),
        (-3.0892, 2.6704, 37, 25),
    ),
    (
        "left_shoulder_roll_joint",
        "left_shoulder_pitch_link",
        "left_shoulder_roll_link",
        (0, 0.038, -0.013831),
        (-0.27925, 0, 0),
        (1, 0, 0),
        (-1.5882, 2.2515, 37, 25),
    ),
    (
        "left_shoulder_yaw_joint",
        "left_shoulder_roll_link",
        "left_shoulder_yaw_link",
        (0, 0.00624, -0.1032),
        (0, 0, 0),
        (0, 0, 1),
        (-2.618, 2.618, 37, 25),
    ),
    (
        "left_elbow_joint",
        "left_shoulder_yaw_link",
        "left_elbow_link",
        (0.015783, 0, -0.080518),
        (0, 0, 0),
        (0, 1, 0),
        (-1.0472, 2.0944, 37, 25),
    ),
    (
        "left_wrist_roll_joint",
        "left_elbow_link",
        "left_wrist_roll_link",
        (0.100, 0.00188791, -0.010),
        (0, 0, 0),
        (1, 0, 0),
        (-1.972222054, 1.972222054, 37, 25),
    ),
    (
        "left_wrist_pitch_joint",
        "left_wrist_roll_link",
        "left_wrist_pitch_link",
        (0.038, 0, 0),
        (0, 0, 0),
        (0, 1, 0),
        (-1.614429558, 1.614429558, 22, 5),
    ),
    (
        "left_wrist_yaw_joint",
        "left_wrist_pitch_link",
        "left_wrist_yaw_link",
        (0.046, 0, 0),
        (0, 0, 0),
        (0, 0, 1),
        (-1.614429558, 1.614429558, 22, 5),
    ),
)
_RIGHT_XYZ_OVERRIDES = {"right_shoulder_pitch_joint": (0.0039563, -0.10021, 0.24778)}

# link -> (mass, com, (ixx, iyy, izz, ixy, ixz, iyz)) from g1_29dof_rev_1_0.urdf (left side and centre).
_INERTIALS: dict[str, tuple[float, Vec3, tuple[float, float, float, float, float, float]]] = {
    "pelvis": (3.813, (0, 0, -0.07605), (0.010549, 0.0093089, 0.0079184, 0, 2.1e-06, 0)),
    "left_hip_pitch_link": (
        1.35,
        (0.002741, 0.047791, -0.02606),
        (0.001811, 0.0014193, 0.0012812, 3.68e-05, -3.44e-05, 0.000171),
    ),
    "left_hip_roll_link": (
        1.52,
        (0.029812, -0.001045, -0.087934),
        (0.0023773, 0.0024123, 0.0016595, -3.8e-06, -0.0003908, 1.84e-05),
    ),
    "left_hip_yaw_link": (
        1.702,
        (-0.057709, -0.010981, -0.15078),
        (0.0057774, 0.0076124, 0.003149, -0.0005411, -0.0023948, -0.0007072),
    ),
    "left_knee_link": (
        1.932,
        (0.005457, 0.003964, -0.12074),
        (0.011329, 0.011277, 0.0015168, 4.82e-05, -4.49e-05, -0.0007146),
    ),
    "left_ankle_pitch_link": (0.074, (-0.007269, 0, 0.011137), (8.4e-06, 1.89e-05, 1.26e-05, 0, -2.9e-06, 0)),
    "left_ankle_roll_link": (
        0.608,
        (0.026505, 0, -0.016425),
        (0.0002231, 0.0016161, 0.0016667, 2e-07, 8.91e-05, -1e-07),
    ),
    "waist_yaw_link": (
        0.214,
        (0.003494, 0.000233, 0.018034),
        (0.00010673, 0.00010422, 0.0001625, 2.703e-06, -7.631e-06, -2.01e-07),
    ),
    "waist_roll_link": (0.086, (0, 2.3e-05, 0), (7.079e-06, 6.339e-06, 8.245e-06, 0, 0, 0)),
    "torso_link": (
        6.78,
        (0.000931, 0.000346, 0.15082),
        (0.05905, 0.047014, 0.025652, 3.3302e-05, -0.0017715, -2.2399e-05),
    ),
    "head_link": (
        1.036,
        (0.005267, 0.000299, 0.449869),
        (0.004085051, 0.004185212, 0.001807911, -2.543e-06, -6.9455e-05, -3.726e-06),
    ),
    "left_shoulder_pitch_link": (
        0.718,
        (0, 0.035892, -0.011628),
        (0.0004291, 0.000453, 0.000423, -9.2e-06, 6.4e-06, 2.26e-05),
    ),
    "left_shoulder_roll_link": (
        0.643,
        (-0.000227, 0.00727, -0.063243),
        (0.0006177, 0.0006912, 0.0003894, -1e-06, 8.7e-06, -5.3e-06),
    ),
    "left_shoulder_yaw_link": (
        0.734,
        (0.010773, -0.002949, -0.072009),
        (0.0009988, 0.0010605, 0.0004354, 7.9e-06, 0.0001412, -2.86e-05),
    ),
    "left_elbow_link": (
        0.6,
        (0.064956, 0.004454, -0.010062),
        (0.0002891, 0.0004152, 0.0004197, 6.53e-05, 1.72e-05, -5.6e-06),
    ),
    "left_wrist_roll_link": (
        0.08544498,
        (0.01713944778, 0.00053759094, 0.00000048864),
        (4.821544023e-05, 3.722899093e-05, 5.482106541e-05, -4.24511021e-06, 5.10599e-09, -1.23525e-09),
    ),
    "left_wrist_pitch_link": (
        0.48404956,
        (0.02299989837, -0.00111685314, -0.00111658096),
        (
            0.00016579646273,
            0.0004295405741,
            0.00042953697654,
            -1.231206746e-05,
            1.231699194e-05,
            8.1417712e-07,
        ),
    ),
    "left_wrist_yaw_link": (
        0.08457647,
        (0.02200381568, 0.00049485096, 0.00053861123),
        (4.929128828e-05, 5.973338134e-05, 3.928083826e-05, -4.5735494e-07, 4.45867591e-06, 4.3217198e-07),
    ),
}

# Our collision primitives (link frame). Sizes: joint offsets above; arm radii after Menagerie's cylinders
# (r = 0.03 m); the torso and upper-arm capsules are Menagerie MJX's; pelvis and head enclose the meshes by eye.
_LEFT_COLLISION: dict[str, tuple[Primitive, ...]] = {
    "left_hip_pitch_link": (Capsule((0, 0.015, -0.01), (0, 0.05, -0.03), 0.04),),
    "left_hip_roll_link": (Capsule((0.01, 0, -0.04), (0.025, 0, -0.10), 0.045),),
    "left_hip_yaw_link": (Capsule((-0.005, 0, -0.03), (-0.075, 0.002, -0.175), 0.055),),
    "left_knee_link": (Capsule((0, 0, -0.04), (0, 0, -0.27), 0.045),),
    "left_ankle_roll_link": (Box((0.035, 0, -0.02), (0.22, 0.07, 0.03)),),
    "left_shoulder_pitch_link": (Capsule((-0.015, 0.04, -0.01), (0.015, 0.04, -0.01), 0.032),),
    # Upper arm: one capsule on the yaw link reaching up through the roll link, as in Menagerie's MJX G1.
    "left_shoulder_yaw_link": (Capsule((0, 0, -0.08), (0, 0, 0.05), 0.035),),
    "left_elbow_link": (Capsule((0.02, 0, -0.005), (0.1, 0.0019, -0.01), 0.03),),
    "left_wrist_roll_link": (Capsule((0.0, 0, 0), (0.038, 0, 0), 0.028),),
    "left_wrist_pitch_link": (Capsule((0.0, 0, 0), (0.046, 0, 0), 0.03),),
    "left_wrist_yaw_link": (Capsule((0.0, 0, 0), (0.03, 0, 0), 0.028),),
}
_CENTRE_COLLISION: dict[str, tuple[Primitive, ...]] = {
    "pelvis": (Box((0, 0, -0.05), (0.14, 0.18, 0.14)),),
    # Menagerie's MJX G1 torso capsule (unitree_g1/g1_mjx.xml): rounded at the shoulders, where a box is
    # far too wide and makes ordinary reaches across the chest collide.
    "torso_link": (Capsule((0.01, 0, 0.08), (0.01, 0, 0.2), 0.09),),
    "head_link": (Sphere((0.005, 0, 0.45), 0.075),),
}


def _flip(v: Vec3) -> Vec3:
    return (v[0], -v[1], v[2])


def _flip_rpy(rpy: Vec3) -> Vec3:
    return (-rpy[0], rpy[1], -rpy[2])


def _right(name: str) -> str:
    return name.replace("left_", "right_")


def _joint(row: tuple, mirror: bool = False) -> Joint:
    name, parent, child, xyz, rpy, axis, (lo, hi, vel, eff) = row
    if mirror:
        name, parent, child = _right(name), _right(parent), _right(child)
        xyz, rpy = _RIGHT_XYZ_OVERRIDES.get(name, _flip(xyz)), _flip_rpy(rpy)
        if axis[1] == 0:  # rotations about x or z change sign under the y-mirror
            lo, hi = -hi, -lo
    limits = Limits(float(lo), float(hi), float(vel), float(eff))
    fxyz, frpy = tuple(map(float, xyz)), tuple(map(float, rpy))
    return Joint(name, parent, child, fxyz, frpy, JointType.REVOLUTE, tuple(map(float, axis)), limits)


def _mirror_inertial(inertial: Inertial) -> Inertial:
    ixx, iyy, izz, ixy, ixz, iyz = inertial.inertia
    return Inertial(inertial.mass, _flip(inertial.com), (ixx, iyy, izz, -ixy, ixz, -iyz))


def _mirror_primitive(p: Primitive) -> Primitive:
    if isinstance(p, Capsule):
        return Capsule(_flip(p.a), _flip(p.b), p.radius)
    if isinstance(p, Box):
        return Box(_flip(p.center), p.size)
    return Sphere(_flip(p.center), p.radius)


def _inertial(name: str) -> Inertial:
    mass, com, inertia = _INERTIALS[name]
    return Inertial(float(mass), tuple(map(float, com)), tuple(map(float, inertia)))


def g1_joints() -> tuple[Joint, ...]:
    """The 29 revolute joints plus the fixed head joint, parents before children."""
    left = tuple(_joint(r) for r in _LEFT_LEG)
    right = tuple(_joint(r, mirror=True) for r in _LEFT_LEG)
    arms = tuple(_joint(r) for r in _LEFT_ARM) + tuple(_joint(r, mirror=True) for r in _LEFT_ARM)
    head = Joint("head_joint", "torso_link", "head_link", (0.0039635, 0.0, -0.044), type=JointType.FIXED)
    return left + right + tuple(_joint(r) for r in _WAIST) + (head,) + arms


def g1_links() -> tuple[Link, ...]:
    """Every G1 link with its inertial and collision primitives, in the order of :func:`g1_joints`."""
    links = [Link("pelvis", _inertial("pelvis"), _CENTRE_COLLISION["pelvis"])]
    for joint in g1_joints():
        name = joint.child
        left = name.replace("right_", "left_")
        inertial = _inertial(left) if left in _INERTIALS else None
        collision = _CENTRE_COLLISION.get(name, _LEFT_COLLISION.get(left, ()))
        if name.startswith("right_"):
            inertial = _mirror_inertial(inertial) if inertial else None
            collision = tuple(_mirror_primitive(p) for p in collision)
        links.append(Link(name, inertial, collision))
    return tuple(links)


def g1_frames() -> tuple[Frame, ...]:
    """Sensor frames of the G1 body: head camera (body and optical) and the two IMUs."""
    return (
        Frame("d435_link", "torso_link", D435_XYZ, D435_RPY),
        Frame("d435_optical_frame", "d435_link", (0.0, 0.0, 0.0), OPTICAL_RPY),
        Frame("imu_in_torso", "torso_link", (-0.03959, -0.00224, 0.14792)),
        Frame("imu_in_pelvis", "pelvis", (0.04525, 0.0, -0.08339)),
    )
