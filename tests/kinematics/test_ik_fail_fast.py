"""IK fails fast where it is futile (reach bound, stalled attempts) and finds the nearest reachable pose."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics, IKOptions

METRIC = 0.05 / 0.35  # m/rad, the repair's default weighting


@pytest.fixture(scope="module")
def kin() -> ArmKinematics:
    return ArmKinematics()


@pytest.fixture(scope="module")
def stretched(kin) -> np.ndarray:
    """(7,) right-arm configuration [rad] of 2,000 seeded draws whose wrist is farthest out (smallest margin)."""
    lo, hi = kin.limits("right")
    rng = np.random.default_rng(2)
    draws = [rng.uniform(lo, hi) for _ in range(2000)]
    return min(draws, key=lambda q: kin.reach_margin(kin.forward(q, "right"), "right"))


def _pushed(kin: ArmKinematics, q: np.ndarray, distance_m: float) -> SE3:
    """The EE pose at ``q`` moved ``distance_m`` farther from the shoulder (rotation kept)."""
    T = kin.forward(q, "right")
    shoulder = _shoulder()
    away = (T.translation - shoulder) / np.linalg.norm(T.translation - shoulder)
    return SE3.from_rotation_translation(T.rotation, T.translation + distance_m * away)


def _shoulder() -> np.ndarray:
    from praxis_cli.robots.assembly import g1_revo2_model
    from praxis_cli.robots.frames import link_transform

    return link_transform(g1_revo2_model(), "right_shoulder_pitch_link", {})[:3, 3]


@pytest.mark.parametrize("side", ["left", "right"])
def test_reach_bound_never_rejects_a_reachable_target(kin, side) -> None:
    lo, hi = kin.limits(side)
    rng = np.random.default_rng(11)
    margins = [kin.reach_margin(kin.forward(rng.uniform(lo, hi), side), side) for _ in range(3000)]
    assert min(margins) >= 0.0


def test_reach_bound_is_tight_enough_to_reject_a_target_5_cm_out(kin, stretched) -> None:
    target = _pushed(kin, stretched, 0.05)
    assert kin.reach_margin(target, "right") < 0
    result = kin.solve_ik(target, "right")
    assert not result.success and result.restarts == 0
    residual = kin.forward(result.q, "right").distance_to(target)
    assert residual[0] == pytest.approx(result.position_error_m, abs=1e-9)


def test_stalled_attempts_stop_early_and_return_their_best_iterate(kin) -> None:
    T = kin.forward(kin.nominal("right"), "right")  # the right hand 30 cm to the left: within the bound, unreachable
    target = SE3.from_rotation_translation(T.rotation, T.translation + np.array([0.0, 0.3, 0.0]))
    assert kin.reach_margin(target, "right") > 0
    quick = kin.solve_ik(target, "right", options=IKOptions(max_restarts=4))
    full = kin.solve_ik(target, "right", options=IKOptions(max_restarts=4, stall_iterations=0))
    assert not quick.success and quick.iterations < full.iterations
    residual = kin.forward(quick.q, "right").distance_to(target)
    assert residual[0] == pytest.approx(quick.position_error_m, abs=1e-9)
    assert residual[1] == pytest.approx(quick.rotation_error_rad, abs=1e-9)


def test_stall_detection_does_not_change_converging_solves(kin) -> None:
    lo, hi = kin.limits("left")
    rng = np.random.default_rng(5)
    for _ in range(40):
        target, start = kin.forward(rng.uniform(lo, hi), "left"), rng.uniform(lo, hi)
        a = kin.solve_ik(target, "left", start)
        b = kin.solve_ik(target, "left", start, IKOptions(stall_iterations=0))
        assert a.success == b.success
        if b.success:
            assert np.array_equal(a.q, b.q)


def test_nearest_reachable_reaches_a_reachable_target(kin) -> None:
    q = kin.nominal("right") + np.array([-0.6, -0.2, 0.1, 0.5, 0.0, 0.1, 0.0])
    near = kin.nearest_reachable(kin.forward(q, "right"), "right", [kin.nominal("right")], METRIC)
    assert near.reached and near.position_m <= 1e-4 and near.rotation_rad <= 1e-3


def test_nearest_reachable_is_no_farther_than_its_starts_and_deterministic(kin, stretched) -> None:
    target = _pushed(kin, stretched, 0.06)
    starts = [kin.nominal("right"), stretched]
    near = kin.nearest_reachable(target, "right", starts, METRIC)
    again = kin.nearest_reachable(target, "right", starts, METRIC)
    assert np.array_equal(near.q, again.q)
    assert not near.reached and kin.within_limits(near.q, "right")
    pos, rot = kin.forward(near.q, "right").distance_to(target)
    assert (pos, rot) == pytest.approx((near.position_m, near.rotation_rad), abs=1e-9)
    for start in starts:
        p, r = kin.forward(start, "right").distance_to(target)
        assert pos**2 + (METRIC * rot) ** 2 <= p**2 + (METRIC * r) ** 2
    assert pos < 0.06 + 1e-9  # no farther than the drawn pose it was pushed from
