from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.errors import RecordingError
from praxis_cli.recording.images import ImagePayload
from praxis_cli.recording.pairing import pair_by_time
from praxis_cli.recording.types import PairingReport

MS = 1_000_000


def _image(t_ns: int, topic: str = "/c") -> ImagePayload:
    return ImagePayload(topic, t_ns, "f", True, "jpeg", 0, 0, 0, False, b"x")


def _events(color_ms, depth_ms):
    events = [("color", _image(t * MS)) for t in color_ms] + [
        ("depth", _image(t * MS, "/d")) for t in depth_ms
    ]
    return sorted(events, key=lambda e: e[1].t_ns)


def _pairs(color_ms, depth_ms, tolerance_ms=20):
    report = PairingReport(tolerance_ms * MS)
    pairs = [(c.t_ns // MS, d.t_ns // MS) for c, d in pair_by_time(_events(color_ms, depth_ms), report)]
    return pairs, report


def test_nearest_depth_wins_and_the_other_is_unpaired():
    pairs, report = _pairs([100], [85, 98])
    assert pairs == [(100, 98)]
    assert (report.unpaired_color, report.unpaired_depth, report.max_offset_ns) == (0, 1, 2 * MS)


def test_beyond_tolerance_nothing_pairs():
    pairs, report = _pairs([0, 100], [50, 150])
    assert pairs == [] and (report.unpaired_color, report.unpaired_depth) == (2, 2)


def test_non_increasing_stamps_are_refused():
    report = PairingReport(20 * MS)
    events = [("color", _image(10 * MS)), ("color", _image(10 * MS))]
    with pytest.raises(RecordingError, match="out of order"):
        list(pair_by_time(events, report))


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    st.lists(st.booleans(), min_size=1, max_size=40),
    st.lists(st.booleans(), min_size=1, max_size=40),
    st.lists(st.integers(-9, 9), min_size=40, max_size=40),
)
def test_every_image_is_paired_or_counted_once_and_pairs_are_within_tolerance(keep_c, keep_d, jitter_ms):
    color = [i * 66 for i, keep in enumerate(keep_c) if keep]
    depth = [i * 66 + jitter_ms[i] for i, keep in enumerate(keep_d) if keep]
    pairs, report = _pairs(color, depth)
    assert report.paired == len(pairs)
    assert report.paired + report.unpaired_color == len(color)
    assert report.paired + report.unpaired_depth == len(depth)
    assert all(abs(c - d) <= 20 for c, d in pairs)
    assert len({c for c, _ in pairs}) == len(pairs) == len({d for _, d in pairs})
    both = set(range(min(len(keep_c), len(keep_d))))
    expected = {i * 66 for i in both if keep_c[i] and keep_d[i]}
    assert {c for c, _ in pairs} == expected  # frames 66 ms apart with 9 ms jitter pair with their own
