"""The decoding and detection overlap of compile's perception pass: order, errors, early exit."""

from __future__ import annotations

import threading

import pytest

from praxis_cli.compile.perceive import FrameTap, prefetched


def test_prefetched_items_come_in_order_from_another_thread() -> None:
    threads = []

    def items():
        for k in range(50):
            threads.append(threading.current_thread())
            yield k

    assert list(prefetched(items(), 3)) == list(range(50))
    assert all(t is not threading.current_thread() for t in threads)


def test_an_error_while_producing_reaches_the_consumer_after_the_items_before_it() -> None:
    def items():
        yield 1
        yield 2
        raise ValueError("frame 3 is corrupt")

    got = []
    with pytest.raises(ValueError, match="frame 3 is corrupt"):
        for item in prefetched(items(), 2):
            got.append(item)
    assert got == [1, 2]


def test_leaving_early_stops_the_producer() -> None:
    produced = []

    def items():
        for k in range(10_000):
            produced.append(k)
            yield k

    for item in prefetched(items(), 2):
        if item == 3:
            break
    assert len(produced) <= 3 + 2 + 2  # the consumed, the queued and the one waiting to be queued


def test_the_tap_runs_the_ahead_callback_on_the_worker_once_per_frame_and_the_other_on_the_consumer() -> None:
    class Frame:
        def __init__(self, index: int) -> None:
            self.index = index

    class Recording:
        def frames(self):
            return (Frame(k) for k in range(20))

    ahead, seen = [], []
    tap = FrameTap(Recording(), lambda f: seen.append((f.index, threading.current_thread())),
                   lambda f: ahead.append((f.index, threading.current_thread())))
    for _ in range(2):  # a second pass shows nothing again
        assert [f.index for f in tap.frames()] == list(range(20))
    assert [k for k, _ in ahead] == [k for k, _ in seen] == list(range(20))
    assert all(t is not threading.current_thread() for _, t in ahead)
    assert all(t is threading.current_thread() for _, t in seen)
