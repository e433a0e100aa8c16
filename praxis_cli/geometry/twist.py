"""Body twists between poses and interpolation between poses.

The body twist follows the paper's keyframe formula: ``[v; w] = log(G_{t-1}^{-1} G_t)^vee / dt``, expressed
in the frame of the earlier pose.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry._arrays import FloatArray
from praxis_cli.geometry.se3 import SE3
from praxis_cli.geometry.so3 import SO3


def body_twist(T_world_prev: SE3, T_world_next: SE3, dt: float) -> FloatArray:
    """The body twist ``(v, w)`` (6,) [m/s, rad/s] taking ``T_world_prev`` to ``T_world_next`` in ``dt`` [s].

    The velocities are expressed in the frame of ``T_world_prev`` (the EE frame at t-1).

    Raises:
        InvalidInputError: if ``dt`` is not positive.
    """
    if not dt > 0.0:
        raise InvalidInputError(f"dt is {dt}, expected a positive time step [s]")
    return (T_world_prev.inverse() @ T_world_next).log() / dt


def body_twists(poses: Sequence[SE3], dt: float) -> FloatArray:
    """Body twists (T-1, 6) between consecutive poses of a trajectory sampled every ``dt`` [s]."""
    if len(poses) < 2:
        return np.zeros((0, 6))
    return np.stack([body_twist(a, b, dt) for a, b in zip(poses[:-1], poses[1:], strict=True)])


def interpolate(T_a: SE3, T_b: SE3, s: float) -> SE3:
    """Decoupled geodesic interpolation: straight-line position, constant-rate rotation (slerp).

    ``s`` in [0, 1]; ``s = 0`` gives ``T_a`` and ``s = 1`` gives ``T_b``. This is the geodesic of
    R^3 x SO(3): the origin moves on the segment between the two positions.
    """
    rotation = T_a.rotation @ SO3.exp(s * (T_a.rotation.inverse() @ T_b.rotation).log())
    return SE3(rotation, (1.0 - s) * T_a.translation + s * T_b.translation)


def screw_interpolate(T_a: SE3, T_b: SE3, s: float) -> SE3:
    """Screw-motion interpolation ``T_a exp(s log(T_a^{-1} T_b))``: the SE(3) geodesic (constant body twist)."""
    return T_a @ SE3.exp(s * (T_a.inverse() @ T_b).log())
