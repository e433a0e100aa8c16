"""Hypothesis strategies for poses, shared by the geometry tests."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from praxis_cli.geometry import SE3, SO3

finite = st.floats(min_value=-3.0, max_value=3.0, allow_nan=False, allow_infinity=False)
vectors3 = st.tuples(finite, finite, finite).map(np.array)


@st.composite
def rotations(draw: st.DrawFn) -> SO3:
    """Uniformly spread rotations from normalised random quaternions."""
    q = np.array(draw(st.tuples(finite, finite, finite, finite)))
    if np.linalg.norm(q) < 1e-3:
        q = np.array([1.0, 0.0, 0.0, 0.0])
    return SO3.from_quat_wxyz(q)


@st.composite
def poses(draw: st.DrawFn) -> SE3:
    """Rigid transforms with translations within 3 m."""
    return SE3(draw(rotations()), draw(vectors3))


def assert_same_pose(a: SE3, b: SE3, atol: float = 1e-9) -> None:
    """Poses equal within ``atol`` (matrix entries)."""
    np.testing.assert_allclose(a.as_matrix(), b.as_matrix(), atol=atol)
