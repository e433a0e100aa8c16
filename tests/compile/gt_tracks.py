"""Test/benchmark utility: a copy of a recording plus recorded hand and object tracks.

The tracks come from the synthetic demo's ground truth (``/praxis/ground_truth/frame``: the in-view hands'
landmarks with their camera-frame points, every task object's ``T_camera_object``) or from given object
observations (e.g. ArUco's own output). The copy keeps every original message byte for byte (no image is
re-encoded), so ArUco on the copy sees exactly what it sees on the original.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from mcap.reader import make_reader
from mcap.writer import Writer

from praxis_cli.geometry import Side
from praxis_cli.perception.hands import TrackedHand
from praxis_cli.perception.hands.track_topic import JSON_SCHEMA as HAND_SCHEMA
from praxis_cli.perception.hands.track_topic import SCHEMA_NAME as HAND_SCHEMA_NAME
from praxis_cli.perception.hands.track_topic import encode_frame as encode_hands
from praxis_cli.perception.objects import ObjectObservations, TrackedObject
from praxis_cli.perception.objects.track_topic import JSON_SCHEMA as OBJECT_SCHEMA
from praxis_cli.perception.objects.track_topic import SCHEMA_NAME as OBJECT_SCHEMA_NAME
from praxis_cli.perception.objects.track_topic import encode_frame as encode_objects
from tests.compile.gt_hands import FRAME_TOPIC, _pose, read_ground_truth

HAND_TOPIC = "/praxis/hand_track"
OBJECT_TOPIC = "/praxis/object_track"


def tracked_hands(frame: dict) -> list[TrackedHand]:
    """The in-view hands of one ground-truth frame, with their camera-frame points."""
    return [TrackedHand(Side(h["side"]), 1.0, np.asarray(h["landmarks_px"]), np.asarray(h["landmarks_camera_m"]))
            for h in frame["hands"] if h["in_view"]]


def tracked_objects(frame: dict) -> list[TrackedObject]:
    """Every task object of one ground-truth frame at its true ``T_camera_object``."""
    return [TrackedObject(o["name"], _pose(o["T_camera_object"])) for o in frame["objects"]]


def objects_from_observations(obs: ObjectObservations, n_frames: int) -> list[list[TrackedObject]]:
    """Per frame, the objects an :class:`ObjectObservations` (e.g. the ArUco tracker's) saw there."""
    out: list[list[TrackedObject]] = [[] for _ in range(n_frames)]
    for name in sorted(obs.frames):
        for f, T in zip(obs.frames[name], obs.T_camera_object[name], strict=True):
            out[int(f)].append(TrackedObject(name, T))
    return out


def _json(payload: dict) -> bytes:
    import json

    return json.dumps(payload, sort_keys=True, separators=(",", ":")).encode()


def copy_with_tracks(src: Path, out: Path, hands: bool = True, objects: bool | Sequence[list] = True) -> int:
    """Copy ``src`` to ``out`` adding a hand track (``HAND_TOPIC``) and an object track (``OBJECT_TOPIC``).

    Args:
        src: A synthetic demo (with ``/praxis/ground_truth/frame``).
        out: The copy.
        hands: Add the ground-truth hand track.
        objects: True: the ground-truth object track; a sequence: per frame, the ``TrackedObject`` list to
            write (e.g. :func:`objects_from_observations`); False: none.

    Returns:
        The number of track messages written per topic (one per ground-truth frame).
    """
    import json

    truth = read_ground_truth(src)["frames"]
    with open(src, "rb") as f_in, open(out, "wb") as f_out:
        reader = make_reader(f_in)
        writer = Writer(f_out)
        writer.start(reader.get_header().profile, "praxis tests gt_tracks")
        schemas, channels = {}, {}
        hand_ch = _json_channel(writer, HAND_TOPIC, HAND_SCHEMA_NAME, HAND_SCHEMA) if hands else None
        with_objects = objects is not False
        obj_ch = _json_channel(writer, OBJECT_TOPIC, OBJECT_SCHEMA_NAME, OBJECT_SCHEMA) if with_objects else None
        k = 0
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            if schema is not None and schema.id not in schemas:
                schemas[schema.id] = writer.register_schema(schema.name, schema.encoding, schema.data)
            if channel.id not in channels:
                channels[channel.id] = writer.register_channel(
                    channel.topic, channel.message_encoding, schemas.get(channel.schema_id, 0), channel.metadata)
            writer.add_message(channels[channel.id], message.log_time, message.data, message.publish_time,
                               message.sequence)
            if channel.topic != FRAME_TOPIC:
                continue
            gt = json.loads(message.data)
            if hand_ch is not None:
                writer.add_message(hand_ch, message.log_time, _json(encode_hands(gt["t_ns"], tracked_hands(gt))),
                                   message.log_time)
            if obj_ch is not None:
                objs = tracked_objects(gt) if objects is True else objects[k]
                writer.add_message(obj_ch, message.log_time, _json(encode_objects(gt["t_ns"], objs)), message.log_time)
            k += 1
        writer.finish()
    assert k == len(truth)
    return k


def _json_channel(writer: Writer, topic: str, name: str, schema: dict) -> int:
    schema_id = writer.register_schema(name, "jsonschema", _json(schema))
    return writer.register_channel(topic, "json", schema_id, {})
