"""Value types of a recording: color intrinsics, RGB-D frames, static transforms, the pairing report."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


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


@dataclass(frozen=True)
class StaticTransform:
    """One edge of the transform tree: ``T_parent_child`` maps points in ``child`` to ``parent``.

    Attributes:
        parent: Parent frame id.
        child: Child frame id.
        T_parent_child: (4, 4) homogeneous transform [m].
    """

    parent: str
    child: str
    T_parent_child: np.ndarray

    def __post_init__(self) -> None:
        matrix = np.array(self.T_parent_child, dtype=np.float64)
        matrix.setflags(write=False)
        object.__setattr__(self, "T_parent_child", matrix)


@dataclass(frozen=True)
class RGBDFrame:
    """One synchronized color + aligned depth pair.

    Attributes:
        index: 0-based index among the frames yielded.
        t_ns: Color timestamp [ns] (sensor stamp of the color image).
        color_rgb: (H, W, 3) uint8 RGB image, read-only.
        depth_mm: (H, W) uint16 depth aligned to color [mm], 0 = no data, read-only.
        depth_t_ns: Timestamp of the paired depth image [ns].
    """

    index: int
    t_ns: int
    color_rgb: np.ndarray
    depth_mm: np.ndarray
    depth_t_ns: int


@dataclass
class PairingReport:
    """How color and depth were paired; filled in while :meth:`Recording.frames` runs.

    Attributes:
        tolerance_ns: Largest accepted |t_color - t_depth| [ns].
        paired: Frames yielded.
        unpaired_color: Color images with no depth within the tolerance.
        unpaired_depth: Depth images with no color within the tolerance.
        max_offset_ns: Largest |t_color - t_depth| among the pairs [ns].
        linear_scan: True when the file had no usable summary and was read by a linear scan.
        truncated: True when the file ended inside a record (frames up to that point were read).
        notes: Human-readable lines about fallbacks and skipped data.
    """

    tolerance_ns: int
    paired: int = 0
    unpaired_color: int = 0
    unpaired_depth: int = 0
    max_offset_ns: int = 0
    linear_scan: bool = False
    truncated: bool = False
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready copy."""
        return {
            "tolerance_ns": self.tolerance_ns,
            "paired": self.paired,
            "unpaired_color": self.unpaired_color,
            "unpaired_depth": self.unpaired_depth,
            "max_offset_ns": self.max_offset_ns,
            "linear_scan": self.linear_scan,
            "truncated": self.truncated,
            "notes": list(self.notes),
        }
