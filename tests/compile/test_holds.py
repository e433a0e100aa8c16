"""A hand holding an object stays closed until it lets go (compile/holds.py)."""

import numpy as np
import pytest

from praxis_cli.compile import events as ev
from praxis_cli.compile.holds import HOLD_MIN_CLOSURE, RELEASED_CLOSURE, filled_holds, hold_spans

DT = 1.0 / 15.0


def _closure_profile(n=120, dips=((40, 48), (70, 76)), dip_to=0.4, release_at=100):
    """(n,) closure: open, closing over 10-20 to 0.6, dips to ``dip_to``, opening from ``release_at`` to 0.1."""
    c = np.full(n, 0.15)
    c[10:20] = np.linspace(0.15, 0.6, 10)
    c[20:release_at] = 0.6
    for a, b in dips:
        c[a:b] = dip_to
    if release_at < n:
        c[release_at:release_at + 8] = np.linspace(0.6, 0.1, 8)
        c[release_at + 8:] = 0.1
    return c


def _angles(closure):
    """(n, 11) angles proportional to the closure (90 deg at 1)."""
    return np.repeat(90.0 * closure[:, None], 11, axis=1)


def _spans(c):
    stretches = ev.closure_changes(c, np.arange(len(c)) * DT, ev.EventOptions())
    events = [ev.Event(b, "contact", "cup") for a, b, ch in stretches if ch > 0]
    return hold_spans(c, stretches, events), stretches


def test_dips_inside_a_hold_are_filled_and_the_release_kept():
    c = _closure_profile()
    spans, stretches = _spans(c)
    assert len(spans) == 1
    a, b = spans[0]
    assert c[a] >= HOLD_MIN_CLOSURE and b < 100 + 8 and c[b] == pytest.approx(0.6)
    filled = filled_holds(_angles(c), spans)[:, 0] / 90.0
    assert filled[a:b + 1].min() == pytest.approx(0.6)  # no dip left
    np.testing.assert_allclose(filled[b + 1:], c[b + 1:])
    np.testing.assert_allclose(filled[:a], c[:a])
    again = ev.closure_changes(filled, np.arange(len(c)) * DT, ev.EventOptions())
    assert [ch > 0 for _, _, ch in again] == [True, False]  # one closure, one opening
    assert len(stretches) > len(again)


def test_a_finger_closing_further_in_a_hold_keeps_its_motion():
    c = _closure_profile(dips=())
    angles = _angles(c)
    angles[50:60, 0] += 25.0  # the thumb presses
    spans, _ = _spans(c)
    np.testing.assert_allclose(filled_holds(angles, spans), angles)


def test_a_hold_never_let_go_of_runs_to_the_end():
    c = _closure_profile(release_at=500)
    spans, _ = _spans(c)
    assert spans[-1][1] == len(c) - 1


def test_a_weak_contact_starts_no_hold():
    c = np.minimum(_closure_profile(dips=()), HOLD_MIN_CLOSURE - 0.05)
    c[10:20] = np.linspace(0.1, HOLD_MIN_CLOSURE - 0.05, 10)
    c[:10] = 0.1
    spans, stretches = _spans(c)
    assert any(change > 0 for _, _, change in stretches)  # there is a closure and a contact ...
    assert spans == []  # ... too weak to hold


def test_a_dip_below_the_released_closure_ends_the_hold():
    c = _closure_profile(dips=((40, 48),), dip_to=RELEASED_CLOSURE - 0.05)
    spans, _ = _spans(c)
    assert spans[0][1] < 40
