import numpy as np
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
