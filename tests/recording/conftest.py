from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.recording import Intrinsics, RecordingWriter

W, H = 64, 48
PERIOD_NS = 66_666_667  # 15 fps
T0_NS = 1_700_000_000_000_000_000
T_PELVIS_CAMERA_LINK = SE3.from_rpy_xyz([0.0, 0.8307767, 0.0], [0.06, 0.02, 0.45])


def intrinsics(width: int = W, height: int = H) -> Intrinsics:
    return Intrinsics(width, height, fx=0.9 * width, fy=0.9 * width, cx=width / 2 - 0.5, cy=height / 2 + 0.25)


def color_image(i: int, width: int = W, height: int = H) -> np.ndarray:
    yy, xx = np.mgrid[0:height, 0:width]
    r = (xx * 255 // max(width - 1, 1) + 7 * i) % 256
    g = (yy * 255 // max(height - 1, 1)).astype(np.int64)
    b = np.full_like(r, (40 * i) % 256)
    return np.stack([r, g, b], axis=-1).astype(np.uint8)


def depth_image(i: int, width: int = W, height: int = H) -> np.ndarray:
    yy, xx = np.mgrid[0:height, 0:width]
    depth = (500 + 3 * xx + 2 * yy + 11 * i).astype(np.uint16)
    depth[: height // 8, : width // 8] = 0  # a hole, as real depth has
    return depth


def write_recording(path: Path, n: int = 6, *, static: bool = True, **writer_kwargs) -> Path:
    with RecordingWriter(path, **writer_kwargs) as writer:
        if static:
            writer.write_static(intrinsics(), [("pelvis", "camera_link", T_PELVIS_CAMERA_LINK)], T0_NS)
        for i in range(n):
            writer.write_rgbd(T0_NS + i * PERIOD_NS, color_image(i), depth_image(i))
    return path


@pytest.fixture
def ros2_recording(tmp_path: Path) -> Path:
    return write_recording(tmp_path / "demo.mcap")
