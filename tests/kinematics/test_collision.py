"""Self-collision on primitives with the committed filter: nominal pose clear, hand-in-torso detected."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics, SelfCollisionChecker
from praxis_cli.kinematics.collision import ee_fixed_links, without_hand_contacts, zero_configuration
from praxis_cli.kinematics.filter_generation import generate_collision_filter
from praxis_cli.kinematics.verify import set_arm
from praxis_cli.robots import FULL_JOINT_NAMES, load_collision_filter

IDX = {n: i for i, n in enumerate(FULL_JOINT_NAMES)}


def _pose(**angles: float) -> np.ndarray:
    q = zero_configuration()
    for side, sign in (("left", 1.0), ("right", -1.0)):
        for joint, v in (("shoulder_pitch", 0.2), ("shoulder_roll", 0.2 * sign), ("elbow", 1.28)):
            q[IDX[f"{side}_{joint}_joint"]] = v
    for name, v in angles.items():
        q[IDX[f"{name}_joint"]] = v
    return q


@pytest.fixture(scope="module")
def checker() -> SelfCollisionChecker:
    return SelfCollisionChecker()


def test_clearance_is_positive_at_the_nominal_pose(checker) -> None:
    report = checker.check(_pose())
    assert report.collision_free and report.colliding_pairs == ()
    assert report.min_clearance_m > 0.0


def test_hand_driven_into_the_torso_is_detected(checker) -> None:
    q = _pose(left_shoulder_roll=-0.6, left_shoulder_yaw=-0.5, left_elbow=1.5)
    report = checker.check(q)
    assert not report.collision_free and report.min_clearance_m < 0
    assert any("torso_link" in pair for pair in report.colliding_pairs)
    assert checker.in_collision(q)


def test_hand_hand_contact_is_detected(checker) -> None:
    from praxis_cli.geometry import SE3
    from praxis_cli.kinematics import ArmKinematics
    from praxis_cli.kinematics.verify import set_arm

    kin, q = ArmKinematics(), _pose()
    for side, y in (("left", 0.01), ("right", -0.01)):
        nominal = kin.forward(kin.nominal(side), side)
        target = SE3.from_rotation_translation(nominal.rotation, (0.30, y, 0.12))
        set_arm(q, kin, side, kin.solve_ik(target, side).q)
    report = checker.check(q)
    assert not report.collision_free
    assert any(a.startswith("left") and b.startswith("right") for a, b in report.colliding_pairs)


def test_committed_filter_equals_a_fresh_regeneration() -> None:
    committed = load_collision_filter()
    fresh = generate_collision_filter(committed.samples, committed.seed)
    assert fresh == committed
    assert committed.samples >= 1000


def test_filter_contains_adjacent_and_hand_pairs_only_by_rule() -> None:
    filt = load_collision_filter()
    reasons = dict(zip(filt.pairs, filt.reasons, strict=True))
    assert reasons[("left_hand_base_link", "left_wrist_yaw_link")] == "adjacent"
    assert reasons[("left_index_distal_link", "left_thumb_distal_link")] == "same_hand"
    assert ("left_hand_base_link", "right_hand_base_link") not in reasons
    assert not any(a.startswith("left_") and b.startswith("right_") for a, b in filt.pairs)
    assert ("pelvis", "torso_link") in reasons


def _random_configurations(n: int, seed: int = 3) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.uniform(-1.2, 1.2, len(FULL_JOINT_NAMES)) * (k % 3) / 2 for k in range(n)]


def test_memoised_yes_no_answers_equal_fresh_queries_in_any_order() -> None:
    qs = _random_configurations(40)
    memo, fresh = SelfCollisionChecker(), SelfCollisionChecker(cache_size=0)
    forward = [memo.in_collision(q) for q in qs]
    assert [memo.in_collision(q) for q in reversed(qs)] == forward[::-1]
    assert [fresh.in_collision(q) for q in qs] == forward
    assert any(forward) and not all(forward)


def test_report_agrees_with_every_pair_distance() -> None:
    checker = SelfCollisionChecker()
    for q in _random_configurations(30):
        report = checker.check(q)
        dist = np.array([r.min_distance for r in checker._gdata.distanceResults])
        assert report.min_clearance_m == dist.min()
        assert report.closest_pair == checker._pair_links(int(np.argmin(dist)))
        assert report.collision_free == (dist.min() > 0.0) == (not report.colliding_pairs)
        assert report.collision_free == (not checker.in_collision(q))


def _hand_over_configuration() -> np.ndarray:
    """Both arms at a Hand Over meeting point: the left's palm over the right's upright one, thumbs touching."""
    kin = ArmKinematics()
    right = SE3.from_rpy_xyz((np.deg2rad(-90.0), 0.0, 0.0), (0.315, -0.064, 0.20))
    left = SE3.from_rpy_xyz((np.deg2rad(150.0), 0.0, np.deg2rad(-40.0)), (0.34, 0.006, 0.28))
    q = zero_configuration()
    for side, T in (("left", left), ("right", right)):
        result = kin.solve_ik(T, side, None)
        assert result.success
        set_arm(q, kin, side, result.q)
    return q


def test_contacts_between_the_two_hands_are_left_out_of_skill_checks_and_nothing_else(checker) -> None:
    q = _hand_over_configuration()
    full = checker.check(q)
    hand = lambda side, link: link in ee_fixed_links(side)  # noqa: E731
    between = [(hand("left", a) and hand("right", b)) or (hand("right", a) and hand("left", b))
               for a, b in full.colliding_pairs]
    assert between and all(between)
    lenient = SelfCollisionChecker(without_hand_contacts())
    assert lenient.check(q).collision_free and not lenient.in_collision(q)
    base, lenient_pairs = set(load_collision_filter().pairs), set(without_hand_contacts().pairs)
    assert base < lenient_pairs
    assert all({hand("left", a), hand("left", b)} == {True, False} and (hand("right", a) or hand("right", b))
               for a, b in lenient_pairs - base)
