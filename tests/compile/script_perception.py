"""Test/benchmark utility: a compile ``Perception`` sampled straight from a task's scripted demonstration.

No images are rendered: the hands are the script's wrist poses and finger angles seen from the synth
camera (``praxis_cli.tasks.T_ROBOT_CAMERA``; detected where the wrist is in the image, valid in every
frame), the objects the script's poses at every frame. It isolates
the geometry of compile (events, keyframes, steps, verification) from perception.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.compile.perceive import DEPTH_CELL_PX, Perception
from praxis_cli.geometry import Side
from praxis_cli.perception.hands.track import HandTrack
from praxis_cli.perception.objects import ObjectObservations
from praxis_cli.recording.types import Intrinsics


def _in_image(p_camera: np.ndarray, width: int = 640, height: int = 480, f: float = 605.0) -> np.ndarray:
    """(N,) whether each camera-frame point (N, 3) [m] projects into the synth image."""
    z = np.maximum(p_camera[:, 2], 1e-6)
    u, v = f * p_camera[:, 0] / z + width / 2, f * p_camera[:, 1] / z + height / 2
    return (p_camera[:, 2] > 0.05) & (u >= 0) & (u < width) & (v >= 0) & (v < height)


def script_perception(task_name: str, fps: float = 15.0, speed: float = 1.0) -> tuple[Perception, object]:
    """The perception of the scripted demo of ``task_name`` at ``fps``, and the script (ground truth)."""
    from praxis_cli.tasks import T_ROBOT_CAMERA, demo_script, get_task, hand_state_at, object_poses_at

    task = get_task(task_name)
    layout = task.default_layout()
    script = demo_script(task, layout, speed=speed)
    n = int(np.floor(script.duration_s * fps + 1e-9)) + 1
    t = np.arange(n) / fps
    T_camera_robot = T_ROBOT_CAMERA.inverse().as_matrix()
    hands = {}
    for side, waypoints in script.hands.items():
        states = [hand_state_at(waypoints, float(ti)) for ti in t]
        T = np.stack([T_camera_robot @ s[0].as_matrix() for s in states])
        seen = _in_image(T[:, :3, 3])
        hands[Side(side)] = HandTrack(
            Side(side),
            t,
            np.arange(n),
            seen,
            np.ones(n, dtype=bool),
            T,
            np.zeros((n, 21, 3)),
            np.stack([s[1] for s in states]),
            seen.astype(float),
            np.zeros(20),
        )
    names = [o.name for o in task.objects]
    poses = [object_poses_at(script, layout, float(ti)) for ti in t]
    objects = ObjectObservations(
        {k: np.arange(n) for k in names},
        {k: np.stack([T_camera_robot @ p[k].as_matrix() for p in poses]) for k in names},
    )
    intr = Intrinsics(640, 480, 605.0, 605.0, 320.0, 240.0)
    depth = np.ones((n, 480 // DEPTH_CELL_PX, 640 // DEPTH_CELL_PX), dtype=bool)
    perception = Perception(hands, objects, depth, n, T_ROBOT_CAMERA.as_matrix(), intr, intr.frame_id)
    return perception, script
