"""Find the color, depth, camera_info and transform topics of a recording by schema and first message.

Image topics are told apart by their first message: raw encodings ``rgb8``/``bgr8``/... are color,
``16UC1``/``mono16``/``32FC1`` depth; compressed ``compressedDepth`` formats are depth, and a plain ``png``
is depth when its topic names depth. Among candidates, raw beats compressed (lossless) and
``aligned_depth_to_color`` beats other depth. The camera_info is the color topic's sibling
(``.../color/camera_info``), else the one in the color image's frame. Any choice can be overridden.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from praxis_cli.errors import UnknownNameError
from praxis_cli.recording import messages as msgs
from praxis_cli.recording.images import COLOR_ENCODINGS, DEPTH_ENCODINGS, ImagePayload, is_depth_format
from praxis_cli.recording.source import McapSource

COLOR = "color"
DEPTH = "depth"


@dataclass(frozen=True)
class ImageTopic:
    """An image topic and its first message (undecoded pixels)."""

    topic: str
    kind: str
    role: str
    first: ImagePayload


@dataclass
class TopicChoice:
    """The topics a reader would use; None where nothing fits.

    Attributes:
        images: Every image topic with its role (``color`` / ``depth``).
        color: Chosen color topic.
        depth: Chosen depth topic.
        camera_info: Chosen color camera_info (or CameraCalibration) topic.
        transforms: Static transform topics (``/tf_static``, ``foxglove.FrameTransform(s)``).
    """

    images: dict[str, ImageTopic] = field(default_factory=dict)
    color: str | None = None
    depth: str | None = None
    camera_info: str | None = None
    transforms: list[str] = field(default_factory=list)


def first_message(source: McapSource, decoders: msgs.Decoders, topic: str) -> Any:
    """The first decoded message on ``topic`` (None if the topic has none)."""
    for schema, channel, message in source.messages([topic]):
        return decoders.decode(schema, channel, message.data)
    return None


def _role(image: ImagePayload) -> str:
    """``color`` or ``depth`` by encoding; by topic name where the encoding does not tell (png, unknown)."""
    depth_named = "depth" in image.topic.lower()
    if image.compressed:
        return (
            DEPTH
            if is_depth_format(image.encoding) or (depth_named and "png" in image.encoding.lower())
            else COLOR
        )
    if image.encoding in COLOR_ENCODINGS or image.encoding in DEPTH_ENCODINGS:
        return COLOR if image.encoding in COLOR_ENCODINGS else DEPTH
    return DEPTH if depth_named else COLOR


def _image_topics(source: McapSource, decoders: msgs.Decoders) -> dict[str, ImageTopic]:
    found = {}
    for topic, stats in sorted(source.topics.items()):
        kind = msgs.schema_kind(stats.schema)
        if kind not in (msgs.RAW_IMAGE, msgs.COMPRESSED_IMAGE) or stats.count == 0:
            continue
        message = first_message(source, decoders, topic)
        if message is not None:
            image = msgs.to_image(topic, kind, message, stats.start_ns)
            found[topic] = ImageTopic(topic, kind, _role(image), image)
    return found


def _best(images: dict[str, ImageTopic], role: str) -> str | None:
    candidates = [i for i in images.values() if i.role == role]
    if not candidates:
        return None

    def rank(image: ImageTopic) -> tuple[int, int, str]:
        aligned = 0 if "aligned_depth_to_color" in image.topic else 1
        return (aligned if role == DEPTH else 0, 0 if image.kind == msgs.RAW_IMAGE else 1, image.topic)

    return min(candidates, key=rank).topic


def _sibling_info(color_topic: str, info_topics: list[str]) -> str | None:
    parts = color_topic.rstrip("/").split("/")
    while len(parts) > 1:
        parts.pop()
        candidate = "/".join(parts) + "/camera_info"
        if candidate in info_topics:
            return candidate
    return None


def _camera_info(source: McapSource, decoders: msgs.Decoders, color: ImageTopic | None) -> str | None:
    infos = sorted(
        t for t, s in source.topics.items() if msgs.schema_kind(s.schema) == msgs.CAMERA_INFO and s.count
    )
    if color is None or not infos:
        return None
    sibling = _sibling_info(color.topic, infos)
    if sibling is not None:
        return sibling
    for topic in infos:
        message = first_message(source, decoders, topic)
        if message is not None and msgs.to_intrinsics(topic, message).frame_id == color.first.frame_id:
            return topic
    return None


def _check_override(source: McapSource, name: str | None) -> None:
    if name is not None and name not in source.topics:
        raise UnknownNameError("topic", name, source.topics)


def discover(
    source: McapSource,
    decoders: msgs.Decoders,
    *,
    color_topic: str | None = None,
    depth_topic: str | None = None,
    camera_info_topic: str | None = None,
) -> TopicChoice:
    """Choose the topics to read (overrides win).

    Raises:
        UnknownNameError: An override names a topic that is not in the file (the valid ones are listed).
        RecordingError: A first message does not decode.
    """
    for name in (color_topic, depth_topic, camera_info_topic):
        _check_override(source, name)
    choice = TopicChoice(images=_image_topics(source, decoders))
    choice.color = color_topic or _best(choice.images, COLOR)
    choice.depth = depth_topic or _best(choice.images, DEPTH)
    color = choice.images.get(choice.color) if choice.color else None
    choice.camera_info = camera_info_topic or _camera_info(source, decoders, color)
    choice.transforms = sorted(
        t
        for t, s in source.topics.items()
        if msgs.schema_kind(s.schema) == msgs.TRANSFORMS
        and s.schema is not None
        and ("tf_static" in t or s.schema.name.startswith("foxglove"))
    )
    return choice
