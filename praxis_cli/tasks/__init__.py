"""The paper's five tasks: definitions, MuJoCo scenes, layouts and scripted demonstrations."""

from praxis_cli.tasks.base import (
    GeomDef,
    JointDef,
    Layout,
    LiquidDef,
    MarkerDef,
    ObjectDef,
    PartDef,
    StepDef,
    TaskDefinition,
)
from praxis_cli.tasks.camera import DEFAULT_INTRINSICS, T_ROBOT_CAMERA, Intrinsics
from praxis_cli.tasks.demo import (
    DemoEvent,
    DemoRide,
    DemoScript,
    HandWaypoint,
    hand_state_at,
    joint_value_at,
    object_poses_at,
)
from praxis_cli.tasks.layout import layout_sequence, random_layout
from praxis_cli.tasks.presets import GRIP, HOOK, OPEN, PINCH, POWER, PREGRASP, PRESETS, PRESS
from praxis_cli.tasks.registry import TASK_NAMES, demo_script, get_task
from praxis_cli.tasks.scene import ROBOT_PELVIS_IN_WORLD, build_scene

__all__ = [
    "DEFAULT_INTRINSICS",
    "GRIP",
    "HOOK",
    "OPEN",
    "PINCH",
    "POWER",
    "PREGRASP",
    "PRESETS",
    "PRESS",
    "ROBOT_PELVIS_IN_WORLD",
    "TASK_NAMES",
    "T_ROBOT_CAMERA",
    "DemoEvent",
    "DemoRide",
    "DemoScript",
    "GeomDef",
    "HandWaypoint",
    "Intrinsics",
    "JointDef",
    "Layout",
    "LiquidDef",
    "MarkerDef",
    "ObjectDef",
    "PartDef",
    "StepDef",
    "TaskDefinition",
    "build_scene",
    "demo_script",
    "get_task",
    "hand_state_at",
    "joint_value_at",
    "object_poses_at",
    "layout_sequence",
    "random_layout",
]
