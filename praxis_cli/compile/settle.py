"""A hand closing on an object holds still relative to it: one grasp pose over the closure.

While a person's fingers close around a cup, the wrist keeps its place on it: over the Hand Over sample's
left closure the recorded hand track's wrist moves 0.5 mm relative to the cup. An estimate from the images
does not: as the fingers curl over the palm, MediaPipe's wrist on that cup drifts 14 mm and 12 deg between
the hand's arrival and its closed grasp. The keyframes of that stretch then hold several grasp poses; the
runtime, which approaches a grasp straight along the palm normal when the hand closes in place
(``runtime/approach.py``), found none, and the grasp it replayed was the drifted pose at contact.

So each closure that ends in a contact gets one grasp pose over its *settle window*: the closure stretch,
extended back over the hand's arrival (the samples within ``SETTLE_M`` and ``SETTLE_DEG`` of its pose where
the closure starts, at most ``SETTLE_LEAD_S`` before it). The pose is the window's mean: the EE rotation's
chordal mean, and the mean of the EE position relative to the object's origin, put back on the origin at each
sample, so an object that moves while the hand closes (a cup held out by the other hand) carries the grasp.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from praxis_cli.compile.events import Event
from praxis_cli.geometry import chordal_mean

SETTLE_M = 0.02
"""A sample this close to the pose where the closure starts is part of the hand's arrival [m]."""
SETTLE_DEG = 15.0
"""... and turned by at most this [deg]."""
SETTLE_LEAD_S = 0.5
"""The arrival reaches back at most this far before the closure starts [s]."""
RESTING_M = 0.01
"""An object whose origin stays this close to its mean over the window is at rest: the grasp is one pose in the
robot frame (the estimate's jitter is not carried into it) [m]."""


def settled_grasps(T_robot_ee: np.ndarray, t_s: np.ndarray, stretches: Sequence[tuple[int, int, float]],
                   events: Sequence[Event], object_points: Mapping[str, np.ndarray] | None) -> np.ndarray:
    """(N, 4, 4) EE poses with one grasp pose over each settle window (see the module docstring).

    Args:
        T_robot_ee: (N, 4, 4) EE poses in the robot frame.
        t_s: (N,) sample times [s].
        stretches: (start, end, change) closure stretches (``events.closure_changes``).
        events: The arm's events; a ``contact`` at a closing stretch's end names the grasped object.
        object_points: object -> (N, M, 3) points in the robot frame, the origin first, NaN where unknown.
    """
    out = np.array(T_robot_ee, dtype=float)
    contacts = {e.index: e.object for e in events if e.kind == "contact" and e.object is not None}
    for start, end, change in stretches:
        name = contacts.get(end)
        if change <= 0 or name is None:
            continue
        a = arrival_start(out, t_s, start)
        origin = _origin_track((object_points or {}).get(name), a, end)
        out[a:end + 1] = one_pose(out[a:end + 1], origin)
    return out


def arrival_start(T_robot_ee: np.ndarray, t_s: np.ndarray, start: int) -> int:
    """First sample of the hand's arrival before a closure that starts at sample ``start``.

    The arrival: the samples within ``SETTLE_M`` and ``SETTLE_DEG`` of the pose at ``start``, at most
    ``SETTLE_LEAD_S`` before it.
    """
    ref = T_robot_ee[start]
    cos_max = np.cos(np.deg2rad(SETTLE_DEG))
    j = start
    while j > 0 and t_s[start] - t_s[j - 1] <= SETTLE_LEAD_S + 1e-9:
        T = T_robot_ee[j - 1]
        near = np.linalg.norm(T[:3, 3] - ref[:3, 3]) <= SETTLE_M
        cos = (np.trace(T[:3, :3].T @ ref[:3, :3]) - 1.0) / 2.0
        if not (near and cos >= cos_max):
            break
        j -= 1
    return j


def one_pose(T_window: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """(n, 4, 4): the window's mean grasp carried by the object's origin ``origin`` (n, 3) [m]."""
    R = chordal_mean(T_window[:, :3, :3])
    offset = (T_window[:, :3, 3] - origin).mean(axis=0)
    out = np.array(T_window, dtype=float)
    out[:, :3, :3] = R
    out[:, :3, 3] = origin + offset
    return out


def _origin_track(points: np.ndarray | None, a: int, b: int) -> np.ndarray:
    """(b - a + 1, 3) object origin over samples a..b [m].

    Gaps are filled from the nearest known sample; the mean where the object is at rest (``RESTING_M``); zeros
    where it is not seen at all.
    """
    n = b - a + 1
    if points is None:
        return np.zeros((n, 3))
    origin = np.asarray(points, dtype=float)[a:b + 1, 0]
    known = np.flatnonzero(np.isfinite(origin).all(axis=1))
    if len(known) == 0:
        return np.zeros((n, 3))
    nearest = known[np.abs(np.arange(n)[:, None] - known[None, :]).argmin(axis=1)]
    track = origin[nearest]
    mean = track.mean(axis=0)
    return np.repeat(mean[None], n, axis=0) if np.linalg.norm(track - mean, axis=1).max() <= RESTING_M else track


__all__ = ["RESTING_M", "SETTLE_DEG", "SETTLE_LEAD_S", "SETTLE_M", "arrival_start", "one_pose", "settled_grasps"]
