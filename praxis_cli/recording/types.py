"""Value types of a recording: color intrinsics, RGB-D frames, static transforms, the pairing report."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from praxis_cli.geometry.camera import Intrinsics

__all__ = ["Intrinsics", "PairingReport", "RGBDFrame", "StaticTransform"]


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
