import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.runtime.trajectory import JointLimits, plan_segment


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-2.0, 2.0), min_size=4, max_size=4), st.floats(0.0, 2.0))
def test_limits_never_exceeded_and_continuous(delta, min_dur):
    limits = JointLimits(np.array([1.0, 1.5, 0.5, 2.0]), np.array([4.0, 6.0, 2.0, 3.0]))
    start = np.array([0.1, -0.2, 0.3, 0.0])
    seg = plan_segment(start, start + np.array(delta), limits, min_dur)
    dt = 0.002
    t = np.arange(0.0, seg.duration_s + 2 * dt, dt)
    q = np.array([seg.at(x) for x in t])
    v = np.diff(q, axis=0) / dt
    a = np.diff(v, axis=0) / dt
    assert np.allclose(q[0], start) and np.allclose(q[-1], start + np.array(delta))
    assert np.all(np.abs(v) <= limits.velocity * 1.001 + 1e-9)
    assert np.all(np.abs(a) <= limits.acceleration * 1.02 + 1e-6)
    assert seg.duration_s >= min_dur


@settings(max_examples=30, deadline=None)
@given(st.lists(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3), min_size=2, max_size=8), st.floats(0.0, 1.0))
def test_path_passes_its_waypoints_within_the_velocity_limits(points, min_dur):
    from praxis_cli.runtime.trajectory import plan_path

    limits = JointLimits(np.array([1.0, 2.0, 0.5]), np.array([4.0, 6.0, 2.0]))
    w = np.cumsum(np.array(points), axis=0)
    path = plan_path(w, limits, min_dur)
    dt = 0.002
    q = np.array([path.at(t) for t in np.arange(0.0, path.duration_s + 2 * dt, dt)])
    assert np.allclose(q[0], w[0]) and np.allclose(q[-1], w[-1])
    assert np.all(np.abs(np.diff(q, axis=0)) / dt <= limits.velocity * 1.001 + 1e-9)
    assert path.duration_s >= min_dur
    for j in range(1, len(w) - 1):  # every waypoint is visited
        assert np.min(np.linalg.norm(q - w[j], axis=1)) < 1e-2 * (1.0 + np.abs(w[j]).max())


def test_a_two_point_path_is_the_segment():
    from praxis_cli.runtime.trajectory import plan_path

    limits = JointLimits(np.array([1.0, 1.0]), np.array([3.0, 3.0]))
    start, end = np.array([0.0, 0.2]), np.array([0.7, -0.4])
    seg, path = plan_segment(start, end, limits, 0.5), plan_path(np.stack([start, end]), limits, 0.5)
    assert path.duration_s == pytest.approx(seg.duration_s)
    for t in np.linspace(0.0, seg.duration_s, 11):
        assert path.at(t) == pytest.approx(seg.at(t))
