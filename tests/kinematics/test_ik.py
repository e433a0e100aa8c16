"""Per-arm IK: converges on reachable targets, never claims success on unreachable ones."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics, IKOptions


@pytest.fixture(scope="module")
def kin() -> ArmKinematics:
    return ArmKinematics()


@pytest.mark.parametrize("side", ["left", "right"])
def test_converges_on_fk_generated_targets_from_cold_start(kin, side) -> None:
    lo, hi = kin.limits(side)
    rng = np.random.default_rng(3)
    results = [kin.solve_ik(kin.forward(rng.uniform(lo, hi), side), side) for _ in range(60)]
    assert sum(r.success for r in results) >= 58
    for r in results:
        if r.success:
            assert r.position_error_m <= 1e-4 and r.rotation_error_rad <= 1e-3
            assert kin.within_limits(r.q, side)


def test_solution_reproduces_the_target_pose(kin) -> None:
    q = kin.nominal("left") + 0.2
    target = kin.forward(q, "left")
    result = kin.solve_ik(target, "left", q_init=kin.nominal("left"))
    pos, rot = kin.forward(result.q, "left").distance_to(target)
    assert result.success and pos == pytest.approx(result.position_error_m, abs=1e-12)
    assert rot < 1e-3


def test_warm_start_converges_in_few_iterations(kin) -> None:
    q = kin.nominal("right")
    result = kin.solve_ik(kin.forward(q + 0.01, "right"), "right", q_init=q)
    assert result.success and result.iterations <= 5 and result.restarts == 0


@pytest.mark.parametrize("side", ["left", "right"])
def test_target_5_cm_out_of_reach_is_reported_as_failure(kin, side) -> None:
    # Straighten the arm sideways: the farthest reach along robot y, then push the target 5 cm further.
    T = kin.forward(kin.nominal(side), side)
    shoulder = np.array([0.0, 0.1 if side == "left" else -0.1, 0.29])
    reach = max(
        np.linalg.norm(kin.forward(q, side).translation - shoulder)
        for q in np.random.default_rng(0).uniform(*kin.limits(side), size=(2000, 7))
    )
    direction = (T.translation - shoulder) / np.linalg.norm(T.translation - shoulder)
    target = SE3.from_rotation_translation(T.rotation, shoulder + direction * (reach + 0.05))
    result = kin.solve_ik(target, side, options=IKOptions(max_restarts=5))
    assert not result.success
    assert result.position_error_m > 0.04


def test_waist_model_has_ten_joints_and_reaches_targets() -> None:
    kin = ArmKinematics(with_waist=True)
    assert kin.joint_names("left")[:3] == ("waist_yaw_joint", "waist_roll_joint", "waist_pitch_joint")
    q = kin.nominal("left") + 0.1
    assert kin.solve_ik(kin.forward(q, "left"), "left").success


def test_joint_limit_violation_is_detected(kin) -> None:
    lo, hi = kin.limits("left")
    q = (lo + hi) / 2
    assert kin.within_limits(q, "left")
    q[3] = hi[3] + 0.01
    assert not kin.within_limits(q, "left")


def test_unknown_side_raises_invalid_input(kin) -> None:
    from praxis_cli.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match="expected one of left, right"):
        kin.forward(np.zeros(7), "middle")
