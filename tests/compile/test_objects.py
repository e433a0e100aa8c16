import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.compile.objects import carried_poses, relative_pose
from praxis_cli.geometry import SE3, SO3
from praxis_cli.perception.objects import ObjectObservations


def test_delta_t_maps_back_to_the_ee_pose() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        T_o, T_a = SE3.exp(rng.normal(size=6)).as_matrix(), SE3.exp(rng.normal(size=6)).as_matrix()
        np.testing.assert_allclose(T_o @ relative_pose(T_o, T_a), T_a, atol=1e-9)


def test_a_held_object_out_of_view_moves_with_the_hand_and_an_unheld_one_stays() -> None:
    rng = np.random.default_rng(4)
    T_rc = SE3.exp(rng.normal(size=6)).as_matrix()
    T_ee = {f: SE3.exp(rng.normal(size=6)).as_matrix() for f in range(20)}
    T_ee_obj = SE3.exp(rng.normal(size=6) * 0.1).as_matrix()  # the grasp, fixed while held
    seen = np.array([2, 3, 4, 18])  # out of view over frames 5-17
    T_co = np.stack([np.linalg.inv(T_rc) @ T_ee[f] @ T_ee_obj for f in seen])
    obs = ObjectObservations({"cup": seen}, {"cup": T_co})
    stale = {"cup": T_rc @ T_co[2]}
    out = carried_poses(stale, {"cup": (2, None)}, obs, 15, T_ee.get, T_rc)
    np.testing.assert_allclose(out["cup"], T_ee[15] @ T_ee_obj, atol=1e-9)
    assert carried_poses(stale, {}, obs, 15, T_ee.get, T_rc)["cup"] is stale["cup"]
    assert carried_poses(stale, {"cup": (2, None)}, obs, 5, T_ee.get, T_rc)["cup"] is stale["cup"]  # seen 1 frame ago
    moved = T_co.copy()
    moved[-1, :3, 3] += 0.05  # the next sighting disagrees with the carry: the grasp slipped or was missed
    slipped = ObjectObservations({"cup": seen}, {"cup": moved})
    assert carried_poses(stale, {"cup": (2, None)}, slipped, 15, T_ee.get, T_rc)["cup"] is stale["cup"]


def test_an_object_grasped_out_of_sight_is_carried_from_where_it_rested_at_the_contact() -> None:
    rng = np.random.default_rng(5)
    T_rc = np.eye(4)
    T_ee = {f: SE3.exp(rng.normal(size=6)).as_matrix() for f in range(20)}
    T_rest = SE3.exp(rng.normal(size=6)).as_matrix()
    T_placed = T_ee[14] @ np.linalg.inv(T_ee[8]) @ T_rest  # let go at frame 14, seen again at 16
    obs = ObjectObservations({"block": np.array([1, 2, 16])}, {"block": np.stack([T_rest, T_rest, T_placed])})
    out = carried_poses({"block": T_rest}, {"block": (8, 14)}, obs, 12, T_ee.get, T_rc)
    np.testing.assert_allclose(out["block"], T_ee[12] @ np.linalg.inv(T_ee[8]) @ T_rest, atol=1e-9)


def test_an_object_rests_between_a_release_and_the_next_contact() -> None:
    from praxis_cli.compile.objects import rest_interval

    holds = [(10, 20), (30, None)]
    assert rest_interval(5, holds) == (0, 10)
    assert rest_interval(10, holds) == (0, 10)  # the hand closes on it: still at rest
    assert rest_interval(15, holds) is None
    assert rest_interval(20, holds) == (20, 30)  # let go: at rest again
    assert rest_interval(31, holds) is None  # never let go
    assert rest_interval(7, []) == (0, np.iinfo(np.int64).max)


def test_an_object_at_rest_has_one_pose_at_every_keyframe_of_its_rest() -> None:
    from praxis_cli.compile.objects import resting_poses

    rng = np.random.default_rng(0)
    frames = np.arange(0, 40)
    noisy = np.stack([SE3.from_rpy_xyz(tuple(rng.normal(0, 0.02, 3)), (0.4 + rng.normal(0, 0.007), 0.1, 0.0))
                      .as_matrix() for _ in frames])
    obs = ObjectObservations({"cup": frames}, {"cup": noisy})
    holds = {"cup": [(25, None)]}
    at = {f: resting_poses({"cup": noisy[f]}, f, holds, obs, np.eye(4))["cup"] for f in (3, 12, 25)}
    assert np.allclose(at[3], at[12]) and np.allclose(at[3], at[25])
    assert np.isclose(at[3][0, 3], np.median(noisy[:26, 0, 3]))
    carried = noisy[30] @ SE3.from_translation((0.0, 0.0, 0.1)).as_matrix()
    assert np.array_equal(resting_poses({"cup": carried}, 30, holds, obs, np.eye(4))["cup"], carried)


def test_a_filtered_pose_over_frames_without_a_sighting_is_none() -> None:
    obs = ObjectObservations({"cup": np.array([2, 3])}, {"cup": np.stack([np.eye(4), np.eye(4)])})
    assert obs.pose_over("cup", 5, 9) is None and obs.pose_over("tray", 0, 9) is None
    assert np.allclose(obs.pose_over("cup", 0, 9), np.eye(4))


@settings(max_examples=60, deadline=None)
@given(yaw=st.floats(-3.1, 3.1), tilt_deg=st.floats(0.0, 9.9), tilt_axis=st.floats(-3.1, 3.1),
       pivot=st.tuples(*[st.floats(-0.1, 0.1)] * 3))
def test_a_nearly_upright_object_at_rest_stands_upright_about_its_markers(yaw, tilt_deg, tilt_axis, pivot) -> None:
    from praxis_cli.compile.objects import stood_upright

    axis = np.array([np.cos(tilt_axis), np.sin(tilt_axis), 0.0])
    tilt = SO3.exp(np.deg2rad(tilt_deg) * axis)
    T = (SE3(tilt @ SO3.from_rpy(0.0, 0.0, yaw), np.array([0.4, -0.1, 0.05]))).as_matrix()
    out = stood_upright(T, np.asarray(pivot))
    np.testing.assert_allclose(out[:3, 2], (0.0, 0.0, 1.0), atol=1e-12)  # upright
    np.testing.assert_allclose(out[:3, :3] @ pivot + out[:3, 3], T[:3, :3] @ pivot + T[:3, 3], atol=1e-12)
    turn = np.arctan2(out[1, 0], out[0, 0]) - yaw  # the yaw is kept, up to what the tilt itself turns
    assert abs(np.angle(np.exp(1j * turn))) <= np.deg2rad(tilt_deg) ** 2 / 2 + 1e-9
    T_over = SE3(SO3.exp(np.deg2rad(10.5) * axis), np.zeros(3)).as_matrix()
    assert np.array_equal(stood_upright(T_over, np.asarray(pivot)), T_over)  # a lying object is kept


def test_an_object_at_rest_never_seen_there_takes_its_nearest_sighting_stood_upright() -> None:
    from praxis_cli.compile.objects import resting_poses

    tilted = SE3(SO3.from_rpy(0.05, 0.0, 0.3), np.array([0.4, 0.1, 0.0])).as_matrix()
    obs = ObjectObservations({"cup": np.array([30])}, {"cup": tilted[None]})
    pivot = np.array([-0.04, 0.0, 0.04])
    out = resting_poses({"cup": tilted}, 10, {"cup": [(20, None)]}, obs, np.eye(4), {"cup": pivot})["cup"]
    np.testing.assert_allclose(out[:3, 2], (0.0, 0.0, 1.0), atol=1e-12)
    np.testing.assert_allclose(out[:3, :3] @ pivot + out[:3, 3], tilted[:3, :3] @ pivot + tilted[:3, 3], atol=1e-12)


def _turned_about(T: np.ndarray, pivot: np.ndarray, rotvec: np.ndarray) -> np.ndarray:
    """``T`` turned by ``rotvec`` (object frame) about its point ``pivot``: a sighting whose rotation is off."""
    turn = SE3.from_translation(pivot) @ SE3(SO3.exp(rotvec), np.zeros(3)) @ SE3.from_translation(-pivot)
    return T @ turn.as_matrix()


def test_a_held_object_is_carried_with_its_rest_rotation_and_its_sighted_position_in_the_hand() -> None:
    """Sightings in the hand turned several degrees about the marker: the carry keeps the rest's rotation."""
    rng = np.random.default_rng(6)
    T_ee = {f: SE3.exp(rng.normal(size=6)).as_matrix() for f in range(30)}
    T_ee_obj = SE3.exp(rng.normal(size=6) * 0.1).as_matrix()  # the grasp, fixed while held from frame 10
    pivot = np.array([-0.04, 0.0, 0.04])
    seen = np.arange(11, 30)
    T_ro = np.stack([_turned_about(T_ee[f] @ T_ee_obj, pivot, rng.normal(0, 0.08, 3)) for f in seen])
    obs = ObjectObservations({"cup": seen}, {"cup": T_ro})
    T_contact = T_ee[10] @ T_ee_obj  # where it rested, well seen before the grasp

    def grasped(name, frame):
        assert (name, frame) == ("cup", 10)
        return T_contact

    out = carried_poses({"cup": T_ro[9]}, {"cup": (10, None)}, obs, 20, T_ee.get, np.eye(4), grasped=grasped,
                        pivots={"cup": pivot})["cup"]
    np.testing.assert_allclose(out[:3, :3], (T_ee[20] @ T_ee_obj)[:3, :3], atol=1e-9)
    error = np.linalg.norm(out[:3, 3] - (T_ee[20] @ T_ee_obj)[:3, 3])
    assert error < 1e-9  # the marker centre is where every sighting put it
    sighted = np.linalg.norm(T_ro[9][:3, 3] - (T_ee[20] @ T_ee_obj)[:3, 3])
    assert sighted > 0.001  # the turned sighting itself had moved the origin


def test_an_object_never_seen_at_rest_rests_where_the_grasping_hand_took_it() -> None:
    from praxis_cli.compile.objects import pivot_in_hand, unseen_rest_pose

    rng = np.random.default_rng(7)
    T_ee = {f: SE3.exp(rng.normal(size=6)).as_matrix() for f in range(30)}
    T_ee_obj = SE3.exp(rng.normal(size=6) * 0.1).as_matrix()
    pivot = np.array([-0.04, 0.0, 0.04])
    seen = np.array([12, 14, 20])  # first seen 2 frames after the contact at 10, already lifted
    obs = ObjectObservations({"cup": seen}, {"cup": np.stack([T_ee[f] @ T_ee_obj for f in seen])})
    pivot_ee = pivot_in_hand("cup", (10, 25), obs, T_ee.get, np.eye(4), pivot)
    np.testing.assert_allclose(pivot_ee, T_ee_obj[:3, :3] @ pivot + T_ee_obj[:3, 3], atol=1e-12)
    assert pivot_in_hand("cup", (20, 25), obs, T_ee.get, np.eye(4), pivot) is None  # no sighting after the contact
    rest = unseen_rest_pose(T_ee[12] @ T_ee_obj, pivot, T_ee[10], pivot_ee)
    expected = T_ee[10] @ T_ee_obj
    np.testing.assert_allclose(rest[:3, :3] @ pivot + rest[:3, 3], expected[:3, :3] @ pivot + expected[:3, 3],
                               atol=1e-12)
