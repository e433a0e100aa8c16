"""``open_recording``: a recording as synchronized RGB-D frames, color intrinsics and ``T_robot_camera``."""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from praxis_cli.errors import RecordingError
from praxis_cli.recording import messages as msgs
from praxis_cli.recording._pose import pose_from_matrix
from praxis_cli.recording.calibration import load_extrinsic, load_intrinsics
from praxis_cli.recording.discovery import TopicChoice, discover, first_message
from praxis_cli.recording.images import ImagePayload, decode_color, decode_depth
from praxis_cli.recording.pairing import COLOR, DEPTH, pair_by_time
from praxis_cli.recording.source import McapSource, open_source
from praxis_cli.recording.tf_tree import TransformTree
from praxis_cli.recording.topics import ROBOT_ROOT_FRAME
from praxis_cli.recording.types import Intrinsics, PairingReport, RGBDFrame, StaticTransform

DEFAULT_TOLERANCE_NS = 20_000_000  # 20 ms: well under a frame period at 15-30 fps
MAX_TRANSFORM_MESSAGES = 256  # static edges come first; a dynamic Foxglove transform topic is not read whole


@dataclass(frozen=True)
class ReadOptions:
    """How to read a recording; every field has a working default.

    Attributes:
        color_topic: Color image topic (found by schema and first message when None).
        depth_topic: Aligned depth topic.
        camera_info_topic: Color camera_info / CameraCalibration topic.
        robot_frame: Root frame of ``T_robot_camera`` in the transform tree.
        intrinsics_file: JSON color intrinsics used instead of (or when there is no) camera_info.
        extrinsic_file: JSON static edge added to the transform tree (docs/RECORDINGS.md).
        extrinsic: Same as ``extrinsic_file``, given as a value (e.g. the G1 head mount from the robot model).
        tolerance_ns: Largest accepted |t_color - t_depth| for a pair [ns].
    """

    color_topic: str | None = None
    depth_topic: str | None = None
    camera_info_topic: str | None = None
    robot_frame: str = ROBOT_ROOT_FRAME
    intrinsics_file: Path | None = None
    extrinsic_file: Path | None = None
    extrinsic: StaticTransform | None = None
    tolerance_ns: int = DEFAULT_TOLERANCE_NS


class Recording:
    """An opened recording. Build it with :func:`open_recording`.

    Attributes:
        path: The MCAP file read.
        topics: The topics used.
        intrinsics: Color intrinsics (depth is aligned to color, so they hold for depth too).
        T_robot_camera: Pose of the color optical frame in ``options.robot_frame`` (SE3).
        report: Pairing counts of the latest (or running) :meth:`frames` pass, plus fallback notes.
    """

    def __init__(
        self,
        source: McapSource,
        choice: TopicChoice,
        intrinsics: Intrinsics,
        T_robot_camera: np.ndarray,
        options: ReadOptions,
    ) -> None:
        self._source, self._options = source, options
        self.path = source.path
        self.topics = choice
        self.intrinsics = intrinsics
        self.T_robot_camera: Any = pose_from_matrix(T_robot_camera)
        self.report = self._new_report()

    def _new_report(self) -> PairingReport:
        report = PairingReport(
            self._options.tolerance_ns, linear_scan=self._source.linear_scan, truncated=self._source.truncated
        )
        report.notes.extend(self._source.notes)
        return report

    @property
    def color_count(self) -> int:
        """Color messages in the file."""
        return self._source.topics[self.topics.color].count if self.topics.color else 0

    def frames(self) -> Iterator[RGBDFrame]:
        """Stream synchronized frames in time order; memory stays flat whatever the length.

        Raises:
            RecordingError: Out-of-order stamps, undecodable or empty images, depth not aligned to color.
        """
        self.report = report = self._new_report()
        for index, (color, depth) in enumerate(pair_by_time(self._events(), report)):
            yield self._frame(index, color, depth)
        report.truncated = self._source.truncated
        for note in self._source.notes:
            if note not in report.notes:
                report.notes.append(note)

    def _events(self) -> Iterator[tuple[str, ImagePayload]]:
        assert self.topics.color is not None and self.topics.depth is not None
        roles = {self.topics.color: COLOR, self.topics.depth: DEPTH}
        kinds = {t: self.topics.images[t].kind for t in roles}
        decoders = msgs.Decoders()
        for schema, channel, message in self._source.messages(roles):
            decoded = decoders.decode(schema, channel, message.data)
            yield (
                roles[channel.topic],
                msgs.to_image(channel.topic, kinds[channel.topic], decoded, message.log_time),
            )

    def _frame(self, index: int, color: ImagePayload, depth: ImagePayload) -> RGBDFrame:
        color_rgb, depth_mm = decode_color(color), decode_depth(depth)
        expected = (self.intrinsics.height, self.intrinsics.width)
        if color_rgb.shape[:2] != expected:
            raise RecordingError(
                f"color image on {color.topic} at t={color.t_ns} ns is "
                f"{color_rgb.shape[1]}x{color_rgb.shape[0]}; expected {expected[1]}x{expected[0]}"
                " as in the camera info"
            )
        if depth_mm.shape != expected:
            raise _misaligned(depth, depth_mm.shape, self.intrinsics)
        return RGBDFrame(index, color.t_ns, color_rgb, depth_mm, depth.t_ns)


def _misaligned(depth: ImagePayload, shape: tuple[int, ...], intrinsics: Intrinsics) -> RecordingError:
    return RecordingError(
        f"depth on {depth.topic} is {shape[1]}x{shape[0]} in frame {depth.frame_id!r}, color is "
        f"{intrinsics.width}x{intrinsics.height} in {intrinsics.frame_id!r}; expected depth aligned to color "
        "(record aligned_depth_to_color with align_depth.enable:=true)"
    )


def resolve_intrinsics(
    source: McapSource, decoders: msgs.Decoders, choice: TopicChoice, options: ReadOptions
) -> Intrinsics:
    """The color intrinsics: from ``options.intrinsics_file``, else the camera_info topic's first message.

    Raises:
        RecordingError: No camera info and no intrinsics file, or a malformed one.
    """
    color_frame = choice.images[choice.color].first.frame_id if choice.color else ""
    if options.intrinsics_file is not None:
        return load_intrinsics(options.intrinsics_file, color_frame or "camera_color_optical_frame")
    message = first_message(source, decoders, choice.camera_info) if choice.camera_info else None
    if message is None:
        infos = sorted(t for t, s in source.topics.items() if msgs.schema_kind(s.schema) == msgs.CAMERA_INFO)
        raise RecordingError(
            f"no camera info for color topic {choice.color} (camera info topics: "
            f"{', '.join(infos) or 'none'}); expected a sibling camera_info or --intrinsics FILE"
        )
    intrinsics = msgs.to_intrinsics(choice.camera_info or "", message)
    if not intrinsics.frame_id and color_frame:
        intrinsics = Intrinsics(**{**intrinsics.__dict__, "frame_id": color_frame})
    return intrinsics


def _transform_tree(source: McapSource, decoders: msgs.Decoders, choice: TopicChoice) -> TransformTree:
    tree = TransformTree()
    static_messages = itertools.islice(source.messages(choice.transforms), MAX_TRANSFORM_MESSAGES)
    for schema, channel, message in static_messages:
        for edge in msgs.to_transforms(decoders.decode(schema, channel, message.data)):
            tree.add(edge)
    return tree


def resolve_extrinsic(
    source: McapSource, decoders: msgs.Decoders, choice: TopicChoice, options: ReadOptions, camera_frame: str
) -> np.ndarray:
    """``T_robot_camera`` (4, 4): the static tree (plus an extrinsic edge) from the robot frame to the camera.

    Raises:
        RecordingError: No path between the frames (the frames found are listed), or a bad extrinsic file.
    """
    tree = _transform_tree(source, decoders, choice)
    for edge in (
        options.extrinsic,
        load_extrinsic(options.extrinsic_file) if options.extrinsic_file else None,
    ):
        if edge is not None:
            tree.add(edge)
    return tree.lookup(options.robot_frame, camera_frame)


def check_topics(source: McapSource, choice: TopicChoice) -> None:
    """Raise :class:`RecordingError` unless a color and a depth image topic were chosen."""
    images = ", ".join(f"{t} ({i.role})" for t, i in sorted(choice.images.items())) or "none"
    for role, topic in (("color", choice.color), ("depth", choice.depth)):
        if topic is None:
            raise RecordingError(
                f"no {role} image topic in {source.path.name} (image topics: {images}); expected "
                f"sensor_msgs/msg/Image, CompressedImage or foxglove images, or --{role}-topic"
            )
        if topic not in choice.images:
            schema = source.topics[topic].schema
            raise RecordingError(
                f"{role} topic {topic} carries {schema.name if schema else 'no schema'} messages; "
                "expected an image topic"
            )


def check_aligned(choice: TopicChoice, intrinsics: Intrinsics) -> None:
    """Fail early when the first depth image is in another frame than color or of another size."""
    assert choice.color is not None and choice.depth is not None
    depth, color = choice.images[choice.depth].first, choice.images[choice.color].first
    in_other_frame = bool(depth.frame_id and color.frame_id and depth.frame_id != color.frame_id)
    shape = decode_depth(depth).shape if depth.compressed else (depth.height, depth.width)
    if in_other_frame or shape != (intrinsics.height, intrinsics.width):
        raise _misaligned(depth, shape, intrinsics)


def open_recording(path: str | Path, options: ReadOptions | None = None) -> Recording:
    """Open an MCAP recording (ROS 2 or Foxglove) for streaming RGB-D frames.

    Args:
        path: ``.mcap`` file, or a rosbag2 folder holding one.
        options: Topic overrides, calibration files, robot root frame, pairing tolerance.

    Returns:
        The :class:`Recording`; nothing but the first messages and static data has been read yet.

    Raises:
        RecordingError: Not an MCAP, no color/depth/camera info, no camera-to-robot transform,
            misaligned depth.
        UnknownNameError: A topic override is not in the file.
    """
    options = options or ReadOptions()
    source = open_source(path)
    decoders = msgs.Decoders()
    choice = discover(
        source,
        decoders,
        color_topic=options.color_topic,
        depth_topic=options.depth_topic,
        camera_info_topic=options.camera_info_topic,
    )
    check_topics(source, choice)
    intrinsics = resolve_intrinsics(source, decoders, choice, options)
    check_aligned(choice, intrinsics)
    T_robot_camera = resolve_extrinsic(source, decoders, choice, options, intrinsics.frame_id)
    return Recording(source, choice, intrinsics, T_robot_camera, options)
