import numpy as np
import pytest

from praxis_cli.runtime.interface import TactileReading
from praxis_cli.runtime.tactile import (
    TactileConfig,
    TactileRegulator,
    contacts,
    finger_targets,
    grasp_force,
    stable,
    stiffness,
)


def test_formulas():
    cfg = TactileConfig(tau_n=0.5, min_contacts=3, alpha=0.01, beta=1.0, f_min=1.5, f_max=5.0, mu=(0.8,) * 5, delta=0.2)
    c = contacts(np.array([0.6, 0.4, 1.0, 2.0, 0.0]), cfg.tau_n)
    assert c.tolist() == [True, False, True, True, False] and stable(c, 3) and not stable(c, 4)
    assert stiffness(np.array([1.0, 9, 2.0, 3.0, 9]), np.array([1e-3, 1e-3, 1e-3, 1e-3, 1e-3]), c) == pytest.approx(
        2000.0
    )
    assert grasp_force(100.0, cfg) == 2.0 and grasp_force(1e6, cfg) == 5.0 and grasp_force(0.0, cfg) == 1.5
    targets = finger_targets(2.0, np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 0.6], [0, 0], [0, 0]]), cfg)
    assert targets == pytest.approx([2.0, 5.0, 2.0, 2.0, 2.0])


def test_a_fingers_slip_target_stops_at_the_ceiling():
    """The slip condition ||f_t|| / (mu - delta) holds up to ``f_finger_max``, never past it."""
    cfg = TactileConfig(f_max=8.0, f_finger_max=12.0, mu=(0.8,) * 5, delta=0.2)
    ft = np.array([[3.0, 0.0], [6.0, 0.0], [9.0, 0.0], [0.0, 15.0], [0.0, 0.0]])
    assert finger_targets(8.0, ft, cfg) == pytest.approx([8.0, 10.0, 12.0, 12.0, 8.0])


def test_the_opposed_thumb_closes_toward_the_target_but_never_opens_below_its_contact_stop():
    """Over the target (it balances the fingers) the thumb stays at its stop; under it, it closes."""
    cfg = TactileConfig(min_contacts=2, f_min=3.0, f_max=3.0, contact_margin_units=50.0)
    measured = np.full(6, 400.0)
    for thumb_n, closes in ((16.0, False), (1.0, True)):
        reg = TactileRegulator(cfg)
        reading = TactileReading(np.array([thumb_n, 1.0, 1.0, 1.0, 0.0]), np.zeros((5, 2)), np.full(5, 1e-4))
        outs = [reg.step(np.full(6, 700.0), reading, closed=True, dt=0.02, measured=measured) for _ in range(20)]
        assert bool(outs[-1].motors[0] > 450) == closes and min(o.motors[0] for o in outs) >= 450
        assert outs[-1].motors[2] > 450 and outs[-1].motors[2] == outs[-1].motors[3] == outs[-1].motors[4]
        assert outs[-1].engaged and outs[-1].motors[1] == 700


def test_regulator_squeezes_until_target_and_resets_on_open():
    reg = TactileRegulator(TactileConfig(min_contacts=2))
    ff = np.full(6, 700.0)
    weak = TactileReading(np.full(5, 0.5), np.zeros((5, 2)), np.full(5, 1e-4))
    out = None
    for _ in range(20):
        out = reg.step(ff, weak, closed=True, dt=0.02)
    assert out.engaged and all(out.motors[[0, 2, 3, 4, 5]] > 700) and out.motors[1] == 700
    held = reg.step(ff, weak, closed=False, dt=0.02)
    assert not held.engaged and held.motors.tolist() == out.motors.tolist()  # pinned where it touched
    opened = reg.step(np.full(6, 550.0), weak, closed=False, dt=0.02)
    assert not opened.engaged and opened.motors.tolist() == [550] * 6


def test_a_closure_stops_where_each_finger_touches():
    """The demonstrated ramp goes on to 900; a finger that touches at 400 stays 50 units past it."""
    reg = TactileRegulator(TactileConfig(contact_margin_units=50.0))
    touching = TactileReading(np.array([0.0, 1.0, 0.0, 0.0, 0.0]), np.zeros((5, 2)), np.zeros(5))
    measured = np.full(6, 400.0)
    outs = [reg.step(np.full(6, v), touching, closed=False, dt=0.02, measured=measured) for v in (400, 600, 900)]
    assert [o.motors[2] for o in outs] == [450, 450, 450]  # index pinned
    assert [o.motors[3] for o in outs] == [400, 600, 900]  # middle (no contact) follows the demonstration
    released = [reg.step(np.full(6, v), touching, closed=False, dt=0.02, measured=measured) for v in (850, 700, 300)]
    assert [o.motors[2] for o in released] == [450, 700, 300]  # released once it opens 100 below its peak


def test_an_open_hand_that_touches_something_stays_open():
    """After a release (not closed, the demonstration no longer closing), a new contact pins nothing: a finger
    pinned there would press ``contact_margin_units`` past where it touched."""
    reg = TactileRegulator(TactileConfig(contact_margin_units=50.0))
    touching = TactileReading(np.array([2.0, 2.0, 0.0, 0.0, 0.0]), np.zeros((5, 2)), np.zeros(5))
    for ff, reading in ((300.0, TactileReading.zero()), (0.0, TactileReading.zero()), (0.0, touching), (0.0, touching)):
        out = reg.step(np.full(6, ff), reading, closed=False, dt=0.02, measured=np.full(6, 120.0))
    assert out.motors.tolist() == [0] * 6
    closing = reg.step(np.full(6, 200.0), touching, closed=False, dt=0.02, measured=np.full(6, 120.0))
    assert closing.motors[[0, 2]].tolist() == [170, 170]  # closing again, it stops where it touches


def test_fingers_without_contact_close_until_they_touch():
    reg = TactileRegulator(TactileConfig(seek_units_per_s=800.0))
    out = reg.step(np.full(6, 300.0), TactileReading.zero(), closed=True, dt=0.02)
    assert not out.engaged and out.motors.tolist() == [316, 300, 316, 316, 316, 316]  # thumb aux untouched
    for _ in range(100):
        out = reg.step(np.full(6, 300.0), TactileReading.zero(), closed=True, dt=0.02)
    assert out.motors[[0, 2, 3, 4, 5]].tolist() == [1000] * 5


def test_open_hand_is_not_regulated():
    reg = TactileRegulator()
    out = reg.step(np.full(6, 300.0), TactileReading.zero(), closed=False, dt=0.02)
    assert not out.engaged and out.motors.tolist() == [300] * 6


def test_a_pressed_finger_closes_at_most_the_close_band_past_its_contact_but_the_thumb_may_close_fully():
    """Anti-windup: a finger that never reaches its target (at the object's edge) stops 250 units past contact."""
    cfg = TactileConfig(min_contacts=2, f_min=8.0, f_max=8.0, contact_margin_units=50.0, close_band_units=250.0)
    reg = TactileRegulator(cfg)
    weak = TactileReading(np.array([1.0, 1.0, 1.0, 1.0, 1.0]), np.zeros((5, 2)), np.full(5, 1e-4))
    measured = np.full(6, 300.0)
    out = None
    for _ in range(400):  # 8 s at 7 N short: the integral law alone would reach 1000
        out = reg.step(np.full(6, 700.0), weak, closed=True, dt=0.02, measured=measured)
    assert out.engaged and out.motors[[2, 3, 4, 5]].tolist() == [550] * 4
    assert out.motors[0] == 1000


def test_a_finger_squeezes_at_the_closing_gain_and_yields_at_the_slower_opening_gain():
    """4 N under its 8 N target the index closes 60 * 4 * 0.02 units a tick; 8 N over it, it opens 15 * 8 * 0.02."""
    cfg = TactileConfig(min_contacts=2, f_min=8.0, f_max=8.0, gain_units_per_n_s=60.0, open_gain_units_per_n_s=15.0,
                        contact_margin_units=50.0)
    for index_n, expected in ((4.0, 450 + 10 * 4.8), (16.0, 450 - 10 * 2.4)):
        reg = TactileRegulator(cfg)
        reading = TactileReading(np.array([8.0, index_n, 8.0, 8.0, 8.0]), np.zeros((5, 2)), np.full(5, 1e-4))
        measured = np.full(6, 400.0)
        outs = [reg.step(np.full(6, 700.0), reading, closed=True, dt=0.02, measured=measured) for _ in range(10)]
        assert outs[-1].engaged and outs[-1].motors[2] == round(expected)
        assert outs[-1].motors[[0, 3, 4, 5]].tolist() == [450] * 4  # at their target: held at their contact stop


@pytest.mark.parametrize(
    ("forces_n", "gripped"),
    [
        ((8.0, 8.0, 8.0, 0.0, 0.0), True),  # two fingers and the thumb at the target
        ((8.0, 12.0, 7.2, 0.0, 0.0), True),  # over the target, or under it within the tolerance
        ((19.0, 11.0, 5.0, 5.0, 0.0), False),  # a touching finger 3 N under: not yet gripped
        ((8.0, 0.1, 0.0, 0.0, 0.0), False),  # one contact: not a stable grasp
    ],
)
def test_a_grasp_counts_as_gripped_once_no_touching_finger_presses_under_its_target(forces_n, gripped):
    """Gripped = engaged and every contact within ``grip_tolerance_n`` of f* from below (f* = f_max here)."""
    cfg = TactileConfig(min_contacts=2, f_min=8.0, f_max=8.0, grip_tolerance_n=1.0)
    reg = TactileRegulator(cfg)
    reading = TactileReading(np.array(forces_n), np.zeros((5, 2)), np.full(5, 1e-4))
    reg.step(np.full(6, 700.0), reading, closed=True, dt=0.02)
    assert reg.state.gripped is gripped
    reg.step(np.full(6, 500.0), reading, closed=False, dt=0.02)
    assert reg.state.gripped is False  # an opened hand forgets it


@pytest.mark.parametrize(("aux_pushed_to", "fingers_close"), [(900.0, True), (880.0, True), (860.0, False)])
def test_the_fingers_stop_closing_once_the_thumbs_rotation_is_pushed_back(aux_pushed_to, fingers_close):
    """Under target, the fingers close while the thumb's rotation holds within ``thumb_give_units`` (30) of where
    it stood when the grasp became stable (900); pushed back further, they hold."""
    reg = TactileRegulator(TactileConfig(min_contacts=2, f_min=8.0, f_max=8.0, thumb_give_units=30.0))
    under = TactileReading(np.array([8.0, 6.0, 6.0, 0.0, 0.0]), np.zeros((5, 2)), np.full(5, 1e-4))
    measured = np.array([400.0, 900.0, 400.0, 400.0, 400.0, 400.0])
    first = reg.step(np.full(6, 700.0), under, closed=True, dt=0.02, measured=measured)
    assert reg.state.thumb_anchor_units == 900.0
    measured[1] = aux_pushed_to
    outs = [reg.step(np.full(6, 700.0), under, closed=True, dt=0.02, measured=measured) for _ in range(10)]
    assert bool(outs[-1].motors[2] > first.motors[2]) is fingers_close
    assert outs[-1].motors[2] >= first.motors[2]  # held, not opened, while under target


def test_the_regulators_summary_is_json_and_reports_the_step_it_follows():
    import json

    reg = TactileRegulator(TactileConfig(min_contacts=2, f_min=8.0, f_max=8.0, thumb_give_units=30.0))
    under = TactileReading(np.array([8.0, 6.0, 6.0, 0.0, 0.0]), np.zeros((5, 2)), np.full(5, 1e-4))
    measured = np.array([400.0, 900.0, 400.0, 400.0, 400.0, 400.0])
    ff = np.full(6, 700.0)
    out = reg.step(ff, under, closed=True, dt=0.02, measured=measured)
    held = json.loads(json.dumps(reg.summary(out, ff, measured)))
    assert held["engaged"] and not held["gripped"] and held["f_star_n"] == 8.0
    assert held["contacts"] == [True, True, True, False, False]
    assert held["command_units"] == [int(u) for u in out.motors] and held["thumb_anchor_units"] == 900.0
    assert held["cap_units"][2] is not None and held["cap_units"][4] is None and not held["thumb_gives"]
    measured[1] = 860.0
    assert reg.summary(reg.step(ff, under, True, 0.02, measured), ff, measured)["thumb_gives"]
