"""Pair color and depth images by nearest timestamp, streaming, one-to-one.

Each stream must have strictly increasing stamps. A color image ``c`` and depth image ``d`` are paired when
``|t_c - t_d| <= tolerance`` and each is the other's nearest neighbour among the pending images (the next
depth is not closer to ``c``, the next color is not closer to ``d``). Everything else is counted as unpaired.
Only undecided images are buffered, so memory follows the clock skew between the streams, not the length.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Iterator

from praxis_cli.errors import RecordingError
from praxis_cli.recording.images import ImagePayload
from praxis_cli.recording.types import PairingReport

COLOR = "color"
DEPTH = "depth"
MAX_WAIT_NS = 5_000_000_000  # an image waits at most this long [ns] for the other stream to speak


class _Stream:
    """The pending images of one stream and the monotonicity check."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.pending: deque[ImagePayload] = deque()
        self.last_t_ns: int | None = None
        self.ended = False

    def push(self, image: ImagePayload) -> None:
        if self.last_t_ns is not None and image.t_ns <= self.last_t_ns:
            raise RecordingError(
                f"{self.name} timestamps out of order on {image.topic}: {image.t_ns} ns after "
                f"{self.last_t_ns} ns; expected strictly increasing sensor stamps"
            )
        self.last_t_ns = image.t_ns
        self.pending.append(image)

    def next_known(self) -> bool:
        """Whether the image after the head is known (present, or the stream has ended)."""
        return len(self.pending) > 1 or self.ended

    def second(self) -> ImagePayload | None:
        return self.pending[1] if len(self.pending) > 1 else None


def pair_by_time(
    events: Iterable[tuple[str, ImagePayload]], report: PairingReport
) -> Iterator[tuple[ImagePayload, ImagePayload]]:
    """Yield (color, depth) pairs from a merged stream of ``("color"|"depth", image)`` events.

    Args:
        events: Images in (roughly) arrival order; each stream strictly increasing in ``t_ns``.
        report: Updated in place: paired and unpaired counts, largest offset.

    Raises:
        RecordingError: A stream's timestamps do not increase.
    """
    streams = {COLOR: _Stream(COLOR), DEPTH: _Stream(DEPTH)}
    for name, image in events:
        streams[name].push(image)
        yield from _decide(streams[COLOR], streams[DEPTH], report)
        _drop_stale(streams[COLOR], streams[DEPTH], report)
    streams[COLOR].ended = streams[DEPTH].ended = True
    yield from _decide(streams[COLOR], streams[DEPTH], report)
    report.unpaired_color += len(streams[COLOR].pending)
    report.unpaired_depth += len(streams[DEPTH].pending)


def _drop_stale(color: _Stream, depth: _Stream, report: PairingReport) -> None:
    """While one stream is silent, drop the other's images older than ``MAX_WAIT_NS`` (bounds the buffer)."""
    for waiting, silent in ((color, depth), (depth, color)):
        if silent.pending or waiting.last_t_ns is None:
            continue
        while waiting.pending and waiting.last_t_ns - waiting.pending[0].t_ns > MAX_WAIT_NS:
            waiting.pending.popleft()
            if waiting is color:
                report.unpaired_color += 1
            else:
                report.unpaired_depth += 1


def _decide(
    color: _Stream, depth: _Stream, report: PairingReport
) -> Iterator[tuple[ImagePayload, ImagePayload]]:
    """Settle every head pair that can be settled with what is known so far."""
    while color.pending and depth.pending:
        c, d = color.pending[0], depth.pending[0]
        offset = abs(c.t_ns - d.t_ns)
        if d.t_ns < c.t_ns - report.tolerance_ns:
            depth.pending.popleft()
            report.unpaired_depth += 1
        elif c.t_ns < d.t_ns - report.tolerance_ns:
            color.pending.popleft()
            report.unpaired_color += 1
        elif not (color.next_known() and depth.next_known()):
            return
        elif (d2 := depth.second()) is not None and abs(d2.t_ns - c.t_ns) < offset:
            depth.pending.popleft()
            report.unpaired_depth += 1
        elif (c2 := color.second()) is not None and abs(c2.t_ns - d.t_ns) < offset:
            color.pending.popleft()
            report.unpaired_color += 1
        else:
            color.pending.popleft()
            depth.pending.popleft()
            report.paired += 1
            report.max_offset_ns = max(report.max_offset_ns, offset)
            yield c, d
