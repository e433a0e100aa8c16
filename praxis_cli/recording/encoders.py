"""Message encoders for the writer: one per profile, same small interface.

An encoder registers its schemas and channels on an ``mcap.writer.Writer`` and turns praxis values into
message bytes: ROS 2 CDR (via mcap-ros2-support's dynamic serializer and the msgdefs in
:mod:`praxis_cli.recording.msgdefs`) or Foxglove protobuf (foxglove-schemas-protobuf).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from mcap.writer import Writer

from praxis_cli.recording import msgdefs
from praxis_cli.recording._pose import quat_wxyz_from_rotation
from praxis_cli.recording.types import Intrinsics, StaticTransform


def _split_ns(t_ns: int) -> tuple[int, int]:
    return t_ns // 1_000_000_000, t_ns % 1_000_000_000


def _row_bytes(pixels: np.ndarray) -> int:
    """Bytes per unpadded row of an (H, W[, C]) image."""
    return int(pixels.shape[1] * pixels.itemsize * (pixels.shape[2] if pixels.ndim == 3 else 1))


def camera_info_fields(intrinsics: Intrinsics) -> dict[str, Any]:
    """K, R, P, D as realsense2_camera fills them: R identity, P = [K | 0], plumb_bob with 5 coefficients."""
    k = [intrinsics.fx, 0.0, intrinsics.cx, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0, 1.0]
    p = [intrinsics.fx, 0.0, intrinsics.cx, 0.0, 0.0, intrinsics.fy, intrinsics.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    return {"k": k, "r": r, "p": p, "d": [float(x) for x in intrinsics.distortion]}


class Ros2Encoder:
    """ROS 2 profile: ``cdr`` messages, ``ros2msg`` schemas, rosbag2's ``offered_qos_profiles`` metadata."""

    profile = "ros2"

    def __init__(self, writer: Writer) -> None:
        from mcap_ros2._dynamic import serialize_dynamic  # the serializer mcap_ros2.writer.Writer uses

        self._writer = writer
        self._schemas: dict[str, tuple[int, Callable[[Any], bytes]]] = {}
        for name in (msgdefs.IMAGE, msgdefs.COMPRESSED_IMAGE, msgdefs.CAMERA_INFO, msgdefs.TF_MESSAGE):
            text = msgdefs.msgdef(name)
            schema_id = writer.register_schema(name, "ros2msg", text.encode())
            self._schemas[name] = (schema_id, serialize_dynamic(name, text)[name])

    def channel(self, topic: str, schema_name: str) -> int:
        """Register ``topic`` with its rosbag2 QoS metadata; returns the channel id."""
        qos = msgdefs.offered_qos_profiles(transient_local=topic.endswith("tf_static"))
        schema_id = self._schemas[schema_name][0]
        return self._writer.register_channel(topic, "cdr", schema_id, {"offered_qos_profiles": qos})

    def _encode(self, schema_name: str, message: dict[str, Any]) -> bytes:
        return self._schemas[schema_name][1](message)

    @staticmethod
    def _header(t_ns: int, frame_id: str) -> dict[str, Any]:
        sec, nanosec = _split_ns(t_ns)
        return {"stamp": {"sec": sec, "nanosec": nanosec}, "frame_id": frame_id}

    def raw_image(self, t_ns: int, frame_id: str, pixels: np.ndarray, encoding: str) -> bytes:
        """A sensor_msgs/Image of (H, W[, C]) ``pixels`` (little-endian, unpadded rows)."""
        height, width = pixels.shape[:2]
        message = {
            "header": self._header(t_ns, frame_id),
            "height": height,
            "width": width,
            "encoding": encoding,
            "is_bigendian": 0,
            "step": _row_bytes(pixels),
            "data": np.ascontiguousarray(pixels).tobytes(),
        }
        return self._encode(msgdefs.IMAGE, message)

    def compressed_image(self, t_ns: int, frame_id: str, data: bytes, image_format: str) -> bytes:
        """A sensor_msgs/CompressedImage."""
        message = {"header": self._header(t_ns, frame_id), "format": image_format, "data": data}
        return self._encode(msgdefs.COMPRESSED_IMAGE, message)

    def camera_info(self, t_ns: int, intrinsics: Intrinsics) -> bytes:
        """A sensor_msgs/CameraInfo as realsense2_camera publishes it."""
        message = {
            "header": self._header(t_ns, intrinsics.frame_id),
            "height": intrinsics.height,
            "width": intrinsics.width,
            "distortion_model": intrinsics.distortion_model,
            "binning_x": 0,
            "binning_y": 0,
            "roi": {"x_offset": 0, "y_offset": 0, "height": 0, "width": 0, "do_rectify": False},
            **camera_info_fields(intrinsics),
        }
        return self._encode(msgdefs.CAMERA_INFO, message)

    def transforms(self, t_ns: int, edges: Sequence[StaticTransform]) -> list[bytes]:
        """One tf2_msgs/TFMessage holding every edge (quaternions converted to ROS's xyzw)."""
        stamped = []
        for edge in edges:
            w, x, y, z = quat_wxyz_from_rotation(edge.T_parent_child[:3, :3])
            tx, ty, tz = (float(v) for v in edge.T_parent_child[:3, 3])
            stamped.append(
                {
                    "header": self._header(t_ns, edge.parent),
                    "child_frame_id": edge.child,
                    "transform": {
                        "translation": {"x": tx, "y": ty, "z": tz},
                        "rotation": {"x": x, "y": y, "z": z, "w": w},
                    },
                }
            )
        return [self._encode(msgdefs.TF_MESSAGE, {"transforms": stamped})]


class FoxgloveEncoder:
    """Foxglove profile: protobuf messages with the ``foxglove.*`` schemas (FileDescriptorSet)."""

    profile = ""

    def __init__(self, writer: Writer) -> None:
        from foxglove_schemas_protobuf import (
            CameraCalibration_pb2,
            CompressedImage_pb2,
            FrameTransform_pb2,
            RawImage_pb2,
        )

        self._writer = writer
        self._types = {
            msgdefs.IMAGE: RawImage_pb2.RawImage,
            msgdefs.COMPRESSED_IMAGE: CompressedImage_pb2.CompressedImage,
            msgdefs.CAMERA_INFO: CameraCalibration_pb2.CameraCalibration,
            msgdefs.TF_MESSAGE: FrameTransform_pb2.FrameTransform,
        }
        self._schema_ids: dict[str, int] = {}

    def channel(self, topic: str, schema_name: str) -> int:
        """Register ``topic`` with the Foxglove type standing for the ROS 2 ``schema_name``."""
        from mcap_protobuf.schema import build_file_descriptor_set

        message_type = self._types[schema_name]
        if schema_name not in self._schema_ids:
            data = build_file_descriptor_set(message_type).SerializeToString(deterministic=True)
            self._schema_ids[schema_name] = self._writer.register_schema(
                message_type.DESCRIPTOR.full_name,  # type: ignore[attr-defined]
                "protobuf",
                data,
            )
        return self._writer.register_channel(topic, "protobuf", self._schema_ids[schema_name], {})

    def _new(self, schema_name: str, t_ns: int, **fields: Any) -> Any:
        message = self._types[schema_name](**fields)
        message.timestamp.FromNanoseconds(t_ns)
        return message

    def raw_image(self, t_ns: int, frame_id: str, pixels: np.ndarray, encoding: str) -> bytes:
        """A foxglove.RawImage of (H, W[, C]) ``pixels``."""
        height, width = pixels.shape[:2]
        message = self._new(
            msgdefs.IMAGE,
            t_ns,
            frame_id=frame_id,
            width=width,
            height=height,
            encoding=encoding,
            step=_row_bytes(pixels),
            data=np.ascontiguousarray(pixels).tobytes(),
        )
        return bytes(message.SerializeToString(deterministic=True))

    def compressed_image(self, t_ns: int, frame_id: str, data: bytes, image_format: str) -> bytes:
        """A foxglove.CompressedImage (``jpeg`` or ``png``)."""
        message = self._new(msgdefs.COMPRESSED_IMAGE, t_ns, frame_id=frame_id, data=data, format=image_format)
        return bytes(message.SerializeToString(deterministic=True))

    def camera_info(self, t_ns: int, intrinsics: Intrinsics) -> bytes:
        """A foxglove.CameraCalibration (uppercase D, K, R, P fields)."""
        fields = {key.upper(): value for key, value in camera_info_fields(intrinsics).items()}
        message = self._new(
            msgdefs.CAMERA_INFO,
            t_ns,
            frame_id=intrinsics.frame_id,
            width=intrinsics.width,
            height=intrinsics.height,
            distortion_model=intrinsics.distortion_model,
            **fields,
        )
        return bytes(message.SerializeToString(deterministic=True))

    def transforms(self, t_ns: int, edges: Sequence[StaticTransform]) -> list[bytes]:
        """One foxglove.FrameTransform per edge (rotation stored x, y, z, w)."""
        messages = []
        for edge in edges:
            w, x, y, z = (float(v) for v in quat_wxyz_from_rotation(edge.T_parent_child[:3, :3]))
            tx, ty, tz = (float(v) for v in edge.T_parent_child[:3, 3])
            message = self._new(
                msgdefs.TF_MESSAGE, t_ns, parent_frame_id=edge.parent, child_frame_id=edge.child
            )
            message.translation.x, message.translation.y, message.translation.z = tx, ty, tz
            message.rotation.x, message.rotation.y, message.rotation.z, message.rotation.w = x, y, z, w
            messages.append(message.SerializeToString(deterministic=True))
        return messages
