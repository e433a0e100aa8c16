"""Write RGB-D recordings the way realsense2_camera + rosbag2 (or a Foxglove recorder) write them.

Deterministic: the same calls with the same data give a byte-identical file (fixed library string, no
wall-clock times, protobuf written deterministically). The file is written to a temporary sibling and
renamed onto ``path`` when the writer closes without an exception.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType
from typing import Any, Literal

import numpy as np
from mcap.writer import CompressionType, Writer

from praxis_cli import atomic
from praxis_cli.errors import InvalidInputError
from praxis_cli.recording import msgdefs
from praxis_cli.recording._pose import matrix_from_pose
from praxis_cli.recording.encoders import FoxgloveEncoder, Ros2Encoder
from praxis_cli.recording.images import COMPRESSED_DEPTH_HEADER, encode_color, encode_depth_png
from praxis_cli.recording.topics import COLOR_OPTICAL_FRAME, TopicNames, realsense_chain
from praxis_cli.recording.types import Intrinsics, StaticTransform

LIBRARY = "praxis-cli recording writer 1"
CHUNK_SIZE = 4 * 1024 * 1024  # a few VGA frames per chunk [bytes]


class RecordingWriter:
    """Context manager writing one MCAP recording.

    Args:
        path: Output file (``.mcap``); replaced atomically on close.
        profile: ``"ros2"`` (CDR, sensor_msgs) or ``"foxglove"`` (protobuf, foxglove.* schemas).
        color_format: ``"jpeg"`` or ``"png"`` (CompressedImage on ``.../image_raw/compressed``) or ``"raw"``.
        depth_format: ``"compressedDepth"`` (ROS 2: ``16UC1; compressedDepth png``; Foxglove: 16-bit
            ``png`` CompressedImage) or ``"raw"`` (``16UC1`` Image).
        jpeg_quality: JPEG quality 1..100.
        raw_color_encoding: Encoding of raw color images, ``"rgb8"`` (realsense default) or ``"bgr8"``.
        topics: Topic names; realsense2_camera's defaults otherwise.
        chunk_size: Uncompressed MCAP chunk size [bytes].
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        profile: Literal["ros2", "foxglove"] = "ros2",
        color_format: Literal["jpeg", "png", "raw"] = "jpeg",
        depth_format: Literal["compressedDepth", "raw"] = "compressedDepth",
        jpeg_quality: int = 90,
        raw_color_encoding: Literal["rgb8", "bgr8"] = "rgb8",
        topics: TopicNames | None = None,
        chunk_size: int = CHUNK_SIZE,
    ) -> None:
        _check_choice("profile", profile, ("ros2", "foxglove"))
        _check_choice("color_format", color_format, ("jpeg", "png", "raw"))
        _check_choice("depth_format", depth_format, ("compressedDepth", "raw"))
        _check_choice("raw_color_encoding", raw_color_encoding, ("rgb8", "bgr8"))
        self.path = Path(path)
        self.profile, self.color_format, self.depth_format = profile, color_format, depth_format
        self.jpeg_quality, self.raw_color_encoding = int(jpeg_quality), raw_color_encoding
        self.topics = topics or TopicNames()
        self.chunk_size = int(chunk_size)
        self._channels: dict[str, int] = {}
        self._sequence: dict[int, int] = {}
        self._tmp: Path | None = None
        self._file: Any = None
        self._writer: Writer | None = None
        self._encoder: Ros2Encoder | FoxgloveEncoder | None = None

    def __enter__(self) -> RecordingWriter:
        self._file, self._tmp = atomic.open_beside(self.path)
        self._writer = Writer(self._file, chunk_size=self.chunk_size, compression=CompressionType.ZSTD)
        encoder_type = Ros2Encoder if self.profile == "ros2" else FoxgloveEncoder
        self._writer.start(profile=encoder_type.profile, library=LIBRARY)
        self._encoder = encoder_type(self._writer)
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if exc_type is None:
            self.close()
        else:
            self._abort()

    def close(self) -> None:
        """Finish the MCAP (summary, indexes) and move it onto ``path``."""
        if self._writer is None:
            return
        self._writer.finish()  # type: ignore[no-untyped-call]
        assert self._tmp is not None
        atomic.commit(self._file, self._tmp, self.path)
        self._writer = None

    def _abort(self) -> None:
        if self._file is not None and self._tmp is not None:
            atomic.discard(self._file, self._tmp)
        self._writer = None

    def write_static(
        self,
        intrinsics: Intrinsics,
        transforms: Sequence[tuple[str, str, Any]],
        t_ns: int,
        *,
        realsense_frames: bool = True,
    ) -> None:
        """Write camera_info for color and aligned depth, and ``/tf_static``.

        Args:
            intrinsics: Color intrinsics (also published for the aligned depth, as realsense does).
            transforms: ``(parent, child, T_parent_child)`` edges, poses as SE3 or (4, 4) arrays [m];
                e.g. ``("pelvis", "camera_link", T_pelvis_camera_link)``.
            t_ns: Time stamp [ns].
            realsense_frames: Also write realsense's ``camera_link -> camera_color_frame ->
                camera_color_optical_frame`` edges.
        """
        encoder = self._ready()
        for topic in (self.topics.color_info, self.topics.depth_info):
            self._add(topic, msgdefs.CAMERA_INFO, t_ns, encoder.camera_info(t_ns, intrinsics))
        edges = [StaticTransform(p, c, matrix_from_pose(T)) for p, c, T in transforms]
        if realsense_frames:
            edges += [StaticTransform(p, c, T) for p, c, T in realsense_chain()]
        for data in encoder.transforms(t_ns, edges):
            self._add(self.topics.tf_static, msgdefs.TF_MESSAGE, t_ns, data)

    def write_rgbd(self, t_ns: int, color_rgb: np.ndarray, depth_mm: np.ndarray) -> None:
        """Write one color image (H, W, 3) uint8 RGB and its aligned depth (H, W) uint16 [mm] at ``t_ns``."""
        self.write_color(t_ns, color_rgb)
        self.write_depth(t_ns, depth_mm)

    def write_color(
        self,
        t_ns: int,
        color_rgb: np.ndarray,
        *,
        frame_id: str = COLOR_OPTICAL_FRAME,
        log_time_ns: int | None = None,
    ) -> None:
        """Write one color image, (H, W, 3) uint8 RGB, stamped ``t_ns`` [ns], logged at ``log_time_ns``."""
        encoder, log = self._ready(), t_ns if log_time_ns is None else log_time_ns
        rgb = np.asarray(color_rgb, dtype=np.uint8)
        if self.color_format == "raw":
            pixels = rgb if self.raw_color_encoding == "rgb8" else rgb[..., ::-1]
            data = encoder.raw_image(t_ns, frame_id, pixels, self.raw_color_encoding)
            self._add(self.topics.color_raw, msgdefs.IMAGE, log, data)
            return
        payload = encode_color(rgb, self.color_format, self.jpeg_quality)
        image_format = (
            self.color_format if self.profile == "foxglove" else f"rgb8; {self.color_format} compressed bgr8"
        )
        data = encoder.compressed_image(t_ns, frame_id, payload, image_format)
        self._add(self.topics.color_compressed, msgdefs.COMPRESSED_IMAGE, log, data)

    def write_depth(
        self,
        t_ns: int,
        depth_mm: np.ndarray,
        *,
        frame_id: str = COLOR_OPTICAL_FRAME,
        log_time_ns: int | None = None,
    ) -> None:
        """Write one depth image, (H, W) uint16 [mm], stamped ``t_ns`` [ns], logged at ``log_time_ns``."""
        encoder, log = self._ready(), t_ns if log_time_ns is None else log_time_ns
        depth = np.asarray(depth_mm, dtype=np.uint16)
        if self.depth_format == "raw":
            self._add(
                self.topics.depth_raw, msgdefs.IMAGE, log, encoder.raw_image(t_ns, frame_id, depth, "16UC1")
            )
            return
        png = encode_depth_png(depth)
        if self.profile == "foxglove":
            data = encoder.compressed_image(t_ns, frame_id, png, "png")
        else:
            data = encoder.compressed_image(
                t_ns, frame_id, COMPRESSED_DEPTH_HEADER + png, "16UC1; compressedDepth png"
            )
        self._add(self.topics.depth_compressed, msgdefs.COMPRESSED_IMAGE, log, data)

    def write_json(
        self, topic: str, t_ns: int, payload: dict[str, Any], schema_name: str, json_schema: dict[str, Any]
    ) -> None:
        """Write one JSON message (``json`` encoding, ``jsonschema`` schema) on a praxis topic."""
        writer = self._ready_writer()
        if topic not in self._channels:
            schema_text = json.dumps(json_schema, sort_keys=True, separators=(",", ":")).encode()
            schema_id = writer.register_schema(schema_name, "jsonschema", schema_text)
            self._channels[topic] = writer.register_channel(topic, "json", schema_id, {})
        data = json.dumps(payload, sort_keys=True, separators=(",", ":")).encode()
        self._message(self._channels[topic], t_ns, data)

    def _ready_writer(self) -> Writer:
        if self._writer is None:
            raise InvalidInputError(
                f"recording writer for {self.path} is not open; use it as a context manager"
            )
        return self._writer

    def _ready(self) -> Ros2Encoder | FoxgloveEncoder:
        self._ready_writer()
        assert self._encoder is not None
        return self._encoder

    def _add(self, topic: str, schema_name: str, t_ns: int, data: bytes) -> None:
        if topic not in self._channels:
            self._channels[topic] = self._ready().channel(topic, schema_name)
        self._message(self._channels[topic], t_ns, data)

    def _message(self, channel_id: int, t_ns: int, data: bytes) -> None:
        sequence = self._sequence.get(channel_id, 0)
        self._sequence[channel_id] = sequence + 1
        self._ready_writer().add_message(
            channel_id, log_time=int(t_ns), data=data, publish_time=int(t_ns), sequence=sequence
        )


def _check_choice(name: str, value: str, valid: tuple[str, ...]) -> None:
    if value not in valid:
        raise InvalidInputError(f"{name} {value!r} is not supported; expected one of {', '.join(valid)}")
