from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from praxis_cli.geometry import Side
from praxis_cli.perception.hands import fit
from praxis_cli.perception.hands.fit import ClipObservations, fit_hand
from praxis_cli.perception.hands.track import FitOptions
from tests.perception.hands.clips import INTRINSICS, make_clip, rotation_error_deg


def _errors(clip, result, frames):
    position = np.linalg.norm(result.T_camera_wrist[frames, :3, 3] - clip.T_camera_wrist[frames, :3, 3], axis=1)
    rotation = rotation_error_deg(result.T_camera_wrist[frames, :3, :3], clip.T_camera_wrist[frames, :3, :3])
    return position, rotation, np.abs(result.angles_deg[frames] - clip.angles_deg[frames])


@pytest.mark.parametrize("side", list(Side))
def test_fit_recovers_a_known_trajectory_from_noisy_2d_and_depth(side: Side) -> None:
    clip = make_clip(120, side, seed=2, gap=(60, 66))
    result = fit_hand(ClipObservations.stack(clip.observations), INTRINSICS, side, FitOptions(), dt_s=clip.dt_s)
    seen = np.array([o is not None for o in clip.observations])
    position, rotation, angles = _errors(clip, result, seen)
    assert np.median(position) < 0.004 and np.percentile(position, 95) < 0.012
    assert np.median(rotation) < 3.0 and np.percentile(rotation, 95) < 8.0
    assert np.median(angles) < 3.0
    assert np.max(np.abs(result.bone_lengths_m - clip.bones_m)) < 0.004
    gap_position, _, _ = _errors(clip, result, ~seen)  # bridged by the smoothness prior
    assert np.max(gap_position) < 0.03


def test_fit_is_deterministic() -> None:
    clip = make_clip(40, Side.RIGHT, seed=3)
    obs = ClipObservations.stack(clip.observations)
    a = fit_hand(obs, INTRINSICS, Side.RIGHT, FitOptions(iterations=5), dt_s=clip.dt_s)
    b = fit_hand(obs, INTRINSICS, Side.RIGHT, FitOptions(iterations=5), dt_s=clip.dt_s)
    assert np.array_equal(a.T_camera_wrist, b.T_camera_wrist) and np.array_equal(a.angles_deg, b.angles_deg)


def test_fit_is_better_than_its_closed_form_start() -> None:
    clip = make_clip(60, Side.LEFT, seed=4)
    obs = ClipObservations.stack(clip.observations)
    start = fit_hand(obs, INTRINSICS, Side.LEFT, FitOptions(iterations=0), dt_s=clip.dt_s)
    fitted = fit_hand(obs, INTRINSICS, Side.LEFT, FitOptions(), dt_s=clip.dt_s)
    assert np.nanmedian(fitted.pixel_residual_px) < 0.8 * np.nanmedian(start.pixel_residual_px)
    assert np.median(_errors(clip, fitted, slice(None))[2]) < np.median(_errors(clip, start, slice(None))[2])


def test_depths_of_an_occluder_in_front_of_hidden_fingers_do_not_bias_the_fit() -> None:
    """Ring and pinky hidden behind something 4-8 cm nearer (their depth is the occluder's): gated out."""
    clip = make_clip(60, Side.RIGHT, seed=5, outlier_rate=0.0)
    hidden = [13, 14, 15, 16, 17, 18, 19, 20]
    rng = np.random.default_rng(3)
    observations = []
    for o in clip.observations:
        points = o.points_camera.copy()
        nearer = rng.uniform(0.04, 0.08, (len(hidden), 1))
        points[hidden] *= 1.0 - nearer / points[hidden, 2:3]
        observations.append(dataclasses.replace(o, points_camera=points))
    result = fit_hand(ClipObservations.stack(observations), INTRINSICS, Side.RIGHT, FitOptions(), dt_s=clip.dt_s)
    # Frames 20+ only: the closed-form start of frames 3-28 is the palm turned 180 deg about its axis, with a
    # gradual return over 29-32, and the fit keeps the first 30 frames turned (open issue, docs/HANDS.md);
    # ungated, the later frames are off by ~21 mm / 5 deg.
    position, rotation, _ = _errors(clip, result, slice(20, None))
    assert np.median(position) < 0.010 and np.median(rotation) < 4.0


@pytest.mark.parametrize("side", list(Side))
def test_keypoints_displaced_like_mediapipes_fit_the_joints_once_the_offsets_are_modelled(side: Side) -> None:
    """MediaPipe's wrist keypoint lies ~2 cm toward the fingers (fit.DETECTOR_OFFSET_M): modelled, the fit
    recovers the joints; taken as joints, the wrist is pulled toward the fingers."""
    from tests.perception.hands.clips import project

    clip = make_clip(60, side, seed=6, outlier_rate=0.0, pixel_noise_px=0.5, depth_noise_m=0.002)
    offset = fit._detector_offset(side)
    displaced = clip.landmarks_camera + np.einsum("tij,nj->tni", clip.T_camera_wrist[:, :3, :3], offset)
    observations = [
        dataclasses.replace(o, landmarks_px=project(displaced[i]), points_camera=displaced[i])
        for i, o in enumerate(clip.observations)
    ]
    obs = ClipObservations.stack(observations)
    errors = {}
    for modelled in (True, False):
        result = fit_hand(obs, INTRINSICS, side, FitOptions(detector_offsets=modelled), dt_s=clip.dt_s)
        errors[modelled] = np.median(_errors(clip, result, slice(None))[0])
    assert errors[True] < 0.002 and errors[False] > 0.008
