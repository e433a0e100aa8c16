"""The sagittal-plane mirror that swaps the hands of a skill.

The robot's sagittal plane is its x-z plane (y = 0). Mirroring ``M = diag(1, -1, 1)`` acts as:

- positions: ``(x, y, z) -> (x, -y, z)``;
- rotations: ``R -> M R M`` (a proper rotation again); a rotation vector ``(wx, wy, wz)`` becomes
  ``(-wx, wy, -wz)``;
- frames and handedness: reflecting a right-handed frame gives a left-handed one, so the mirrored frame keeps
  the reflected x and z axes and takes the reflected y axis negated. With the EE and hand frames of
  docs/CONVENTIONS.md (x toward the fingers, z palmar normal, y = z x x) a left-hand pose becomes a valid
  right-hand pose and vice versa: the mirror swaps which hand a pose belongs to;
- body twists ``(v, w)``: ``v -> M v``, ``w -> -M w``.

Applying the mirror twice gives back the original pose exactly.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry._arrays import FloatArray
from praxis_cli.geometry.se3 import SE3
from praxis_cli.geometry.so3 import SO3

SAGITTAL_REFLECTION: FloatArray = np.diag([1.0, -1.0, 1.0])
SAGITTAL_REFLECTION.setflags(write=False)


def mirror_sagittal(T_robot_x: SE3) -> SE3:
    """Reflect a robot-frame pose across the robot's sagittal (x-z) plane; see the module docstring."""
    m = SAGITTAL_REFLECTION
    return SE3(SO3(m @ T_robot_x.rotation.matrix @ m), m @ T_robot_x.translation)


def mirror_twist(twist: FloatArray) -> FloatArray:
    """Reflect a twist ``(v, w)`` (6,) across the sagittal plane: ``v -> M v``, ``w -> -M w``."""
    m = SAGITTAL_REFLECTION
    return np.concatenate([m @ twist[:3], -(m @ twist[3:])])
