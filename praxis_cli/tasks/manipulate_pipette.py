"""Manipulate Pipette: the right hand takes a pipette out of its rack and works its plunger twice.

Paper appendix: 5 steps: pick pipette (R), press button (R, aspiration), release button (R), press button
(R, dispensing), release button (R). The plunger button slides on ``pipette_button_joint`` (positive =
pressed, 0..10 mm) against a spring that returns it. The pipette hangs in the rack by its finger hook on
two rails; it leaves the rack toward the robot.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.base import GeomDef, JointDef, Layout, ObjectDef, PartDef, StepDef, TaskDefinition
from praxis_cli.tasks.choreography import Choreography, lifted, reach_and_grasp, retreat
from praxis_cli.tasks.common import rest_pose
from praxis_cli.tasks.demo import DemoScript
from praxis_cli.tasks.fixtures import T_ROBOT_TABLE, TABLE_TOP_Z, on_table, table
from praxis_cli.tasks.grasps import side_grasp
from praxis_cli.tasks.presets import GRIP, PRESS
from praxis_cli.tasks.shapes import box, cylinder, facing_robot, facing_up, marker, open_box, pose

RAIL_TOP_M = 0.175
HOOK_BOTTOM_M = 0.155
PIPETTE_IN_RACK = (-0.01, 0.0, RAIL_TOP_M - HOOK_BOTTOM_M + 0.0005)
BUTTON_TRAVEL_M = 0.008
# The grip's palm sits at the pipette's front right, turned this much [deg] about the pipette's axis from the
# right side, and rolled only 20 deg palm down: the head camera sees the fist from its thumb side. Gripped
# from the right and rolled 45 deg, the fist was hidden behind the pipette in most frames and MediaPipe saw
# it with the right side in 4 of 11 visible frames (320x240, 5 fps).
GRIP_YAW_DEG = -45.0
_BODY = (0.92, 0.92, 0.9, 1.0)
_BLUE = (0.2, 0.4, 0.85, 1.0)
_RACK = (0.35, 0.35, 0.4, 1.0)


def _button() -> PartDef:
    """The plunger: a rod and a cap above the handle, sprung back to 0 (200 N/m, 1 N s/m)."""
    geoms = (cylinder(0.004, 0.01, (0.0, 0.0, 0.01), _BLUE), cylinder(0.008, 0.004, (0.0, 0.0, 0.024), _BLUE))
    joint = JointDef("slide", (0.0, 0.0, -1.0), (0.0, 0.01), damping=1.0, stiffness=200.0, springref=0.0)
    return PartDef("button", pose((0.0, 0.0, 0.2)), joint, geoms, 0.01, 0.8)


def _pipette() -> ObjectDef:
    """A 22 cm pipette (100 g): tip, barrel, finger hook, handle, tip ejector, sprung plunger button."""
    geoms = (
        GeomDef("capsule", (0.004, 0.02), pose((0.0, 0.0, 0.026)), (0.9, 0.9, 0.6, 1.0)),
        cylinder(0.012, 0.05, (0.0, 0.0, 0.1), _BODY),
        box((0.012, 0.03, 0.006), (0.0, 0.0, HOOK_BOTTOM_M + 0.006), _BODY),
        box((0.015, 0.015, 0.0195), (0.0, 0.0, 0.1805), _BODY),
        box((0.004, 0.006, 0.006), (0.011, 0.012, 0.206), _RACK),
    )
    m = marker(3, 0.02, facing_robot((-0.0155, 0.0, 0.1805), tilt_deg=0.0))
    turn = SE3.from_rpy_xyz((0.0, 0.0, np.deg2rad(GRIP_YAW_DEG)), (0.0, 0.0, 0.0))
    grasps = {"grip": turn @ side_grasp(Side.RIGHT, 0.015, 0.15, roll_deg=20.0)}
    return ObjectDef(
        "pipette", "pipette", geoms, 0.1, 0.8, (m,), parts=(_button(),), grasps=grasps, rests_on="rack"
    )


def _rack() -> ObjectDef:
    """The experiment shelf (fixed): base plate, back panel and two rails the pipette's hook rests on."""
    geoms = (
        box((0.07, 0.08, 0.005), (0.0, 0.0, 0.005), _RACK),
        box((0.005, 0.08, 0.11), (0.05, 0.0, 0.11), _RACK),
        box((0.05, 0.01, 0.005), (0.0, 0.025, RAIL_TOP_M - 0.005), _RACK),
        box((0.05, 0.01, 0.005), (0.0, -0.025, RAIL_TOP_M - 0.005), _RACK),
    )
    m = marker(2, 0.03, facing_up((-0.045, 0.045, 0.011)))
    return ObjectDef("rack", "pipette rack", geoms, 1.0, 0.6, (m,), fixed=True)


def _tray() -> ObjectDef:
    """A small plastic tray 16 x 12 x 2 cm (60 g) the pipette dispenses over."""
    m = marker(4, 0.025, facing_up((-0.055, -0.035, 0.0035)))
    return ObjectDef(
        "tray", "plastic tray", open_box((0.16, 0.12, 0.02), 0.003, (0.9, 0.9, 0.95, 1.0)), 0.06, 0.6, (m,)
    )


def definition() -> TaskDefinition:
    """The Manipulate Pipette task."""
    steps = (
        StepDef("pick pipette", "R"),
        StepDef("press button", "R"),
        StepDef("release button", "R"),
        StepDef("press button", "R"),
        StepDef("release button", "R"),
    )
    T_rack = on_table(0.46, -0.12)
    poses = {"rack": T_rack, "pipette": T_rack @ pose(PIPETTE_IN_RACK), "tray": on_table(0.40, 0.14)}
    return TaskDefinition(
        "manipulate_pipette",
        "Manipulate Pipette",
        steps,
        (_rack(), _pipette(), _tray()),
        table(),
        T_ROBOT_TABLE,
        poses,
    )


def _press(ch: Choreography, fingers: tuple[float, ...], value: float) -> None:
    """Flex or relax the thumb over 0.6 s while the button follows."""
    t0 = ch.now(Side.RIGHT)
    ch.move(Side.RIGHT, ch.hands[Side.RIGHT].last.T_robot_wrist, 0.6, fingers)
    ch.drive("pipette_button_joint", value, t_start=t0)
    ch.wait(Side.RIGHT, 0.5)


def demo_script(task: TaskDefinition, layout: Layout, *, speed: float = 1.0) -> DemoScript:
    """Grip, lift off the rails, pull out, press-release over one spot, again over the tray, hang it back."""
    g = task.object("pipette").grasp("grip")
    T_pip, T_tray = layout["pipette"], layout["tray"]
    out = SE3.from_translation(T_pip.rotation.as_matrix() @ (-0.08, 0.0, 0.0)) @ lifted(T_pip, 0.015)
    T_aspirate = SE3.from_rotation_translation(T_pip.rotation, (0.36, -0.05, TABLE_TOP_Z + 0.05))
    T_dispense = SE3.from_rotation_translation(T_pip.rotation, T_tray.translation + (0.0, 0.0, 0.03))
    ch = Choreography(task.name, speed)
    ch.start(Side.RIGHT, rest_pose(Side.RIGHT))
    ch.wait(Side.RIGHT, 0.8)

    ch.begin("pick pipette")
    reach_and_grasp(ch, Side.RIGHT, "pipette", T_pip @ g, GRIP)
    ch.move(Side.RIGHT, lifted(T_pip, 0.015) @ g, 0.6)
    ch.move(Side.RIGHT, out @ g, 1.0)
    ch.move(Side.RIGHT, lifted(T_aspirate, 0.08) @ g, 1.4)
    ch.move(Side.RIGHT, T_aspirate @ g, 0.8)
    ch.end("pick pipette")

    ch.begin("press button")
    _press(ch, PRESS, BUTTON_TRAVEL_M)
    ch.end("press button")
    ch.begin("release button")
    ch.move(Side.RIGHT, lifted(T_aspirate, 0.06) @ g, 0.7)
    _press(ch, GRIP, 0.0)
    ch.end("release button")

    ch.begin("press button")
    ch.move(Side.RIGHT, lifted(T_dispense, 0.05) @ g, 1.5)
    ch.move(Side.RIGHT, T_dispense @ g, 0.7)
    _press(ch, PRESS, BUTTON_TRAVEL_M)
    ch.end("press button")
    ch.begin("release button")
    _press(ch, GRIP, 0.0)
    ch.move(Side.RIGHT, lifted(T_dispense, 0.08) @ g, 0.8)
    ch.end("release button")

    ch.move(Side.RIGHT, out @ g, 1.6)  # back into the rack (after the paper's steps)
    ch.move(Side.RIGHT, lifted(T_pip, 0.015) @ g, 1.0)
    ch.move(Side.RIGHT, T_pip @ g, 0.5)
    retreat(ch, Side.RIGHT, "pipette", rest_pose(Side.RIGHT))
    return ch.build()
