"""Decoded ROS 2 (CDR) and Foxglove (protobuf) messages to the package's own value types.

Decoding itself is done by mcap-ros2-support and mcap-protobuf-support; this module only knows which
schema names carry images, calibrations and transforms, and where their fields are.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from mcap.records import Channel, Schema

from praxis_cli.errors import RecordingError
from praxis_cli.recording import msgdefs
from praxis_cli.recording._pose import matrix_from_quat_translation
from praxis_cli.recording.images import ImagePayload
from praxis_cli.recording.types import Intrinsics, StaticTransform

RAW_IMAGE = "raw_image"
COMPRESSED_IMAGE = "compressed_image"
CAMERA_INFO = "camera_info"
TRANSFORMS = "transforms"

SCHEMA_KINDS = {
    msgdefs.IMAGE: RAW_IMAGE,
    msgdefs.COMPRESSED_IMAGE: COMPRESSED_IMAGE,
    msgdefs.CAMERA_INFO: CAMERA_INFO,
    msgdefs.TF_MESSAGE: TRANSFORMS,
    "foxglove.RawImage": RAW_IMAGE,
    "foxglove.CompressedImage": COMPRESSED_IMAGE,
    "foxglove.CameraCalibration": CAMERA_INFO,
    "foxglove.FrameTransform": TRANSFORMS,
    "foxglove.FrameTransforms": TRANSFORMS,
}


def schema_kind(schema: Schema | None) -> str | None:
    """``raw_image``, ``compressed_image``, ``camera_info``, ``transforms`` or None for other schemas."""
    return None if schema is None else SCHEMA_KINDS.get(schema.name)


class Decoders:
    """Per-channel decoder functions (bytes -> message object), built once per schema."""

    def __init__(self) -> None:
        from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoders
        from mcap_ros2.decoder import DecoderFactory as Ros2Decoders

        self._factories = (Ros2Decoders(), ProtobufDecoders())
        self._by_channel: dict[int, Callable[[bytes], Any]] = {}

    def decode(self, schema: Schema | None, channel: Channel, data: bytes) -> Any:
        """Decode one message of ``channel``.

        Raises:
            RecordingError: No decoder for the channel's encoding, or the bytes do not decode.
        """
        decoder = self._by_channel.get(channel.id) or self._build(schema, channel)
        try:
            return decoder(data)
        except Exception as err:  # noqa: BLE001 - any codec failure is bad input
            raise RecordingError(
                f"message on {channel.topic} does not decode as {schema.name if schema else '?'} "
                f"({channel.message_encoding}): {err}"
            ) from None

    def _build(self, schema: Schema | None, channel: Channel) -> Callable[[bytes], Any]:
        for factory in self._factories:
            decoder = factory.decoder_for(channel.message_encoding, schema)
            if decoder is not None:
                self._by_channel[channel.id] = decoder
                return decoder
        name = schema.name if schema else "no schema"
        raise RecordingError(
            f"cannot decode {channel.topic} ({name}, message encoding {channel.message_encoding!r}); "
            "expected cdr with a ros2msg schema or protobuf"
        )


def _stamp_ns(message: Any) -> int:
    if hasattr(message, "header"):
        return int(message.header.stamp.sec) * 1_000_000_000 + int(message.header.stamp.nanosec)
    return int(message.timestamp.seconds) * 1_000_000_000 + int(message.timestamp.nanos)


def _frame_id(message: Any) -> str:
    return str(message.header.frame_id if hasattr(message, "header") else message.frame_id)


def to_image(topic: str, kind: str, message: Any, log_time_ns: int) -> ImagePayload:
    """The :class:`ImagePayload` of a decoded Image/RawImage (``raw_image``) or CompressedImage."""
    stamp = _stamp_ns(message) or log_time_ns
    if kind == COMPRESSED_IMAGE:
        return ImagePayload(
            topic, stamp, _frame_id(message), True, str(message.format), 0, 0, 0, False, bytes(message.data)
        )
    big_endian = bool(getattr(message, "is_bigendian", 0))
    return ImagePayload(
        topic,
        stamp,
        _frame_id(message),
        False,
        str(message.encoding),
        int(message.width),
        int(message.height),
        int(message.step),
        big_endian,
        bytes(message.data),
    )


def to_intrinsics(topic: str, message: Any) -> Intrinsics:
    """The :class:`Intrinsics` of a decoded CameraInfo or CameraCalibration.

    Raises:
        RecordingError: The camera matrix K is missing or has a zero focal length.
    """
    k = np.asarray(message.k if hasattr(message, "k") else message.K, dtype=np.float64)
    d = message.d if hasattr(message, "d") else message.D
    if k.shape != (9,) or k[0] <= 0 or k[4] <= 0:
        raise RecordingError(f"camera info on {topic} has K={k.tolist()}; expected 9 values with fx, fy > 0")
    return Intrinsics(
        width=int(message.width),
        height=int(message.height),
        fx=float(k[0]),
        fy=float(k[4]),
        cx=float(k[2]),
        cy=float(k[5]),
        distortion_model=str(message.distortion_model),
        distortion=tuple(float(x) for x in d),
        frame_id=_frame_id(message),
    )


def to_transforms(message: Any) -> list[StaticTransform]:
    """The edges of a decoded TFMessage, FrameTransform or FrameTransforms (ROS xyzw -> wxyz here)."""
    if hasattr(message, "transforms"):
        return [_edge(t) for t in message.transforms]
    return [_edge(message)]


def _edge(transform: Any) -> StaticTransform:
    if hasattr(transform, "header"):  # geometry_msgs/TransformStamped
        parent, child = transform.header.frame_id, transform.child_frame_id
        translation, rotation = transform.transform.translation, transform.transform.rotation
    else:  # foxglove.FrameTransform
        parent, child = transform.parent_frame_id, transform.child_frame_id
        translation, rotation = transform.translation, transform.rotation
    q_wxyz = np.array([rotation.w, rotation.x, rotation.y, rotation.z])
    if not np.linalg.norm(q_wxyz) > 0:
        raise RecordingError(
            f"transform {parent} -> {child} has a zero quaternion; expected a unit quaternion"
        )
    xyz = np.array([translation.x, translation.y, translation.z])
    return StaticTransform(
        str(parent).lstrip("/"), str(child).lstrip("/"), matrix_from_quat_translation(q_wxyz, xyz)
    )
