"""Geometry core: SO(3)/SE(3) value types, twists, interpolation, the sagittal mirror, pinhole cameras (numpy only)."""

from praxis_cli.geometry.camera import Intrinsics
from praxis_cli.geometry.mirror import SAGITTAL_REFLECTION, mirror_sagittal, mirror_twist
from praxis_cli.geometry.se3 import SE3
from praxis_cli.geometry.side import Side
from praxis_cli.geometry.so3 import SO3, chordal_mean, quat_wxyz_from_xyzw, quat_xyzw_from_wxyz
from praxis_cli.geometry.twist import body_twist, body_twists, interpolate, screw_interpolate

__all__ = [
    "SAGITTAL_REFLECTION",
    "Intrinsics",
    "SE3",
    "SO3",
    "Side",
    "body_twist",
    "body_twists",
    "chordal_mean",
    "interpolate",
    "mirror_sagittal",
    "mirror_twist",
    "quat_wxyz_from_xyzw",
    "quat_xyzw_from_wxyz",
    "screw_interpolate",
]
