"""Ground-truth messages of a synthetic recording, on ``/praxis/ground_truth/*`` (JSON + JSON Schema).

Compile never reads these topics; benchmarks do. Every pose is ``{"xyz": [m], "wxyz": [..]}`` (w >= 0),
``T_a_b`` mapping points of b into a. Frames: ``camera`` = colour optical frame (x right, y down,
z forward), ``robot`` = G1 pelvis. docs/SYNTH.md documents every field.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.synth.camera import project
from praxis_cli.synth.frames import FrameState
from praxis_cli.synth.hand_bodies import quat_wxyz_from_matrix
from praxis_cli.synth.hand_skeleton import HandModel, pose_hand

FRAME_TOPIC = "/praxis/ground_truth/frame"
EVENTS_TOPIC = "/praxis/ground_truth/events"
STEPS_TOPIC = "/praxis/ground_truth/steps"
_DIGITS = 6
MAX_OCCLUDED = 2
"""A hand in the image with at most this many landmarks hidden behind objects counts as fully visible."""

_POSE = {
    "type": "object",
    "required": ["xyz", "wxyz"],
    "properties": {
        "xyz": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
        "wxyz": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4},
    },
}
_POINTS = {"type": "array", "items": {"type": "array", "items": {"type": "number"}}}
_HAND = {
    "type": "object",
    "required": ["side", "landmarks_camera_m", "landmarks_px", "in_view", "occluded_landmarks", "fully_visible",
                 "T_camera_wrist", "T_robot_wrist", "finger_angles_deg", "holding"],
    "properties": {
        "side": {"enum": ["left", "right"]},
        "landmarks_camera_m": {**_POINTS, "minItems": 21, "maxItems": 21},
        "landmarks_px": {**_POINTS, "minItems": 21, "maxItems": 21},
        "in_view": {"type": "boolean"},
        "occluded_landmarks": {"type": "integer", "minimum": 0, "maximum": 21},
        "fully_visible": {"type": "boolean"},
        "T_camera_wrist": _POSE,
        "T_robot_wrist": _POSE,
        "finger_angles_deg": {"type": "array", "items": {"type": "number"}, "minItems": 11, "maxItems": 11},
        "holding": {"type": ["string", "null"]},
    },
}
FRAME_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "praxis.synth.GroundTruthFrame",
    "type": "object",
    "required": ["t_ns", "frame", "t_s", "step", "hands", "objects", "joints"],
    "properties": {
        "t_ns": {"type": "integer"},
        "frame": {"type": "integer"},
        "t_s": {"type": "number"},
        "step": {"type": ["string", "null"]},
        "hands": {"type": "array", "items": _HAND},
        "objects": {"type": "array", "items": {
            "type": "object", "required": ["name", "T_robot_object", "T_camera_object"],
            "properties": {"name": {"type": "string"}, "T_robot_object": _POSE, "T_camera_object": _POSE}}},
        "joints": {"type": "object", "additionalProperties": {"type": "number"}},
    },
}
EVENT_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "praxis.synth.GroundTruthEvent",
    "type": "object",
    "required": ["t_ns", "t_s", "kind", "side", "object"],
    "properties": {"t_ns": {"type": "integer"}, "t_s": {"type": "number"}, "kind": {"enum": ["contact", "release"]},
                   "side": {"enum": ["left", "right"]}, "object": {"type": "string"}},
}
STEP_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "praxis.synth.GroundTruthStep",
    "type": "object",
    "required": ["index", "name", "arm", "t_start_ns", "t_end_ns", "t_start_s", "t_end_s"],
    "properties": {"index": {"type": "integer"}, "name": {"type": "string"}, "arm": {"enum": ["L", "R", "both"]},
                   "t_start_ns": {"type": "integer"}, "t_end_ns": {"type": "integer"},
                   "t_start_s": {"type": "number"}, "t_end_s": {"type": "number"}},
}


def pose_json(T: np.ndarray) -> dict:
    """``{"xyz", "wxyz"}`` of a (4, 4) pose, rounded to 1e-6."""
    return {"xyz": _round(T[:3, 3]), "wxyz": _round(quat_wxyz_from_matrix(T[:3, :3]))}


def _round(values) -> list:
    return np.round(np.asarray(values, dtype=np.float64), _DIGITS).tolist()


def frame_message(state: FrameState, model: HandModel, T_robot_camera: np.ndarray, intrinsics,
                  owner_image: np.ndarray | None = None) -> dict:
    """The ground-truth message of one frame (schema :data:`FRAME_SCHEMA`).

    Args:
        state: The scripted scene at this frame.
        model: Hand bone lengths.
        T_robot_camera: (4, 4) optical frame in the robot frame [m].
        intrinsics: Colour intrinsics.
        owner_image: (H, W) hand index per pixel (sides in left, right order among those present; -1 =
            no hand), from the renderer's segmentation pass; None leaves ``occluded_landmarks`` at 0.
    """
    T_camera_robot = np.linalg.inv(T_robot_camera)
    hands = []
    for k, (side, hand) in enumerate(sorted(state.hands.items(), key=lambda kv: kv[0].value)):
        points_robot = pose_hand(model, side, hand.T_robot_wrist, hand.angles_deg)
        points_camera = points_robot @ T_camera_robot[:3, :3].T + T_camera_robot[:3, 3]
        pixels = project(points_camera, intrinsics)
        in_view = hand_in_view(points_camera, pixels, intrinsics)
        occluded = occluded_landmarks(pixels, owner_image, k) if in_view and owner_image is not None else 0
        hands.append({
            "side": side.value,
            "landmarks_camera_m": _round(points_camera),
            "landmarks_px": np.round(pixels, 3).tolist(),
            "in_view": bool(in_view),
            "occluded_landmarks": int(occluded),
            "fully_visible": bool(in_view and occluded <= MAX_OCCLUDED),
            "T_camera_wrist": pose_json(T_camera_robot @ hand.T_robot_wrist),
            "T_robot_wrist": pose_json(hand.T_robot_wrist),
            "finger_angles_deg": _round(hand.angles_deg),
            "holding": hand.holding,
        })
    objects = [{"name": name, "T_robot_object": pose_json(T), "T_camera_object": pose_json(T_camera_robot @ T)}
               for name, T in sorted(state.objects.items())]
    joints = {k: round(v, _DIGITS) for k, v in sorted(state.joints.items())}
    return {"t_ns": state.t_ns, "frame": state.index, "t_s": round(state.t_s, 9), "step": state.step,
            "hands": hands, "objects": objects, "joints": joints}


def occluded_landmarks(pixels: np.ndarray, owner_image: np.ndarray, hand_index: int) -> int:
    """How many landmarks fall on a pixel where something other than this hand is seen (an object in front)."""
    height, width = owner_image.shape
    u = np.clip(np.floor(pixels[:, 0]).astype(int), 0, width - 1)
    v = np.clip(np.floor(pixels[:, 1]).astype(int), 0, height - 1)
    patches = [owner_image[max(b - 1, 0) : b + 2, max(a - 1, 0) : a + 2] for a, b in zip(u, v, strict=True)]
    return int(sum(not np.any(patch == hand_index) for patch in patches))


def hand_in_view(points_camera: np.ndarray, pixels: np.ndarray, intrinsics, margin_px: float = 2.0) -> bool:
    """Whether all 21 landmarks are in front of the camera and inside the image (``margin_px`` [px])."""
    inside = (pixels[:, 0] >= margin_px) & (pixels[:, 0] <= intrinsics.width - margin_px)
    inside &= (pixels[:, 1] >= margin_px) & (pixels[:, 1] <= intrinsics.height - margin_px)
    return bool(np.all(points_camera[:, 2] > 0.05) and np.all(inside))


def event_message(event, start_ns: int) -> dict:
    """One contact/release event (schema :data:`EVENT_SCHEMA`), time-stamped from ``start_ns`` [ns]."""
    side = getattr(event.side, "value", event.side)
    return {"t_ns": start_ns + round(event.t_s * 1e9), "t_s": round(event.t_s, 9), "kind": event.kind,
            "side": side, "object": event.object}


def step_message(index: int, step, arm: str, start_ns: int) -> dict:
    """One step boundary (schema :data:`STEP_SCHEMA`) from a ``(t_start_s, t_end_s, name)`` tuple."""
    t0, t1, name = step
    return {"index": index, "name": name, "arm": arm, "t_start_ns": start_ns + round(t0 * 1e9),
            "t_end_ns": start_ns + round(t1 * 1e9), "t_start_s": round(t0, 9), "t_end_s": round(t1, 9)}
