"""Pinhole camera intrinsics and projection (numpy only)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics of the color camera (the frame depth is aligned to).

    Attributes:
        width: Image width [px].
        height: Image height [px].
        fx: Focal length along u [px].
        fy: Focal length along v [px].
        cx: Principal point u [px].
        cy: Principal point v [px].
        distortion_model: ROS name of the model, e.g. ``"plumb_bob"``.
        distortion: The model's coefficients (``plumb_bob``: k1, k2, t1, t2, k3).
        frame_id: Optical frame the intrinsics belong to (x right, y down, z forward).
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    distortion_model: str = "plumb_bob"
    distortion: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0)
    frame_id: str = "camera_color_optical_frame"

    @property
    def K(self) -> np.ndarray:  # noqa: N802 - the name every camera text uses
        """The (3, 3) camera matrix [px]."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def to_dict(self) -> dict[str, Any]:
        """The JSON form read by ``--intrinsics FILE`` (docs/RECORDINGS.md)."""
        return {
            "width": self.width,
            "height": self.height,
            "fx": self.fx,
            "fy": self.fy,
            "cx": self.cx,
            "cy": self.cy,
            "distortion_model": self.distortion_model,
            "distortion": list(self.distortion),
            "frame_id": self.frame_id,
        }

    def project(self, points_camera: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Pixels (N, 2) [px] and depths (N,) [m] of camera-frame points (N, 3) [m] (no distortion applied).

        Points at or behind the camera get NaN pixels.
        """
        p = np.atleast_2d(np.asarray(points_camera, dtype=np.float64))
        z = p[:, 2]
        safe = np.where(z > 1e-9, z, np.nan)
        uv = np.stack([self.fx * p[:, 0] / safe + self.cx, self.fy * p[:, 1] / safe + self.cy], axis=1)
        return uv, z
