import numpy as np

from praxis_cli.compile.objects import carried_poses, relative_pose
from praxis_cli.geometry import SE3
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
