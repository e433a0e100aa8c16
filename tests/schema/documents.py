"""A small valid skill document (plain JSON data) that schema tests perturb."""

from __future__ import annotations

import copy
from typing import Any

IDENTITY = {"position_m": [0.0, 0.0, 0.0], "quat_wxyz": [1.0, 0.0, 0.0, 0.0]}


def keyframe(t_s: float, step: str = "pick cup", **overrides: Any) -> dict[str, Any]:
    kf: dict[str, Any] = {
        "t_s": t_s,
        "frame_index": int(round(t_s * 15)),
        "step": step,
        "interaction": "motion",
        "T_robot_ee": {"position_m": [0.35, -0.2, 0.1], "quat_wxyz": [1.0, 0.0, 0.0, 0.0]},
        "reference_object": "cup",
        "T_object_ee": {"position_m": [-0.05, -0.2, 0.05], "quat_wxyz": [1.0, 0.0, 0.0, 0.0]},
        "object_poses": {"cup": {"position_m": [0.4, 0.0, 0.05], "quat_wxyz": [1.0, 0.0, 0.0, 0.0]}},
        "hand_angles_deg": [10.0] * 11,
        "motor_commands": [100, 100, 100, 100, 100, 100],
        "ik": None,
        "verification": None,
    }
    kf.update(overrides)
    return kf


def skill_document() -> dict[str, Any]:
    return copy.deepcopy(
        {
            "schema_version": "praxis.skill/1",
            "task": "hand_over",
            "steps": [{"name": "pick cup", "arm": "R"}, {"name": "place cup", "arm": "L"}],
            "provenance": {
                "recording": "demo.mcap",
                "recording_sha256": "0" * 64,
                "praxis_version": "0.1.0",
                "settings": {"seed": 0},
            },
            "robot": {
                "model": "unitree_g1_29dof_rev_1_0+revo2",
                "hand_limits": "unitree_retarget",
                "ee_frame": "{side}_ee",
            },
            "camera": {
                "frame_id": "camera_color_optical_frame",
                "intrinsics": {
                    "width": 640,
                    "height": 480,
                    "fx": 605.0,
                    "fy": 605.0,
                    "cx": 320.0,
                    "cy": 240.0,
                    "distortion_model": "plumb_bob",
                    "distortion": [0.0] * 5,
                },
                "T_robot_camera": IDENTITY,
            },
            "objects": [
                {
                    "name": "cup",
                    "perception": {
                        "kind": "aruco",
                        "markers": [
                            {
                                "dictionary": "DICT_4X4_50",
                                "marker_id": 3,
                                "size_m": 0.03,
                                "T_object_marker": IDENTITY,
                            }
                        ],
                    },
                },
            ],
            "arms": {"left": [], "right": [keyframe(0.0), keyframe(1.5)]},
        }
    )
