import numpy as np

from praxis_cli.compile import se3_batch
from praxis_cli.compile.events import Event
from praxis_cli.compile.keyframes import (
    KeyframeOptions,
    reconstruction_error,
    select,
    select_keyframes,
    twist_magnitude,
)
from praxis_cli.geometry import SE3, SO3, body_twist


def _poses(xyz: np.ndarray, yaw: np.ndarray | None = None) -> np.ndarray:
    yaw = np.zeros(len(xyz)) if yaw is None else yaw
    poses = [SE3.from_rotation_translation(SO3.from_rpy(0, 0, y), p) for p, y in zip(xyz, yaw, strict=True)]
    return np.stack([T.as_matrix() for T in poses])


def test_batch_twists_match_geometry() -> None:
    rng = np.random.default_rng(0)
    T = np.stack([SE3.exp(rng.normal(size=6)).as_matrix() for _ in range(20)])
    t = np.arange(20) * 0.1
    xi = se3_batch.body_twists(T, t)
    for k in range(19):
        ref = body_twist(SE3.from_matrix(T[k]), SE3.from_matrix(T[k + 1]), 0.1)
        np.testing.assert_allclose(xi[k], ref, atol=1e-8)


def test_speed_extrema_found_where_expected() -> None:
    # x(t) = t - sin(2 pi t)/(2 pi): speed 1 - cos(2 pi t), minima at integers, maxima at half-integers.
    t = np.arange(0, 3.0 + 1e-9, 1 / 30)
    x = t - np.sin(2 * np.pi * t) / (2 * np.pi)
    T = _poses(np.stack([0.1 * x, 0 * x, 0 * x], axis=1))
    sel = select_keyframes(T, t, [], KeyframeOptions(reconstruction_tol_m=1.0))
    times = sorted(t[e.index] for e in sel.events)
    for expected in (0.5, 1.0, 1.5, 2.0, 2.5):
        assert min(abs(np.array(times) - expected)) <= 2 / 30
    assert sel.events[0].index == 0 and sel.events[0].kind == "start"
    assert sel.events[-1].index == len(t) - 1 and sel.events[-1].kind == "end"


def test_twist_magnitude_combines_linear_and_angular_with_length_scale() -> None:
    t = np.arange(10) * 0.1
    T = _poses(np.zeros((10, 3)), yaw=0.5 * t)  # 0.5 rad/s
    np.testing.assert_allclose(twist_magnitude(T, t, 0.1)[1:], 0.05, atol=1e-9)


def test_min_spacing_keeps_the_higher_priority_event() -> None:
    t = np.arange(100) / 30
    events = [Event(40, "motion"), Event(42, "contact", "cup"), Event(60, "motion")]
    kept = select(events, t, 0.2)
    assert [e.index for e in kept] == [0, 42, 60, 99]
    assert all(np.diff([t[e.index] for e in kept]) >= 0.2 - 1e-9)


def test_reconstruction_error_is_zero_for_piecewise_linear_motion_and_refinement_bounds_it() -> None:
    t = np.arange(0, 2 + 1e-9, 1 / 30)
    xyz = np.stack([np.minimum(t, 1.0) * 0.3, np.maximum(t - 1.0, 0) * 0.3, 0 * t], axis=1)
    T = _poses(xyz)
    idx = np.array([0, 30, len(t) - 1])
    assert reconstruction_error(T, t, idx).position_max_m < 1e-9
    curved = _poses(np.stack([0.2 * np.cos(np.pi * t), 0.2 * np.sin(np.pi * t), 0 * t], axis=1))
    sel = select_keyframes(curved, t, [], KeyframeOptions(reconstruction_tol_m=0.02))
    assert sel.reconstruction.position_max_m <= 0.02
    assert len(sel.events) < len(t) / 3
