"""Interaction events of one arm: hand closure changes, contact onset and release near tracked objects.

Closure is the mean of the 6 controlled Revo2 joints, each normalised by its ``h_max`` (0 open, 1 closed).
A closure change is a stretch where the smoothed closure moves faster than ``closure_rate`` [1/s] and
by more than ``closure_min_change`` in total; its start is a ``closure_change`` event and its completion a
``contact`` (closing) or ``release`` (opening) when an object is within ``contact_radius_m`` of the palm,
else another ``closure_change``. Motion onsets and stops (the smoothed twist magnitude crossing
``motion_threshold``) are ``motion`` events: a hand letting go without opening (a handover) starts to move.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from praxis_cli.compile.signals import gaussian_smooth, threshold_crossings

PALM_IN_HAND_M = np.array([0.045, 0.0, 0.012])
"""Palm centre in the human wrist frame [m]: 4.5 cm toward the fingers, 1.2 cm out of the palm."""


@dataclass(frozen=True)
class EventOptions:
    """Thresholds of event detection.

    Attributes:
        closure_smoothing_s: Gaussian sigma of the closure signal [s].
        closure_rate: Closure speed that counts as a change [1/s].
        closure_min_change: Smallest total closure change that is an event (0..1).
        joint_min_change: Smallest change of one controlled joint (normalised, 0..1) that is an event on its
            own, when the mean closure hardly moves (a thumb pressing a button).
        contact_radius_m: Largest palm-to-object distance for a contact or release [m].
        motion_threshold: Smoothed twist magnitude separating rest from motion [m/s].
    """

    closure_smoothing_s: float = 0.05
    closure_rate: float = 0.25
    closure_min_change: float = 0.12
    joint_min_change: float = 0.3
    contact_radius_m: float = 0.15
    motion_threshold: float = 0.03


@dataclass(frozen=True)
class Event:
    """One candidate keyframe.

    Attributes:
        index: Sample index in the arm's trajectory.
        kind: Schema interaction: ``motion``, ``closure_change``, ``contact``, ``release``, ``start``, ``end``.
        object: The object of a contact or release, else None.
    """

    index: int
    kind: str
    object: str | None = None


def closure_signal(controlled_deg: np.ndarray, h_max_deg: np.ndarray) -> np.ndarray:
    """Closure (N,) in [0, 1]: the mean normalised angle of the controlled joints (N, 6) [deg]."""
    return np.clip(np.asarray(controlled_deg) / h_max_deg, 0.0, 1.0).mean(axis=-1)


def closure_changes(closure: np.ndarray, t_s: np.ndarray, options: EventOptions) -> list[tuple[int, int, float]]:
    """(start, end, net change) of each stretch where the closure changes (indices into the samples)."""
    c = gaussian_smooth(closure, t_s, options.closure_smoothing_s)
    rate = np.gradient(c, t_s) if len(c) > 1 else np.zeros_like(c)
    moving = np.abs(rate) >= options.closure_rate
    out = []
    i, n = 0, len(c)
    while i < n:
        if not moving[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and moving[j + 1] and np.sign(rate[j + 1]) == np.sign(rate[i]):
            j += 1
        change = float(c[j] - c[i])
        if abs(change) >= options.closure_min_change:
            out.append((i, j, change))
        i = j + 1
    return out


def joint_changes(normalised: np.ndarray, t_s: np.ndarray, options: EventOptions,
                  known: list[tuple[int, int, float]]) -> list[tuple[int, int, float]]:
    """(start, end, change) of single-joint stretches (normalised joints (N, 6)) not overlapping ``known``."""
    single = EventOptions(options.closure_smoothing_s, options.closure_rate, options.joint_min_change)
    out: list[tuple[int, int, float]] = []
    for j in range(normalised.shape[1]):
        for a, b, change in closure_changes(normalised[:, j], t_s, single):
            overlaps = any(a <= kb and ka <= b for ka, kb, _ in [*known, *out])
            if not overlaps:
                out.append((a, b, change))
    return sorted(out)


def nearest_object(point: np.ndarray, object_points: Mapping[str, np.ndarray]) -> tuple[str | None, float]:
    """The object whose nearest point (M, 3) [m] is closest to ``point`` (3,), and that distance [m]."""
    best, best_d = None, np.inf
    for name, pts in sorted(object_points.items()):
        valid = pts[np.all(np.isfinite(pts), axis=1)]
        if len(valid):
            d = float(np.min(np.linalg.norm(valid - point, axis=1)))
            if d < best_d:
                best, best_d = name, d
    return best, best_d


def closure_events(
    stretches: list[tuple[int, int, float]],
    palm_robot: np.ndarray,
    object_points: Mapping[str, np.ndarray] | None,
    options: EventOptions,
) -> list[Event]:
    """Closure-change starts and completions; completions near an object are contacts or releases.

    Args:
        stretches: (start, end, change) of the mean-closure changes (:func:`closure_changes`).
        palm_robot: (N, 3) palm centre in the robot frame [m].
        object_points: object -> (N, M, 3) points of the object (origin, markers, parts) in the robot
            frame [m], NaN where unknown; None when no object is tracked.
        options: Thresholds.
    """
    events = []
    for start, end, change in stretches:
        events.append(Event(start, "closure_change"))
        points = {k: v[end] for k, v in (object_points or {}).items()}
        name, distance = nearest_object(palm_robot[end], points)
        if name is not None and distance <= options.contact_radius_m:
            events.append(Event(end, "contact" if change > 0 else "release", name))
        else:
            events.append(Event(end, "closure_change"))
    return events


def motion_events(magnitude: np.ndarray, options: EventOptions) -> list[Event]:
    """Onsets and stops of motion: the smoothed twist magnitude (N,) crossing the motion threshold."""
    rising, falling = threshold_crossings(magnitude, options.motion_threshold)
    return [Event(int(i), "motion") for i in sorted(np.concatenate([rising, falling - 1]).tolist()) if i >= 0]
