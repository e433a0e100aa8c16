"""Compose the simulation model: the task scene, the praxis G1 + Revo2 MJCF, actuators, pads, head camera.

The robot MJCF (``praxis_cli/robots/data/g1_revo2.xml``) is attached to the task's ``MjSpec`` at the world
origin, so its pelvis starts at ``ROBOT_PELVIS_IN_WORLD`` (0, 0, 0.793) facing +x. On the spec (never in
``praxis_cli/robots``) this module adds: position actuators (``actuators.py``), fingertip pad contact
parameters, gravity compensation of the arms and hands, contact excludes between the legs and the floor
(the legs do not walk, see ``wbc.py``), and the head camera ``HEAD_CAMERA`` on ``torso_link`` at the
``d435_optical_frame``, turned by rpy(pi, 0, 0) because a MuJoCo camera looks along its -z with y up.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.backends.sim.actuators import add_position_actuators, all_actuators
from praxis_cli.backends.sim.options import SimOptions
from praxis_cli.backends.sim.state import PELVIS
from praxis_cli.geometry import SE3, SO3
from praxis_cli.recording import Intrinsics
from praxis_cli.robots import g1_revo2_model, shipped_mjcf_path
from praxis_cli.robots.mjcf import resolve_frame
from praxis_cli.robots.revo2 import FINGERS
from praxis_cli.tasks import Layout, TaskDefinition, build_scene

HEAD_CAMERA = "head_d435"
"""Name of the MuJoCo camera at the head D435i colour optical frame."""

PAD_FRICTION = (1.0, 0.02, 0.0005)
"""Fingertip pad friction: sliding (silicone on paper/plastic, mu ~ 1), torsional [m], rolling [m]."""
PAD_SOLREF = (0.01, 1.0)
"""Pad contact time constant [s] and damping ratio: a soft, critically damped pad."""
PAD_SOLIMP = (0.9, 0.99, 0.004, 0.5, 2.0)
"""Pad impedance: stiffens from 0.9 to 0.99 over 4 mm of penetration (a compliant silicone tip)."""
HAND_FRICTION = (1.0, 0.01, 0.0002)
"""Friction of the palm and proximal phalanges."""
LIQUID_PRIORITY = 2
"""Contact priority of the liquid spheres: their frictionless contact (condim 1) wins over every other geom's."""

_PREFIX = "praxis_robot:"

_LEG_LINK_SUFFIXES = (
    "hip_pitch_link",
    "hip_roll_link",
    "hip_yaw_link",
    "knee_link",
    "ankle_pitch_link",
    "ankle_roll_link",
)


def build_sim_spec(task: TaskDefinition, layout: Layout, options: SimOptions):  # noqa: ANN201
    """The task scene with the robot, actuators, pads and head camera, as an uncompiled ``MjSpec``."""
    spec = build_scene(task, layout)
    spec.option.impratio = options.friction_impratio
    _frictionless_liquid(spec)
    robot = _robot_spec(options)
    spec.attach(robot, frame=spec.worldbody.add_frame(), prefix=_PREFIX)
    _strip_prefix(spec)
    add_position_actuators(spec, all_actuators())
    for side in ("left", "right"):
        for suffix in _LEG_LINK_SUFFIXES:
            spec.add_exclude(bodyname1="world", bodyname2=f"{side}_{suffix}")
    spec.visual.global_.offwidth = max(640, options.intrinsics.width)
    spec.visual.global_.offheight = max(480, options.intrinsics.height)
    return spec


def _frictionless_liquid(spec) -> None:  # noqa: ANN001
    """Liquid spheres touch without friction (condim 1, ``LIQUID_PRIORITY``), as water nearly does.

    Their friction rows also made a stiff friction constraint (``SimOptions.friction_impratio``) expensive:
    with them, Pour Water ran 4x slower at impratio 100 than at 1; without them it runs at 100 about as fast as
    it did at 1 with them.
    """
    for body in spec.bodies:
        if "_liquid_" in body.name:
            for geom in body.geoms:
                geom.condim, geom.priority = 1, LIQUID_PRIORITY


def _strip_prefix(spec) -> None:  # noqa: ANN001
    """Give the attached robot's elements back their MJCF names (an empty attach prefix is deprecated)."""

    def strip(name: str) -> str:
        return name[len(_PREFIX) :] if name.startswith(_PREFIX) else name

    for kind in ("bodies", "joints", "geoms", "sites", "cameras", "equalities", "excludes"):
        for element in getattr(spec, kind):
            element.name = strip(element.name)
    for ex in spec.excludes:
        ex.bodyname1, ex.bodyname2 = strip(ex.bodyname1), strip(ex.bodyname2)
    for eq in spec.equalities:
        eq.name1, eq.name2 = strip(eq.name1), strip(eq.name2)


def _robot_spec(options: SimOptions):  # noqa: ANN202
    """The praxis G1 + Revo2 MJCF with pads, gravity compensation and the head camera added."""
    import mujoco

    robot = mujoco.MjSpec.from_file(str(shipped_mjcf_path()))
    kinematic = options.make_whole_body().kinematic
    if kinematic:
        _compensate_gravity(robot.body(PELVIS))
    for side in ("left", "right"):
        _tune_hand(robot, side)
        if not kinematic and options.compensates_gravity(kinematic):
            _compensate_gravity(robot.body(f"{side}_shoulder_pitch_link"))
    _add_head_camera(robot, options.intrinsics)
    return robot


def _subtree(body) -> list:  # noqa: ANN001
    """``body`` and every body below it."""
    out = [body]
    for child in body.bodies:
        out += _subtree(child)
    return out


def _tune_hand(robot, side: str) -> None:  # noqa: ANN001
    """Pad parameters on the distal phalanges, high friction on the rest of the hand."""
    distal = {f"{side}_{finger}_distal_link" for finger in FINGERS}
    for body in _subtree(robot.body(f"{side}_hand_base_link")):
        for geom in body.geoms:
            if body.name in distal:
                geom.friction, geom.solref, geom.solimp = PAD_FRICTION, PAD_SOLREF, PAD_SOLIMP
                geom.condim = 4
                geom.priority = 1
            else:
                geom.friction = HAND_FRICTION
            geom.rgba = [0.25, 0.25, 0.28, 1.0]


def _compensate_gravity(body) -> None:  # noqa: ANN001
    """Gravity compensation of ``body``'s subtree: the whole robot under the kinematic base, else the arms.

    Under the kinematic base the robot must not fall within a physics step (the base is put back after it):
    a falling robot whose hand touches a supported object is held up at the hand, and the arm's PD springs
    climb by the step's fall every step (see SIMULATOR.md, "Gravity").
    """
    for b in _subtree(body):
        b.gravcomp = 1.0


def T_link_camera() -> tuple[str, SE3]:
    """The link carrying the head camera and the MuJoCo camera frame (-z forward, y up) on it."""
    link, T = resolve_frame(g1_revo2_model(), "d435_optical_frame")
    T_link_optical = SE3.from_matrix(T)
    return link, T_link_optical @ SE3.from_rotation_translation(SO3.from_rpy(np.pi, 0.0, 0.0), np.zeros(3))


def _add_head_camera(robot, intrinsics: Intrinsics) -> None:  # noqa: ANN001
    """A pinhole camera with ``intrinsics`` at the D435i colour optical frame."""
    link, T = T_link_camera()
    quat, pos = T.as_quat_wxyz_xyz()
    cam = robot.body(link).add_camera(name=HEAD_CAMERA, pos=pos, quat=quat)
    cam.resolution = [intrinsics.width, intrinsics.height]
    cam.sensor_size = [float(intrinsics.width), float(intrinsics.height)]  # 1 length unit per pixel
    cam.focal_pixel = [intrinsics.fx, intrinsics.fy]
    # MuJoCo's principal offset is from the image centre, positive toward the image's left and top (the
    # optical axis hits W/2 - px, H/2 - py from the top-left edge), and pixel u's centre lies at u + 0.5
    # from the edge where OpenCV puts it at u: hence the half-pixel shifts (pinned by tests/backends).
    cam.principal_pixel = [
        intrinsics.width / 2.0 - (intrinsics.cx + 0.5),
        intrinsics.height / 2.0 - (intrinsics.cy + 0.5),
    ]
