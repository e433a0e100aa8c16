"""Head-camera rendering: RGB and depth (uint16 millimetres) from the MuJoCo camera at the D435i frame.

The renderer is created on the first frame (offscreen OpenGL; headless machines need ``MUJOCO_GL=egl``,
which ``praxis_cli.headless`` sets when praxis is imported without a display). Shadows and reflections are off unless
asked for: on CPU renderers they triple the frame time.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.errors import BackendUnavailableError
from praxis_cli.recording import Intrinsics

MM_PER_M = 1000.0


def depth_mm_from_m(depth_m: np.ndarray, depth_range_m: tuple[float, float]) -> np.ndarray:
    """(H, W) uint16 depth [mm] from float depth [m]; outside ``depth_range_m`` reads 0 (no depth)."""
    lo, hi = depth_range_m
    valid = np.isfinite(depth_m) & (depth_m >= lo) & (depth_m <= hi)
    return np.where(valid, np.rint(depth_m * MM_PER_M), 0).astype(np.uint16)


class HeadCameraRenderer:
    """Renders one MuJoCo camera at fixed intrinsics.

    Args:
        model: The compiled ``mujoco.MjModel``.
        camera: Name of the camera.
        intrinsics: Image size and pinhole parameters the camera was built with.
        shadows: Render shadows and reflections.
        depth_range_m: Valid depth range [m].
    """

    def __init__(self, model, camera: str, intrinsics: Intrinsics, *, shadows: bool, depth_range_m) -> None:  # noqa: ANN001
        self._model, self._camera, self.intrinsics = model, camera, intrinsics
        self._shadows, self._depth_range_m = shadows, tuple(depth_range_m)
        self._renderer = None

    def _open(self):  # noqa: ANN202
        import mujoco

        try:
            r = mujoco.Renderer(self._model, self.intrinsics.height, self.intrinsics.width)
        except Exception as exc:  # noqa: BLE001 - GL setup fails with many exception types
            raise BackendUnavailableError(
                f"cannot open an offscreen renderer ({exc}), expected EGL or OSMesa"
            ) from exc
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):
            r.scene.flags[flag] = self._shadows
        return r

    def render(self, data) -> tuple[np.ndarray, np.ndarray]:  # noqa: ANN001
        """(H, W, 3) uint8 colour and (H, W) uint16 depth [mm] of the current state."""
        if self._renderer is None:
            self._renderer = self._open()
        r = self._renderer
        r.update_scene(data, camera=self._camera)
        r.disable_depth_rendering()
        rgb = r.render().copy()
        r.enable_depth_rendering()
        depth = depth_mm_from_m(r.render(), self._depth_range_m)
        r.disable_depth_rendering()
        return rgb, depth

    def close(self) -> None:
        """Release the GL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
