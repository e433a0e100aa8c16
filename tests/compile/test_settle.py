"""One grasp pose over a closure onto an object (compile/settle.py)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.compile.events import Event
from praxis_cli.compile.settle import SETTLE_LEAD_S, SETTLE_M, arrival_start, one_pose, settled_grasps
from praxis_cli.geometry import SE3

DT = 1.0 / 15.0


def _poses(n, rng, drift_m=0.0, drift_deg=0.0, start=0):
    """n EE poses at rest from ``start`` on (before it 20 cm away, arriving), drifting linearly after it."""
    out = []
    for i in range(n):
        s = max(0, i - start) / max(1, n - 1 - start)
        rpy = np.deg2rad([drift_deg * s, 0.0, 0.0]) + rng.normal(0, 1e-3, 3)
        xyz = np.array([0.4, 0.1, 0.9]) + [drift_m * s, 0.0, 0.0] + (0.2 if i < start else 0.0)
        out.append(SE3.from_rpy_xyz(tuple(rpy), tuple(xyz)).as_matrix())
    return np.array(out)


def _cup(n, moving_m=0.0):
    """(n, 1, 3) origin track of a cup 10 cm from the hand, moving along y by ``moving_m`` in all."""
    return {"cup": np.array([[[0.45, 0.1 + moving_m * i / max(1, n - 1), 0.8]] for i in range(n)])}


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**16), drift=st.floats(0.0, 0.015))
def test_a_drifting_wrist_closing_on_a_resting_cup_gets_one_pose(seed, drift):
    rng = np.random.default_rng(seed)
    T = _poses(20, rng, drift_m=drift, drift_deg=10 * drift / 0.015, start=4)
    out = settled_grasps(T, np.arange(20) * DT, [(8, 15, 0.3)], [Event(15, "contact", "cup")], _cup(20))
    window = out[4:16]
    assert np.allclose(window, window[0], atol=1e-12)  # the arrival (from sample 4) and the closure
    assert np.array_equal(out[:4], T[:4]) and np.array_equal(out[16:], T[16:])
    R = window[0, :3, :3]
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.linalg.det(R) == pytest.approx(1.0)
    mean_xyz = T[4:16, :3, 3].mean(axis=0)
    assert np.allclose(window[0, :3, 3], mean_xyz, atol=1e-12)


def test_a_cup_moving_while_the_hand_closes_carries_the_grasp():
    rng = np.random.default_rng(3)
    cup = _cup(20, moving_m=0.05)
    T = _poses(20, rng, start=4)
    T[:, 1, 3] += cup["cup"][:, 0, 1] - 0.1  # the hand follows the cup
    out = settled_grasps(T, np.arange(20) * DT, [(8, 15, 0.3)], [Event(15, "contact", "cup")], cup)
    offsets = out[4:16, :3, 3] - cup["cup"][4:16, 0]
    assert np.allclose(offsets, offsets[0], atol=1e-12)
    assert out[15, 1, 3] - out[4, 1, 3] == pytest.approx(cup["cup"][15, 0, 1] - cup["cup"][4, 0, 1])


@pytest.mark.parametrize("stretch, events", [
    ((8, 15, 0.3), [Event(15, "closure_change")]),  # closing away from any object
    ((8, 15, -0.3), [Event(15, "release", "cup")]),  # opening on it
])
def test_only_a_closure_ending_in_a_contact_is_settled(stretch, events):
    T = _poses(20, np.random.default_rng(1), drift_m=0.01, start=4)
    assert np.array_equal(settled_grasps(T, np.arange(20) * DT, [stretch], events, _cup(20)), T)


def test_the_arrival_reaches_back_only_over_nearby_poses_and_the_lead_time():
    T = _poses(40, np.random.default_rng(2), start=5)
    t = np.arange(40) * DT
    assert arrival_start(T, t, 12) == 5  # the samples before 5 are 20 cm away
    lead = int(np.floor(SETTLE_LEAD_S / DT))
    assert arrival_start(T, t, 30) == 30 - lead
    T[25, 0, 3] += 1.5 * SETTLE_M
    assert arrival_start(T, t, 30) == 26


def test_one_pose_of_identical_poses_is_that_pose():
    T = np.repeat(SE3.from_rpy_xyz((0.3, -0.2, 1.0), (0.1, 0.2, 0.3)).as_matrix()[None], 6, axis=0)
    assert np.allclose(one_pose(T, np.zeros((6, 3))), T, atol=1e-12)
