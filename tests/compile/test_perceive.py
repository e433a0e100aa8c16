"""The decoding and detection overlap of compile's perception pass: order, errors, early exit."""

from __future__ import annotations

import threading

import pytest

from praxis_cli.compile.perceive import _Background, prefetched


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


def test_background_work_runs_in_submission_order_and_its_error_is_raised_on_leaving() -> None:
    done = []

    def work(k: int) -> None:
        if k == 7:
            raise RuntimeError("marker detector failed")
        done.append(k)

    with pytest.raises(RuntimeError, match="marker detector failed"), _Background(work) as pool:
        for k in range(10):
            pool.submit(k)
    assert done[:7] == list(range(7)) and 7 not in done and done == sorted(done)


def test_background_without_work_does_nothing() -> None:
    with _Background(None) as pool:
        pool.submit(1, 2)
