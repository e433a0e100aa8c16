"""``probe``: what a recording holds and what ``praxis compile`` would use from it, or what is missing."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from praxis_cli.errors import PraxisError
from praxis_cli.recording import messages as msgs
from praxis_cli.recording.discovery import ImageTopic, TopicChoice, discover
from praxis_cli.recording.images import decode_color, decode_depth
from praxis_cli.recording.reader import (
    ReadOptions,
    check_aligned,
    check_topics,
    resolve_extrinsic,
    resolve_intrinsics,
)
from praxis_cli.recording.source import McapSource, TopicStats, open_source


@dataclass
class ProbeResult:
    """The findings of :func:`probe`, ready for a table or ``--json``.

    Attributes:
        path: The file probed.
        profile: MCAP header profile.
        start_ns: First log time [ns] over all topics.
        end_ns: Last log time [ns].
        topics: One row per topic: topic, schema, message_encoding, count, rate_hz, image, role.
        uses: What compile would read: color, depth, camera_info, extrinsic (None where missing).
        missing: One line per problem that stops compile.
        notes: Fallbacks taken (linear scan, truncation).
    """

    path: str
    profile: str
    start_ns: int
    end_ns: int
    topics: list[dict[str, Any]] = field(default_factory=list)
    uses: dict[str, str | None] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def ready(self) -> bool:
        """Whether compile has everything it needs."""
        return not self.missing

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready copy."""
        duration_s = (self.end_ns - self.start_ns) / 1e9
        return {
            "path": self.path,
            "profile": self.profile,
            "start_ns": self.start_ns,
            "end_ns": self.end_ns,
            "duration_s": round(duration_s, 3),
            "topics": self.topics,
            "uses": self.uses,
            "missing": self.missing,
            "notes": self.notes,
            "ready": self.ready,
        }


def _image_text(image: ImageTopic) -> str:
    first = image.first
    if not first.compressed:
        return f"{first.width}x{first.height} {first.encoding}"
    try:
        pixels = decode_depth(first) if image.role == "depth" else decode_color(first)
    except PraxisError:
        return f"? {first.encoding}"
    return f"{pixels.shape[1]}x{pixels.shape[0]} {first.encoding}"


def _row(topic: str, stats: TopicStats, choice: TopicChoice) -> dict[str, Any]:
    image = choice.images.get(topic)
    return {
        "topic": topic,
        "schema": stats.schema.name if stats.schema else "",
        "count": stats.count,
        "message_encoding": stats.channel.message_encoding,
        "rate_hz": round(stats.rate_hz, 2),
        "image": _image_text(image) if image else "",
        "role": image.role if image else "",
    }


def _uses(source: McapSource, choice: TopicChoice, options: ReadOptions, result: ProbeResult) -> None:
    decoders = msgs.Decoders()
    result.uses = {"color": choice.color, "depth": choice.depth, "camera_info": None, "extrinsic": None}
    try:
        check_topics(source, choice)
        intrinsics = resolve_intrinsics(source, decoders, choice, options)
        result.uses["camera_info"] = (
            str(options.intrinsics_file) if options.intrinsics_file else choice.camera_info
        )
        check_aligned(choice, intrinsics)
        resolve_extrinsic(source, decoders, choice, options, intrinsics.frame_id)
    except PraxisError as err:
        result.missing.append(" ".join(str(err).split()))
        return
    origin = (
        str(options.extrinsic_file) if options.extrinsic_file else ", ".join(choice.transforms) or "options"
    )
    result.uses["extrinsic"] = f"{options.robot_frame} -> {intrinsics.frame_id} from {origin}"


def probe(path: str | Path, options: ReadOptions | None = None) -> ProbeResult:
    """List a recording's topics (schema, count, rate, resolution), time range and what compile would use.

    Raises:
        RecordingError: The file cannot be read as MCAP at all (problems past that are listed in ``missing``).
    """
    options = options or ReadOptions()
    source = open_source(path)
    choice = discover(
        source,
        msgs.Decoders(),
        color_topic=options.color_topic,
        depth_topic=options.depth_topic,
        camera_info_topic=options.camera_info_topic,
    )
    spans = [s for s in source.topics.values() if s.count]
    result = ProbeResult(
        str(source.path),
        source.profile,
        min((s.start_ns for s in spans), default=0),
        max((s.end_ns for s in spans), default=0),
    )
    result.topics = [_row(topic, stats, choice) for topic, stats in sorted(source.topics.items())]
    _uses(source, choice, options, result)
    result.notes = list(source.notes)
    return result
