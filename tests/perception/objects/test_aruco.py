import cv2
import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.perception.objects import MarkerSpec, ObjectTracker
from praxis_cli.perception.objects.aruco import marker_object_points

K = np.array([[605.0, 0, 320.0], [0, 605.0, 240.0], [0, 0, 1]])


def _render(T_camera_marker: np.ndarray, size_m: float, marker_id: int = 7) -> np.ndarray:
    """A 640x480 image of a DICT_4X4_50 marker (with white margin) warped by the homography of its pose."""
    d = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50)
    inner = 6 * 20
    img = np.pad(cv2.aruco.generateImageMarker(d, marker_id, inner), 20, constant_values=255)
    h = size_m / 2 * (inner + 40) / inner
    src = np.float32([[0, 0], [inner + 40, 0], [inner + 40, inner + 40], [0, inner + 40]])
    corners3 = np.array([[-h, h, 0], [h, h, 0], [h, -h, 0], [-h, -h, 0]])
    p = (T_camera_marker[:3, :3] @ corners3.T).T + T_camera_marker[:3, 3]
    dst = np.float32((K @ p.T).T[:, :2] / p[:, 2:])
    H = cv2.getPerspectiveTransform(src, dst)
    gray = cv2.warpPerspective(img, H, (640, 480), borderValue=128, flags=cv2.INTER_LINEAR)
    return np.repeat(gray[:, :, None], 3, axis=2)


def test_pnp_recovers_a_known_marker_pose_and_depth_refines_it() -> None:
    T = SE3.from_rpy_xyz((np.pi + 0.4, 0.2, 0.1), (0.05, -0.03, 0.5)).as_matrix()
    image = _render(T, 0.05)
    T_object_marker = SE3.from_translation((0.0, 0.0, 0.02)).as_matrix()
    tracker = ObjectTracker([MarkerSpec("box", "DICT_4X4_50", 7, 0.05, T_object_marker)], K, [0.0] * 5)
    depth = np.zeros((480, 640), dtype=np.uint16)
    tracker.observe(0, image, None)
    # Depth of the true marker plane on every pixel ray (z of the ray/plane intersection) [mm].
    uv = np.stack(np.meshgrid(np.arange(640), np.arange(480)), -1).reshape(-1, 2)
    rays = np.linalg.solve(K, np.vstack([uv.T, np.ones(len(uv))])).T
    n, o = T[:3, 2], T[:3, 3]
    depth[:] = np.round(1000 * (n @ o) / (rays @ n)).reshape(480, 640).astype(np.uint16)
    tracker.observe(1, image, depth)
    obs = tracker.result()
    assert obs.seen("box") == 2
    expected = T @ np.linalg.inv(T_object_marker)
    for k in range(2):
        got = obs.T_camera_object["box"][k]
        assert np.linalg.norm(got[:3, 3] - expected[:3, 3]) < 0.005
        angle = np.arccos(np.clip((np.trace(got[:3, :3].T @ expected[:3, :3]) - 1) / 2, -1, 1))
        assert np.degrees(angle) < 2.0
    assert np.linalg.norm(obs.T_camera_object["box"][1][:3, 3] - expected[:3, 3]) < 0.003
    assert marker_object_points(0.05).shape == (4, 3)


def _plane_depth(T_camera_plane: np.ndarray) -> np.ndarray:
    """(480, 640) uint16 depth [mm] of the plane z = 0 of ``T_camera_plane``."""
    u, v = np.meshgrid(np.arange(640.0), np.arange(480.0))
    rays = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], axis=-1)
    n, o = T_camera_plane[:3, 2], T_camera_plane[:3, 3]
    return np.round(1000 * (n @ o) / (rays @ n)).astype(np.uint16)


def test_depth_picks_the_ippe_solution_the_surface_agrees_with_and_rejects_a_disagreeing_one() -> None:
    from praxis_cli.perception.objects.aruco import marker_pose_candidates, marker_pose_with_depth

    T = SE3.from_rpy_xyz((np.pi + 0.3, 0.1, 0.0), (0.02, 0.0, 0.6)).as_matrix()
    p = (T[:3, :3] @ marker_object_points(0.03).T).T + T[:3, 3]
    corners = (K @ p.T).T[:, :2] / p[:, 2:]
    candidates = marker_pose_candidates(corners, 0.03, K, np.zeros(5))
    assert len(candidates) == 2
    for depth_of in candidates:
        chosen = marker_pose_with_depth(corners, 0.03, K, np.zeros(5), _plane_depth(depth_of))
        assert chosen is not None and np.allclose(chosen[:3, :3], depth_of[:3, :3], atol=1e-6)
    tilted = T @ SE3.from_rpy_xyz((0.0, 1.0, 0.0), (0.0, 0.0, 0.0)).as_matrix()  # ratios spread ~2 %
    assert marker_pose_with_depth(corners, 0.03, K, np.zeros(5), _plane_depth(tilted)) is None
