"""The recorded object-track topic: object poses from another tracker stored in the recording (docs/RECORDINGS.md).

The object analogue of the recorded hand track: FoundationPose run offline, a mocap system, or ArUco run
once. One JSON message (MCAP ``json`` encoding, schema ``praxis.ObjectTrackFrame``) per color frame, logged at
the color frame's stamp, in frame order, holding every task object seen in that frame (an empty list when
none); message k belongs to color frame k:

    {"t_ns": 1700000000000000000,
     "objects": [{"name": "cup", "score": 0.97,
                  "T_camera_object": {"xyz": [x, y, z], "wxyz": [w, x, y, z]}}]}  # color optical frame [m]
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from praxis_cli.errors import InvalidInputError, RecordingError, UnknownNameError
from praxis_cli.geometry import SE3
from praxis_cli.perception.objects.tracker import ObjectObservations

SCHEMA_NAME = "praxis.ObjectTrackFrame"
DEFAULT_OBJECT_TRACK_TOPIC = "/praxis/object_track"
_VECTOR = {"type": "array", "items": {"type": "number"}}
JSON_SCHEMA: dict[str, Any] = {
    "title": SCHEMA_NAME,
    "type": "object",
    "required": ["t_ns", "objects"],
    "properties": {
        "t_ns": {"type": "integer"},
        "objects": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["name", "T_camera_object"],
                "properties": {
                    "name": {"type": "string"},
                    "score": {"type": "number", "minimum": 0, "maximum": 1},
                    "T_camera_object": {
                        "type": "object",
                        "required": ["xyz", "wxyz"],
                        "properties": {
                            "xyz": {**_VECTOR, "minItems": 3, "maxItems": 3},
                            "wxyz": {**_VECTOR, "minItems": 4, "maxItems": 4},
                        },
                    },
                },
            },
        },
    },
}


@dataclass(frozen=True)
class TrackedObject:
    """One object of one object-track message.

    Attributes:
        name: Task object name (``tasks`` object list).
        T_camera_object: (4, 4) object frame in the color optical frame [m].
        score: Tracker confidence, 0..1 (recorded; compile uses every pose given).
    """

    name: str
    T_camera_object: np.ndarray
    score: float = 1.0


def encode_frame(t_ns: int, objects: Sequence[TrackedObject]) -> dict[str, Any]:
    """The JSON payload of one object-track message (full float precision: a round trip is exact to 1e-15)."""

    def pose(T: np.ndarray) -> dict[str, list[float]]:
        se3 = SE3.from_matrix(np.asarray(T, dtype=np.float64))
        return {"xyz": [float(v) for v in se3.translation], "wxyz": [float(v) for v in se3.rotation.as_quat_wxyz()]}

    return {"t_ns": int(t_ns), "objects": [
        {"name": o.name, "score": float(o.score), "T_camera_object": pose(o.T_camera_object)} for o in objects]}


def _pose(value: dict[str, Any], where: str) -> np.ndarray:
    xyz, wxyz = np.asarray(value["xyz"], dtype=np.float64), np.asarray(value["wxyz"], dtype=np.float64)
    norm = float(np.linalg.norm(wxyz)) if wxyz.shape == (4,) else 0.0
    if xyz.shape != (3,) or not np.all(np.isfinite(xyz)) or not np.isfinite(norm) or norm < 1e-9:
        raise InvalidInputError(
            f"object-track {where} T_camera_object has xyz {xyz.tolist()} and wxyz {wxyz.tolist()}; "
            "expected 3 finite numbers [m] and a non-zero quaternion w, x, y, z")
    return SE3.from_quat_wxyz_xyz(wxyz / norm, xyz).as_matrix()


def decode_frame(payload: dict[str, Any]) -> tuple[int, list[TrackedObject]]:
    """``(t_ns, objects)`` of one object-track message payload.

    Raises:
        InvalidInputError: A field is missing or malformed.
    """
    try:
        t_ns = int(payload["t_ns"])
        objects = [TrackedObject(str(o["name"]), _pose(o["T_camera_object"], f"message t_ns={t_ns} object {k}"),
                                 float(o.get("score", 1.0)))
                   for k, o in enumerate(payload["objects"])]
    except InvalidInputError:
        raise
    except (KeyError, TypeError, ValueError, AttributeError) as err:
        raise InvalidInputError(
            f"object-track message is malformed ({type(err).__name__}: {err}); expected the "
            f"{SCHEMA_NAME} fields of docs/RECORDINGS.md") from None
    return t_ns, objects


def write_object_track(writer: Any, t_ns: int, objects: Sequence[TrackedObject],
                       topic: str = DEFAULT_OBJECT_TRACK_TOPIC) -> None:
    """Write one object-track message (one per color frame) with a ``RecordingWriter``."""
    writer.write_json(topic, t_ns, encode_frame(t_ns, objects), SCHEMA_NAME, JSON_SCHEMA)


def read_object_track(path: str | Path, topic: str = DEFAULT_OBJECT_TRACK_TOPIC) -> Iterator[tuple[int, list]]:
    """Stream ``(t_ns, [TrackedObject])`` of a recording's object-track topic in log-time order.

    Raises:
        UnknownNameError: The topic is not in the recording (the topics are listed).
        RecordingError: A message is not JSON.
        InvalidInputError: A message is malformed.
    """
    from praxis_cli.recording.source import open_source

    source = open_source(path)
    if topic not in source.topics:
        raise UnknownNameError("object-track topic", topic, source.topics)
    for _, _, message in source.messages([topic]):
        try:
            payload = json.loads(message.data)
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise RecordingError(
                f"object-track message at {message.log_time} ns on {topic} is not JSON ({err})") from None
        yield decode_frame(payload)


def observations_from_track(messages: Iterable[tuple[int, Sequence[TrackedObject]]], names: Iterable[str],
                            topic: str) -> ObjectObservations:
    """Per-object observations of the track's messages (message k = frame k), like the ArUco tracker's.

    Args:
        messages: ``(t_ns, objects)`` per color frame, in frame order.
        names: The task's object names; any other name is an error.
        topic: The topic read (for the messages).

    Raises:
        InvalidInputError: The topic holds no messages.
        UnknownNameError: A message names an object the task does not have.
    """
    valid, seen, counts = set(names), {}, []
    for frame, (_, objects) in enumerate(messages):
        for o in objects:
            if o.name not in valid:
                raise UnknownNameError(f"object (frame {frame} of object-track topic {topic})", o.name, valid)
            seen.setdefault(o.name, {})[frame] = o.T_camera_object  # a repeated name: the last pose wins
        counts.append(len(objects))
    if not counts:
        raise InvalidInputError(f"object-track topic {topic} holds no messages; expected one per color frame")
    frames = {k: np.array(sorted(v), dtype=int) for k, v in sorted(seen.items())}
    poses = {k: np.stack([seen[k][f] for f in frames[k]]) for k in frames}
    return ObjectObservations(frames, poses, np.array(counts, dtype=int), source=f"object-track topic {topic}")


def read_object_observations(path: str | Path, topic: str, names: Iterable[str]) -> ObjectObservations:
    """:func:`observations_from_track` of :func:`read_object_track` (see both for the errors)."""
    return observations_from_track(read_object_track(path, topic), names, topic)


__all__ = [
    "DEFAULT_OBJECT_TRACK_TOPIC",
    "JSON_SCHEMA",
    "SCHEMA_NAME",
    "TrackedObject",
    "decode_frame",
    "encode_frame",
    "observations_from_track",
    "read_object_observations",
    "read_object_track",
    "write_object_track",
]
