"""Keyframes of one arm: extrema of the smoothed EE twist magnitude, interaction events, first and last.

The twist between consecutive EE poses is the paper's ``log(G_{t-1}^-1 G_t)^vee / dt`` (EE frame at t-1).
Its magnitude combines the two parts with a length scale ``L``: ``|v| + L |w|`` [m/s] (L = 0.1 m: a
rotation of 1 rad/s counts like 0.1 m/s, about a hand length). Keyframes are, by priority: the first and
last sample, contacts and releases, closure changes, then motion (extrema with at least ``prominence``
and motion onsets/stops), kept greedily at least ``min_spacing_s`` apart. Finally, where linear
interpolation between consecutive keyframes deviates from the trajectory by more than the reconstruction
tolerance, the sample of largest deviation is added (Douglas-Peucker), so K stays small and the
reconstruction error is bounded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from praxis_cli.compile import se3_batch
from praxis_cli.compile.events import Event
from praxis_cli.compile.signals import gaussian_smooth, local_extrema

PRIORITY = {"start": 4, "end": 4, "contact": 3, "release": 3, "closure_change": 2, "motion": 1}


@dataclass(frozen=True)
class KeyframeOptions:
    """Settings of keyframe selection.

    Attributes:
        length_scale_m: L in ``|v| + L |w|`` [m].
        smoothing_s: Gaussian sigma of the twist magnitude [s].
        prominence: Smallest prominence of an extremum of the smoothed magnitude [m/s].
        min_spacing_s: Smallest time between two keyframes of one arm [s].
        reconstruction_tol_m: Largest position deviation of the keyframe interpolation [m].
        reconstruction_tol_rad: Largest rotation deviation of the keyframe interpolation [rad].
    """

    length_scale_m: float = 0.1
    smoothing_s: float = 0.1
    prominence: float = 0.02
    min_spacing_s: float = 0.2
    reconstruction_tol_m: float = 0.015
    reconstruction_tol_rad: float = 0.12


@dataclass(frozen=True)
class ReconstructionError:
    """Linear interpolation between keyframes against the full trajectory.

    Attributes:
        position_mean_m, position_max_m: Position error over all samples [m].
        rotation_mean_rad, rotation_max_rad: Rotation error over all samples [rad].
    """

    position_mean_m: float
    position_max_m: float
    rotation_mean_rad: float
    rotation_max_rad: float


def twist_magnitude(T: np.ndarray, t_s: np.ndarray, length_scale_m: float) -> np.ndarray:
    """``|v| + L |w|`` (N,) [m/s] per sample, from the body twist since the previous sample (T (N, 4, 4))."""
    if len(T) < 2:
        return np.zeros(len(T))
    xi = se3_batch.body_twists(T, t_s)
    m = np.linalg.norm(xi[:, :3], axis=1) + length_scale_m * np.linalg.norm(xi[:, 3:], axis=1)
    return np.concatenate([m[:1], m])


def motion_candidates(magnitude_smooth: np.ndarray, prominence: float) -> list[Event]:
    """Local maxima and minima of the smoothed twist magnitude as ``motion`` events."""
    maxima, minima = local_extrema(magnitude_smooth, prominence)
    return [Event(int(i), "motion") for i in np.sort(np.concatenate([maxima, minima]))]


def select(events: list[Event], t_s: np.ndarray, min_spacing_s: float) -> list[Event]:
    """Keep events by priority (then time), each at least ``min_spacing_s`` [s] from those kept; sorted."""
    n = len(t_s)
    pool = [Event(0, "start"), Event(n - 1, "end"), *events]
    pool.sort(key=lambda e: (-PRIORITY[e.kind], e.index))
    kept: list[Event] = []
    for e in pool:
        if any(k.index == e.index for k in kept):
            continue
        close = [k for k in kept if abs(t_s[k.index] - t_s[e.index]) < min_spacing_s - 1e-9]
        if not close or e.kind in ("start", "end"):
            kept.append(e)
    return sorted(kept, key=lambda e: e.index)


def interpolation_deviation(T: np.ndarray, t_s: np.ndarray, indices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and rotation [rad] deviation (N,) of the keyframe interpolation at every sample."""
    idx = np.asarray(indices, dtype=int)
    seg = np.clip(np.searchsorted(idx, np.arange(len(T)), side="right") - 1, 0, max(len(idx) - 2, 0))
    a, b = idx[seg], idx[np.minimum(seg + 1, len(idx) - 1)]
    span = t_s[b] - t_s[a]
    s = np.where(span > 0, (t_s - t_s[a]) / np.where(span > 0, span, 1.0), 0.0)
    T_hat = se3_batch.interpolate(T[a], T[b], np.clip(s, 0.0, 1.0))
    pos = np.linalg.norm(T_hat[:, :3, 3] - T[:, :3, 3], axis=1)
    rot = se3_batch.rotation_angle(T_hat[:, :3, :3], T[:, :3, :3])
    return pos, rot


def reconstruction_error(T: np.ndarray, t_s: np.ndarray, indices: np.ndarray) -> ReconstructionError:
    """Mean and max deviation of linear interpolation between the keyframes at ``indices``."""
    pos, rot = interpolation_deviation(T, t_s, indices)
    return ReconstructionError(float(pos.mean()), float(pos.max()), float(rot.mean()), float(rot.max()))


def refine(T: np.ndarray, t_s: np.ndarray, kept: list[Event], options: KeyframeOptions) -> list[Event]:
    """Add ``motion`` keyframes where the interpolation deviates beyond tolerance (largest deviation first)."""
    kept = list(kept)
    for _ in range(len(T)):
        idx = np.array([e.index for e in kept])
        pos, rot = interpolation_deviation(T, t_s, idx)
        score = np.maximum(pos / options.reconstruction_tol_m, rot / options.reconstruction_tol_rad)
        spacing = np.min(np.abs(t_s[:, None] - t_s[idx][None, :]), axis=1)
        score[spacing < options.min_spacing_s / 2.0] = 0.0
        worst = int(np.argmax(score))
        if score[worst] <= 1.0:
            break
        kept = sorted([*kept, Event(worst, "motion")], key=lambda e: e.index)
    return kept


@dataclass(frozen=True)
class KeyframeSelection:
    """The keyframes of one arm and the signals they came from.

    Attributes:
        events: The keyframes, in time order (indices into the arm's samples).
        magnitude: (N,) raw twist magnitude [m/s].
        magnitude_smooth: (N,) smoothed twist magnitude [m/s].
        reconstruction: Interpolation error of the keyframes.
    """

    events: tuple[Event, ...]
    magnitude: np.ndarray
    magnitude_smooth: np.ndarray
    reconstruction: ReconstructionError


def smoothed_magnitude(T: np.ndarray, t_s: np.ndarray, options: KeyframeOptions) -> tuple[np.ndarray, np.ndarray]:
    """Raw and smoothed twist magnitude (N,) [m/s] of a trajectory."""
    raw = twist_magnitude(T, t_s, options.length_scale_m)
    return raw, gaussian_smooth(raw, t_s, options.smoothing_s)


def limit_motor_steps(motors: np.ndarray, kept: list[Event], max_step: int) -> list[Event]:
    """Add keyframes between consecutive ones whose motor commands (N, 6) differ by more than ``max_step``.

    The added sample splits the change most evenly; it is where the hand is half-way through closing.
    """
    kept = sorted(kept, key=lambda e: e.index)
    k = 0
    while k < len(kept) - 1:
        i, j = kept[k].index, kept[k + 1].index
        if j - i < 2 or np.max(np.abs(motors[j] - motors[i])) <= max_step:
            k += 1
            continue
        inner = np.arange(i + 1, j)
        cost = np.maximum(np.abs(motors[inner] - motors[i]).max(axis=1), np.abs(motors[j] - motors[inner]).max(axis=1))
        kept.insert(k + 1, Event(int(inner[int(np.argmin(cost))]), "closure_change"))
    return kept


def select_keyframes(
    T: np.ndarray,
    t_s: np.ndarray,
    interactions: list[Event],
    options: KeyframeOptions,
    motors: np.ndarray | None = None,
    max_motor_step: int = 350,
) -> KeyframeSelection:
    """Keyframes of one arm's EE trajectory T (N, 4, 4) at times ``t_s`` (N,) [s], with interaction events.

    With ``motors`` (N, 6), keyframes are added so that no motor command changes by more than
    ``max_motor_step`` between consecutive keyframes (the hand's rate limit in verification).
    """
    raw, smooth = smoothed_magnitude(T, t_s, options)
    candidates = [*interactions, *motion_candidates(smooth, options.prominence)]
    kept = refine(T, t_s, select(candidates, t_s, options.min_spacing_s), options)
    if motors is not None:
        kept = limit_motor_steps(motors, kept, max_motor_step)
    idx = np.array([e.index for e in kept])
    return KeyframeSelection(tuple(kept), raw, smooth, reconstruction_error(T, t_s, idx))
