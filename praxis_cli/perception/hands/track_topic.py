"""The recorded hand-track topic: hands from another tracker stored in the recording (docs/HANDS.md).

One JSON message (MCAP ``json`` encoding, schema ``praxis.HandTrackFrame``) per color frame, logged at the
color frame's stamp, holding every hand seen in that frame (an empty list when none):

    {"t_ns": 1700000000000000000,
     "hands": [{"side": "right", "score": 0.93,
                "landmarks_px": [[u, v], ... 21],                  # MediaPipe order, [px]
                "landmarks_camera_m": [[x, y, z], ... 21] | null,  # optional, color optical frame [m]
                "world_landmarks_m": [[x, y, z], ... 21] | null}]} # optional, hand shape, any frame [m]
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from praxis_cli.errors import InvalidInputError, RecordingError
from praxis_cli.geometry import Side
from praxis_cli.perception.hands.track import DEFAULT_HAND_TRACK_TOPIC, read_only

SCHEMA_NAME = "praxis.HandTrackFrame"
_POINTS = {
    "type": "array",
    "minItems": 21,
    "maxItems": 21,
    "items": {"type": "array", "items": {"type": "number"}},
}
_NULLABLE_POINTS = {"anyOf": [_POINTS, {"type": "null"}]}
JSON_SCHEMA: dict[str, Any] = {
    "title": SCHEMA_NAME,
    "type": "object",
    "required": ["t_ns", "hands"],
    "properties": {
        "t_ns": {"type": "integer"},
        "hands": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["side", "score", "landmarks_px"],
                "properties": {
                    "side": {"enum": ["left", "right"]},
                    "score": {"type": "number", "minimum": 0, "maximum": 1},
                    "landmarks_px": _POINTS,
                    "landmarks_camera_m": _NULLABLE_POINTS,
                    "world_landmarks_m": _NULLABLE_POINTS,
                },
            },
        },
    },
}


@dataclass(frozen=True)
class TrackedHand:
    """One hand of one hand-track message.

    Attributes:
        side: The tracker's side label (a vote only: sides are re-decided over the clip).
        score: Tracker confidence, 0..1.
        landmarks_px: (21, 2) [px].
        landmarks_camera_m: (21, 3) color optical frame points [m], or None.
        world_landmarks_m: (21, 3) the hand's metric shape in any frame [m], or None.
    """

    side: Side
    score: float
    landmarks_px: np.ndarray
    landmarks_camera_m: np.ndarray | None = None
    world_landmarks_m: np.ndarray | None = None


def _points(value: Any, columns: int, where: str) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (21, columns) or not np.all(np.isfinite(array)):
        raise InvalidInputError(
            f"hand-track {where} has shape {array.shape}; expected 21 x {columns} finite numbers"
        )
    return read_only(array)


def encode_frame(t_ns: int, hands: Sequence[TrackedHand]) -> dict[str, Any]:
    """The JSON payload of one hand-track message."""

    def points(a: np.ndarray | None) -> list | None:
        return None if a is None else np.round(np.asarray(a, dtype=np.float64), 6).tolist()

    return {
        "t_ns": int(t_ns),
        "hands": [
            {
                "side": Side(h.side).value,
                "score": round(float(h.score), 6),
                "landmarks_px": points(h.landmarks_px),
                "landmarks_camera_m": points(h.landmarks_camera_m),
                "world_landmarks_m": points(h.world_landmarks_m),
            }
            for h in hands
        ],
    }


def decode_frame(payload: dict[str, Any]) -> tuple[int, list[TrackedHand]]:
    """``(t_ns, hands)`` of one hand-track message payload.

    Raises:
        InvalidInputError: A field is missing or malformed.
    """
    try:
        t_ns, hands = int(payload["t_ns"]), []
        for k, h in enumerate(payload["hands"]):
            where = f"message t_ns={t_ns} hand {k}"
            camera, world = h.get("landmarks_camera_m"), h.get("world_landmarks_m")
            hands.append(
                TrackedHand(
                    Side(h["side"]),
                    float(h["score"]),
                    _points(h["landmarks_px"], 2, where + " landmarks_px"),
                    None if camera is None else _points(camera, 3, where + " landmarks_camera_m"),
                    None if world is None else _points(world, 3, where + " world_landmarks_m"),
                )
            )
    except (KeyError, TypeError, ValueError) as err:
        if isinstance(err, InvalidInputError):
            raise
        raise InvalidInputError(
            f"hand-track message is malformed ({type(err).__name__}: {err}); expected the "
            f"{SCHEMA_NAME} fields of docs/HANDS.md"
        ) from None
    return t_ns, hands


def write_hand_track(
    writer: Any, t_ns: int, hands: Sequence[TrackedHand], topic: str = DEFAULT_HAND_TRACK_TOPIC
) -> None:
    """Write one hand-track message (one per color frame) with a ``RecordingWriter``."""
    writer.write_json(topic, t_ns, encode_frame(t_ns, hands), SCHEMA_NAME, JSON_SCHEMA)


def read_hand_track(
    path: str | Path, topic: str = DEFAULT_HAND_TRACK_TOPIC
) -> Iterator[tuple[int, list[TrackedHand]]]:
    """Stream ``(t_ns, hands)`` of a recording's hand-track topic in log-time order.

    Raises:
        UnknownNameError: The topic is not in the recording (the topics are listed).
        RecordingError: A message is not JSON.
    """
    from praxis_cli.errors import UnknownNameError
    from praxis_cli.recording.source import open_source

    source = open_source(path)
    if topic not in source.topics:
        raise UnknownNameError("hand-track topic", topic, source.topics)
    for _, _, message in source.messages([topic]):
        try:
            payload = json.loads(message.data)
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise RecordingError(
                f"hand-track message at {message.log_time} ns on {topic} is not JSON ({err})"
            ) from None
        yield decode_frame(payload)
