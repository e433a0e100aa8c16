"""ArUco detection and marker pose: OpenCV's ArucoDetector, IPPE_SQUARE PnP, depth refinement.

Marker frame (OpenCV): origin at the marker centre, x right, y up as seen from the front, z out of the
face; corners in the detector's order top-left, top-right, bottom-right, bottom-left. Poses are
``T_camera_marker`` (4, 4) in the colour optical frame (x right, y down, z forward) [m].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

DEPTH_WINDOW_PX = 2
MAX_DEPTH_CORRECTION = 0.15
MAX_DEPTH_DISAGREEMENT = 0.01
"""Largest spread of measured-to-plane depth ratios over a marker's 5 samples (a finger over a corner)."""
"""Largest relative change of the marker distance that depth may make (else PnP is kept)."""


@dataclass(frozen=True)
class MarkerDetection:
    """One detected marker: its id and image corners (4, 2) [px] (TL, TR, BR, BL)."""

    marker_id: int
    corners_px: np.ndarray


SOFT_IMAGE_PARAMETERS: dict[str, float] = {
    "adaptiveThreshWinSizeMin": 5,
    "adaptiveThreshWinSizeMax": 21,
    "adaptiveThreshWinSizeStep": 4,
    "adaptiveThreshConstant": 3,
    "perspectiveRemovePixelPerCell": 10,
    "perspectiveRemoveIgnoredMarginPerCell": 0.3,
    "maxErroneousBitsInBorderRate": 0.6,
    "errorCorrectionRate": 1.0,
    "polygonalApproxAccuracyRate": 0.06,
}
"""Detector settings for soft images: small markers (2-2.5 cm at 0.5 m, 20-30 px) through a lens PSF of
sigma 2 px at 640x480 (the synthetic demos' default blur). On Pour Water's sample demo the cup's marker was
found in 0 of 12 frames sampled every 20th with OpenCV's defaults; with these settings in 18 of 24 sampled
every 10th (24 of 24 with threshold windows 3..33 in steps of 2, but at 9.7 instead of 3.2 ms per 640x480
frame, which took end-to-end compile below 30 fps). They also admit more false ids: ids outside the task's
markers are ignored and a found marker's pose must agree with the depth image (``tracker.py``)."""


def make_detector(dictionary: str):  # noqa: ANN201 - cv2 type
    """A cv2.aruco.ArucoDetector for a predefined dictionary name (e.g. ``DICT_4X4_50``), subpixel corners."""
    import cv2

    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    for name, value in SOFT_IMAGE_PARAMETERS.items():
        setattr(params, name, value)
    d = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, dictionary))
    return cv2.aruco.ArucoDetector(d, params)


def detect_markers(gray: np.ndarray, detector) -> list[MarkerDetection]:  # noqa: ANN001 - cv2 type
    """Markers found in a grey image (H, W) uint8, sorted by id."""
    corners, ids, _ = detector.detectMarkers(gray)
    if ids is None:
        return []
    found = [MarkerDetection(int(i), np.asarray(c, dtype=float).reshape(4, 2))
             for c, i in zip(corners, ids.ravel(), strict=True)]
    return sorted(found, key=lambda m: m.marker_id)


def marker_object_points(size_m: float) -> np.ndarray:
    """The 4 corners (4, 3) [m] in the marker frame, in the detector's order."""
    h = size_m / 2.0
    return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])


def marker_pose(corners_px: np.ndarray, size_m: float, K: np.ndarray, distortion: np.ndarray) -> np.ndarray | None:
    """``T_camera_marker`` (4, 4) from the corners by PnP (IPPE_SQUARE), or None if PnP fails."""
    import cv2

    ok, rvec, tvec = cv2.solvePnP(marker_object_points(size_m), corners_px.reshape(4, 1, 2), K, distortion,
                                  flags=cv2.SOLVEPNP_IPPE_SQUARE)
    if not ok or tvec[2, 0] <= 0:
        return None
    T = np.eye(4)
    T[:3, :3] = cv2.Rodrigues(rvec)[0]
    T[:3, 3] = tvec.ravel()
    return T


def marker_pose_candidates(corners_px: np.ndarray, size_m: float, K: np.ndarray,
                           distortion: np.ndarray) -> list[np.ndarray]:
    """Both IPPE_SQUARE solutions ``T_camera_marker`` (4, 4), best reprojection first (the planar ambiguity)."""
    import cv2

    n, rvecs, tvecs, _ = cv2.solvePnPGeneric(marker_object_points(size_m), corners_px.reshape(4, 1, 2), K,
                                             distortion, flags=cv2.SOLVEPNP_IPPE_SQUARE)
    out = []
    for rvec, tvec in zip(rvecs[:n], tvecs[:n], strict=True):
        if tvec[2, 0] > 0:
            T = np.eye(4)
            T[:3, :3] = cv2.Rodrigues(rvec)[0]
            T[:3, 3] = tvec.ravel()
            out.append(T)
    return out


def _depth_ratios(T_camera_marker: np.ndarray, corners_px: np.ndarray, depth_mm: np.ndarray,
                  K: np.ndarray) -> np.ndarray:
    """Measured depth / PnP plane depth at the marker centre and 4 inner points (NaN where no depth)."""
    centre = corners_px.mean(axis=0)
    samples = np.vstack([centre, centre + 0.5 * (corners_px - centre)])
    measured = np.array([_depth_at(depth_mm, u, v) for u, v in samples])
    rays = np.linalg.solve(K, np.vstack([samples.T, np.ones(len(samples))])).T  # (5, 3), z = 1
    normal, origin = T_camera_marker[:3, 2], T_camera_marker[:3, 3]
    plane_z = (normal @ origin) / (rays @ normal)
    return np.where(plane_z > 0, measured / np.where(plane_z > 0, plane_z, 1.0), np.nan)


def depth_disagreement(T_camera_marker: np.ndarray, corners_px: np.ndarray, depth_mm: np.ndarray,
                       K: np.ndarray) -> float:
    """Spread (max |ratio - median|) of the measured-to-plane depth ratios; NaN with < 3 depth samples.

    A wrong marker tilt (a corner covered by a finger, the planar ambiguity) makes the measured surface
    disagree with the PnP plane; a scale error alone does not (``refine_with_depth`` corrects that).
    """
    r = _depth_ratios(T_camera_marker, corners_px, depth_mm, K)
    r = r[np.isfinite(r)]
    return float(np.max(np.abs(r - np.median(r)))) if len(r) >= 3 else float("nan")


def marker_pose_with_depth(corners_px: np.ndarray, size_m: float, K: np.ndarray, distortion: np.ndarray,
                           depth_mm: np.ndarray | None) -> np.ndarray | None:
    """The marker pose the depth image agrees with, depth-refined; None when neither candidate agrees.

    Of the two IPPE solutions the one with the smaller :func:`depth_disagreement` is kept if that is below
    ``MAX_DEPTH_DISAGREEMENT``; without depth (or fewer than 3 depth samples) the best-reprojecting one.
    """
    candidates = marker_pose_candidates(corners_px, size_m, K, distortion)
    if not candidates or depth_mm is None:
        return candidates[0] if candidates else None
    spread = [depth_disagreement(T, corners_px, depth_mm, K) for T in candidates]
    if all(np.isnan(spread)):
        return candidates[0]
    best = int(np.nanargmin(spread))
    if spread[best] > MAX_DEPTH_DISAGREEMENT:
        return None
    return refine_with_depth(candidates[best], corners_px, depth_mm, K)


def _depth_at(depth_mm: np.ndarray, u: float, v: float) -> float:
    """Median valid depth [m] in a small window around pixel (u, v); NaN when none."""
    h, w = depth_mm.shape
    ui, vi = int(round(u)), int(round(v))
    r = DEPTH_WINDOW_PX
    patch = depth_mm[max(vi - r, 0): min(vi + r + 1, h), max(ui - r, 0): min(ui + r + 1, w)]
    valid = patch[patch > 0]
    return float(np.median(valid)) / 1000.0 if valid.size else float("nan")


def refine_with_depth(
    T_camera_marker: np.ndarray, corners_px: np.ndarray, depth_mm: np.ndarray, K: np.ndarray
) -> np.ndarray:
    """Scale the PnP translation along its ray so the marker's depth matches the depth image.

    The depth at the marker centre and at points a quarter of the way in from each corner (inside the
    black border, away from the silhouette) is compared with the depth of the PnP marker plane on the
    same pixel rays; the median ratio rescales the translation (rotation kept). Returns the PnP pose when
    fewer than 3 samples have depth or the correction exceeds ``MAX_DEPTH_CORRECTION``.

    Args:
        T_camera_marker: (4, 4) PnP pose [m].
        corners_px: (4, 2) detected corners [px].
        depth_mm: (H, W) depth aligned to colour [mm], 0 = none.
        K: (3, 3) camera matrix [px].
    """
    ratios = _depth_ratios(T_camera_marker, corners_px, depth_mm, K)
    ratios = ratios[np.isfinite(ratios)]
    if len(ratios) < 3:
        return T_camera_marker
    ratio = float(np.median(ratios))
    if abs(ratio - 1.0) > MAX_DEPTH_CORRECTION:
        return T_camera_marker
    out = np.array(T_camera_marker, dtype=float)
    out[:3, 3] *= ratio
    return out
