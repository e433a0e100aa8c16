"""A carry from one anchor to another: where it is headed, and its waypoints moved over toward the destination."""

from types import SimpleNamespace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.geometry import SE3, Side
from praxis_cli.runtime.held_targets import (
    HELD_SPINS_DEG,
    PUT_DOWN_SHIFTS_M,
    carry_destination,
    held_fallbacks,
    put_down_offset,
    toward_destination,
)
from praxis_cli.runtime.schedule import build_schedule
from tests.runtime.fakes import task_skill


def _pose(rng: np.random.Generator) -> SE3:
    return SE3.from_rpy_xyz(rng.uniform(-np.pi, np.pi, 3), rng.uniform(-0.5, 0.5, 3))


def test_hand_overs_left_carry_is_headed_for_the_tray_and_its_share_grows_to_the_place():
    schedule = build_schedule(task_skill("hand_over"))
    kfs, anchors = schedule.keyframes[Side.LEFT], schedule.anchors[Side.LEFT]
    headed = {i: d for i in range(len(kfs)) if (d := carry_destination(anchors, kfs, i)) is not None}
    assert headed and {name for name, _ in headed.values()} == {"tray"}
    shares = [share for _, share in headed.values()]
    assert all(0.0 <= s <= 1.0 for s in shares) and shares == sorted(shares) and shares[-1] > 0.5
    assert all(anchors[i].object == "cup" for i in headed)
    assert not any(carry_destination(schedule.anchors[Side.RIGHT], schedule.keyframes[Side.RIGHT], i)
                   for i in range(len(schedule.keyframes[Side.RIGHT])))  # its anchors are all on the cup


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_toward_destination_runs_from_the_anchored_target_to_the_destinations_relation(seed):
    rng = np.random.default_rng(seed)
    T_centric, T_ee_held, T_destination, demo_held, demo_tray = (_pose(rng) for _ in range(5))
    kf = SimpleNamespace(object_poses={"cup": SimpleNamespace(to_se3=lambda: demo_held),
                                       "tray": SimpleNamespace(to_se3=lambda: demo_tray)})
    held = ("cup", T_ee_held)
    at = {s: toward_destination(T_centric, held, kf, T_destination, "tray", s) for s in (0.0, 0.5, 1.0)}
    assert at[0.0] is T_centric
    cup_at_end = at[1.0] @ T_ee_held
    expected = T_destination @ demo_tray.inverse() @ demo_held  # the cup where the demo had it relative to the tray
    assert np.allclose(cup_at_end.as_matrix(), expected.as_matrix(), atol=1e-9)
    start, mid = T_centric @ T_ee_held, at[0.5] @ T_ee_held
    assert np.allclose(mid.translation, 0.5 * (start.translation + expected.translation), atol=1e-9)


def test_toward_destination_keeps_the_target_without_a_demonstrated_destination_pose():
    rng = np.random.default_rng(0)
    T_centric = _pose(rng)
    kf = SimpleNamespace(object_poses={"cup": SimpleNamespace(to_se3=lambda: SE3.identity())})
    assert toward_destination(T_centric, ("cup", _pose(rng)), kf, _pose(rng), "tray", 0.7) is T_centric


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_a_put_down_stands_upright_nearer_the_arm_before_it_is_tilted(seed):
    rng = np.random.default_rng(seed)
    T_centric, T_ee_held, T_wrist = (_pose(rng) for _ in range(3))
    toward = np.array([*rng.normal(size=2), 0.0])
    toward /= np.linalg.norm(toward)
    goal = T_centric @ T_ee_held
    plain = held_fallbacks(T_centric, ("cup", T_ee_held), T_wrist, round_held=True)
    out = held_fallbacks(T_centric, ("cup", T_ee_held), T_wrist, round_held=True, toward=toward)
    n_spins, n_shifts = len(HELD_SPINS_DEG), len(PUT_DOWN_SHIFTS_M) * (1 + len(HELD_SPINS_DEG))
    assert len(out) == len(plain) + n_shifts
    assert [n for _, n in out[:n_spins]] == [n for _, n in plain[:n_spins]]
    assert [n for _, n in out[n_spins + n_shifts:]] == [n for _, n in plain[n_spins:]]  # the tilts come last
    for j, (T, note) in enumerate(out[n_spins:n_spins + n_shifts]):
        placed = T @ T_ee_held
        shift = PUT_DOWN_SHIFTS_M[j // (1 + n_spins)]
        assert np.allclose(placed.translation, goal.translation + shift * toward, atol=1e-9)
        assert np.allclose(placed.rotation.as_matrix()[:, 2], goal.rotation.as_matrix()[:, 2], atol=1e-9)
        assert "nearer the arm" in note


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_the_put_down_offset_is_the_level_move_of_the_object_and_none_for_a_turn_or_a_tilt(seed):
    rng = np.random.default_rng(seed)
    T_first, T_ee_held = _pose(rng), _pose(rng)
    goal = T_first @ T_ee_held
    level = np.array([*rng.uniform(-0.06, 0.06, size=2), 0.0])
    moved = SE3.from_translation(level + (0.0, 0.0, rng.uniform(-0.02, 0.02))) @ goal
    offset = put_down_offset(T_first, moved @ T_ee_held.inverse(), T_ee_held)
    if np.linalg.norm(level) > 1e-3:
        assert offset is not None and np.allclose(offset, level, atol=1e-9)
    turned = goal @ SE3.from_rpy_xyz((0.0, 0.0, rng.uniform(-np.pi, np.pi)), (0.0, 0.0, 0.0))
    assert put_down_offset(T_first, turned @ T_ee_held.inverse(), T_ee_held) is None  # same place, upright
    tilted = SE3.from_translation(level) @ goal @ SE3.from_rpy_xyz((np.deg2rad(5.0), 0.0, 0.0), (0.0, 0.0, 0.0))
    assert put_down_offset(T_first, tilted @ T_ee_held.inverse(), T_ee_held) is None  # not as upright
