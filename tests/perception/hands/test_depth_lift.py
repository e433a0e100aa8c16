from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SO3
from praxis_cli.perception.hands.depth_lift import BRIDGED_WEIGHT, SURFACE_OFFSET_M, lift_landmarks
from tests.perception.hands.clips import INTRINSICS, make_clip, project


def _scene(points: np.ndarray) -> np.ndarray:
    """Depth [mm]: far background, a 7x7 skin patch (joint depth minus its offset) at each landmark."""
    depth = np.full((INTRINSICS.height, INTRINSICS.width), 1500, dtype=np.uint16)
    for (u, v), z, offset in zip(
        np.rint(project(points)).astype(int), points[:, 2], SURFACE_OFFSET_M, strict=True
    ):
        depth[v - 3 : v + 4, u - 3 : u + 4] = np.uint16(round((z - offset) * 1000))
    return depth


def _hand():
    clip = make_clip(1, seed=9)
    points = clip.landmarks_camera[0]
    world = (points - points.mean(axis=0)) @ SO3.from_rpy(0.3, -0.5, 1.0).as_matrix().T  # arbitrary frame
    return points, world


def test_clean_depth_lifts_to_the_joint_centres() -> None:
    points, world = _hand()
    lift = lift_landmarks(project(points), _scene(points), INTRINSICS, world)
    assert lift.agreement == 1.0
    np.testing.assert_allclose(lift.points_camera, points, atol=0.002)


def test_depth_outliers_are_rejected_and_bridged() -> None:
    points, world = _hand()
    depth = _scene(points)
    for k, change_mm in ((8, -60), (12, +45)):  # fingertips over a near object / the wrong surface
        u, v = np.rint(project(points[k])).astype(int)
        depth[v - 3 : v + 4, u - 3 : u + 4] += np.uint16(change_mm) if change_mm > 0 else 0
        if change_mm < 0:
            depth[v - 3 : v + 4, u - 3 : u + 4] -= np.uint16(-change_mm)
    lift = lift_landmarks(project(points), depth, INTRINSICS, world)
    assert lift.weight[8] == BRIDGED_WEIGHT and lift.weight[12] == BRIDGED_WEIGHT
    assert np.linalg.norm(lift.points_camera[[8, 12]] - points[[8, 12]], axis=1).max() < 0.01
    assert lift.agreement == 19 / 21


def test_holes_are_bridged_from_the_hand_shape() -> None:
    points, world = _hand()
    depth = _scene(points)
    for k in (4, 20):
        u, v = np.rint(project(points[k])).astype(int)
        depth[v - 4 : v + 5, u - 4 : u + 5] = 0
    lift = lift_landmarks(project(points), depth, INTRINSICS, world)
    assert list(np.flatnonzero(lift.weight < 1.0)) == [4, 20]
    assert np.linalg.norm(lift.points_camera[[4, 20]] - points[[4, 20]], axis=1).max() < 0.01


def test_without_a_shape_far_depths_are_dropped_not_bridged() -> None:
    points, _ = _hand()
    depth = _scene(points)
    u, v = np.rint(project(points[8])).astype(int)
    depth[v - 3 : v + 4, u - 3 : u + 4] = 1500
    lift = lift_landmarks(project(points), depth, INTRINSICS, None)
    assert lift.weight[8] == 0.0 and np.all(np.isnan(lift.points_camera[8]))
    assert np.sum(lift.weight) == 20
