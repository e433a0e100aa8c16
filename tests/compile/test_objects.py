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
