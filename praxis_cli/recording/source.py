"""An MCAP file as a source of messages: indexed reads when it has a summary, a linear scan when not.

A file whose summary is missing or unreadable (a recorder that crashed, a truncated copy) is read from the
start by ``NonSeekingReader`` in file order; if it ends inside a record, the messages before that point are
kept and the source is marked truncated. Both fallbacks are logged and reported.
"""

from __future__ import annotations

import logging
import struct
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, SeekingReader
from mcap.records import Channel, Message, MessageIndex, Schema
from mcap.stream_reader import StreamReader
from mcap.summary import Summary

from praxis_cli.errors import RecordingError

log = logging.getLogger(__name__)

MCAP_MAGIC = b"\x89MCAP0\r\n"
# What the mcap package raises on cut or corrupt bytes (ValueError: zstd/lz4; struct.error: short reads).
_CORRUPT = (McapError, ValueError, OSError, EOFError, struct.error)
Item = tuple[Schema | None, Channel, Message]


@dataclass
class TopicStats:
    """One channel of the file and its message statistics.

    Attributes:
        channel: The MCAP channel record.
        schema: Its schema record (None for schemaless channels).
        count: Messages on the channel.
        start_ns: First log time [ns] (0 when empty).
        end_ns: Last log time [ns].
    """

    channel: Channel
    schema: Schema | None
    count: int = 0
    start_ns: int = 0
    end_ns: int = 0

    @property
    def rate_hz(self) -> float:
        """Mean message rate [Hz] over the channel's own time span (0 for fewer than 2 messages)."""
        span = self.end_ns - self.start_ns
        return (self.count - 1) * 1e9 / span if self.count > 1 and span > 0 else 0.0

    def add(self, log_time_ns: int) -> None:
        """Count one more message logged at ``log_time_ns``."""
        self.start_ns = log_time_ns if self.count == 0 else min(self.start_ns, log_time_ns)
        self.end_ns = max(self.end_ns, log_time_ns)
        self.count += 1


@dataclass
class McapSource:
    """Channels, statistics and message streams of one MCAP file.

    Attributes:
        path: The file.
        profile: The MCAP header's profile (``ros2``, ``""``...).
        topics: Statistics per topic.
        linear_scan: True when the file is read without its summary.
        truncated: True when the file ends inside a record.
        notes: Human-readable notes on fallbacks.
    """

    path: Path
    profile: str = ""
    topics: dict[str, TopicStats] = field(default_factory=dict)
    linear_scan: bool = False
    truncated: bool = False
    notes: list[str] = field(default_factory=list)

    def messages(self, topics: Iterable[str]) -> Iterator[Item]:
        """Stream the messages on ``topics`` (log-time order when indexed, file order when scanning)."""
        wanted = sorted(set(topics))
        with self.path.open("rb") as stream:
            if self.linear_scan:
                yield from self._scan(stream, wanted)
            else:
                yield from _guarded(
                    self.path, SeekingReader(stream).iter_messages(wanted, log_time_order=True)
                )

    def _scan(self, stream: IO[bytes], topics: list[str]) -> Iterator[Item]:
        items = NonSeekingReader(stream).iter_messages(topics or None, log_time_order=False)
        try:
            yield from items
        except _CORRUPT as err:
            self._mark_truncated(err)

    def _mark_truncated(self, err: Exception) -> None:
        if not self.truncated:
            self.truncated = True
            note = (
                f"{self.path.name}: file ends inside a record ({type(err).__name__}); read up to that point"
            )
            self.notes.append(note)
            log.warning(note)


def _guarded(path: Path, items: Iterator[Item]) -> Iterator[Item]:
    try:
        yield from items
    except _CORRUPT as err:
        raise RecordingError(
            f"{path} is corrupt inside its data ({type(err).__name__}: {err}); expected valid MCAP chunks"
        ) from None


def open_source(path: str | Path) -> McapSource:
    """Open ``path`` (an ``.mcap`` file, or a rosbag2 folder holding exactly one) for reading.

    Raises:
        RecordingError: Missing file, not an MCAP, or no message could be read.
    """
    file = _resolve(Path(path))
    with file.open("rb") as stream:
        magic = stream.read(len(MCAP_MAGIC))
        if magic != MCAP_MAGIC:
            raise RecordingError(
                f"{file} is not an MCAP file (starts with {magic[:8]!r}); expected the "
                f"MCAP magic {MCAP_MAGIC!r}"
            )
        source = McapSource(file)
        summary = _summary(stream, source)
        if summary is not None:
            _fill_from_summary(source, stream, summary)
            stream.seek(0)
            source.profile = SeekingReader(stream).get_header().profile
    if summary is None:
        _fill_by_scan(source)
    return source


def _resolve(path: Path) -> Path:
    if path.is_dir():
        files = sorted(path.glob("*.mcap"))
        if len(files) != 1:
            raise RecordingError(f"{path} is a folder with {len(files)} .mcap files; expected exactly one")
        return files[0]
    if not path.is_file():
        raise RecordingError(f"recording {path} does not exist; expected an .mcap file or rosbag2 folder")
    return path


def _summary(stream: IO[bytes], source: McapSource) -> Summary | None:
    """The summary, or None (noting why) when it is missing, unreadable or lacks chunk indexes."""
    try:
        stream.seek(0)
        summary = SeekingReader(stream).get_summary()
    except (*_CORRUPT, StopIteration) as err:
        reason = f"summary unreadable ({type(err).__name__})"
    else:
        if summary is not None and summary.chunk_indexes and summary.statistics is not None:
            return summary
        reason = "no summary" if summary is None else "summary without chunk indexes or statistics"
    source.linear_scan = True
    note = f"{source.path.name}: {reason}; falling back to a linear scan"
    source.notes.append(note)
    log.warning(note)
    return None


def _fill_from_summary(source: McapSource, stream: IO[bytes], summary: Summary) -> None:
    counts = summary.statistics.channel_message_counts if summary.statistics else {}
    for channel in summary.channels.values():
        start_ns, end_ns = _channel_span(stream, summary, channel.id)
        schema = summary.schemas.get(channel.schema_id)
        source.topics[channel.topic] = TopicStats(
            channel, schema, counts.get(channel.id, 0), start_ns, end_ns
        )


def _channel_span(stream: IO[bytes], summary: Summary, channel_id: int) -> tuple[int, int]:
    """First and last log time [ns] of a channel, from the message indexes of its first and last chunk."""
    chunks = [c for c in summary.chunk_indexes if channel_id in c.message_index_offsets]
    if not chunks:
        return 0, 0
    first = _index_times(stream, chunks[0].message_index_offsets[channel_id])
    last = _index_times(stream, chunks[-1].message_index_offsets[channel_id])
    if not first or not last:  # no message index: fall back to the chunks' own time bounds
        return chunks[0].message_start_time, chunks[-1].message_end_time
    return min(first), max(last)


def _index_times(stream: IO[bytes], offset: int) -> list[int]:
    stream.seek(offset)
    record = next(StreamReader(stream, skip_magic=True).records, None)
    return [t for t, _ in record.records] if isinstance(record, MessageIndex) else []


def _fill_by_scan(source: McapSource) -> None:
    """Count every channel's messages by reading the file once (no decoding)."""
    for schema, channel, message in source.messages(()):
        stats = source.topics.get(channel.topic)
        if stats is None:
            stats = source.topics[channel.topic] = TopicStats(channel, schema)
        stats.add(message.log_time)
    if not source.topics:
        raise RecordingError(f"{source.path} holds no readable messages; expected an MCAP recording")
