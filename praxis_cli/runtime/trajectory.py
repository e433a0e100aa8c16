"""Joint-space interpolation between keyframes under velocity and acceleration limits.

Each segment is a rest-to-rest move with one trapezoidal time scaling ``s(t)`` shared by every joint (both
arms and the hands move in sync): acceleration for the first quarter of the duration, cruise, deceleration
for the last quarter. With that shape the peak joint speed is ``4 d / (3 T)`` and the peak acceleration
``16 d / (3 T^2)`` for a joint travelling ``d``, so the duration is the smallest ``T`` that keeps both under
the joint's limits (and not shorter than the demonstration's interval). The first segment starts at the
measured posture, which makes the blend-in continuous.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ACCEL_FRACTION = 0.25
"""Share of a segment's duration spent accelerating (and decelerating)."""


@dataclass(frozen=True)
class JointLimits:
    """Per-joint speed and acceleration limits.

    Attributes:
        velocity: (n,) [rad/s] (or [units/s] for motor channels), > 0.
        acceleration: (n,) [rad/s^2] (or [units/s^2]), > 0.
    """

    velocity: np.ndarray
    acceleration: np.ndarray


def min_duration(delta: np.ndarray, limits: JointLimits) -> float:
    """Smallest duration [s] of a trapezoidal move by ``delta`` (n,) within ``limits``."""
    d = np.abs(np.asarray(delta, float))
    f = ACCEL_FRACTION
    t_vel = d / ((1.0 - f) * limits.velocity)
    t_acc = np.sqrt(d / (f * (1.0 - f) * limits.acceleration))
    return float(max(np.max(t_vel, initial=0.0), np.max(t_acc, initial=0.0)))


def phase(t: float, duration: float) -> float:
    """The trapezoidal time scaling s(t) in [0, 1] of a segment of ``duration`` [s]."""
    if duration <= 0.0 or t >= duration:
        return 1.0
    if t <= 0.0:
        return 0.0
    ta = ACCEL_FRACTION * duration
    peak = 1.0 / (duration - ta)  # ds/dt while cruising
    if t < ta:
        return 0.5 * peak / ta * t * t
    if t <= duration - ta:
        return 0.5 * peak * ta + peak * (t - ta)
    r = duration - t
    return 1.0 - 0.5 * peak / ta * r * r


@dataclass(frozen=True)
class Segment:
    """A synchronized rest-to-rest move from ``start`` to ``end`` (n,) in ``duration_s``."""

    start: np.ndarray
    end: np.ndarray
    duration_s: float

    def at(self, t: float) -> np.ndarray:
        """The interpolated vector at ``t`` [s] from the segment's start."""
        s = phase(t, self.duration_s)
        return self.start + s * (self.end - self.start)


@dataclass(frozen=True)
class PathSegment:
    """A rest-to-rest move through ``waypoints`` (m, n), m >= 2, in ``duration_s``.

    The trapezoidal phase ``s(t)`` runs along the polyline, each waypoint at ``s = j / (m - 1)``: a joint
    path sampled from a Cartesian line (a straight approach) keeps that line between closely spaced samples.
    """

    waypoints: np.ndarray
    duration_s: float

    def at(self, t: float) -> np.ndarray:
        """The interpolated vector at ``t`` [s] from the segment's start."""
        w = self.waypoints
        u = phase(t, self.duration_s) * (len(w) - 1)
        j = min(int(u), len(w) - 2)
        return np.asarray(w[j] + (u - j) * (w[j + 1] - w[j]), float)


TURN_S = 0.06
"""Time over which the velocity change at a path waypoint may be spread (three 50 Hz ticks) [s]."""


def plan_path(waypoints: np.ndarray, limits: JointLimits, min_duration_s: float = 0.0,
              turn_s: float = TURN_S) -> PathSegment:
    """The path through ``waypoints`` (m, n), as fast as the limits allow but not under ``min_duration_s``.

    Along the polyline the phase speed peaks at ``4 / (3 T)`` (as in :func:`min_duration`), so a leg
    ``Δ_j`` moves at ``|Δ_j| (m - 1) 4 / (3 T)``, and at a waypoint the velocity turns by
    ``|Δ_j+1 - Δ_j| (m - 1) 4 / (3 T)`` at once. The duration keeps the first under the velocity limit, the
    second under ``acceleration * turn_s`` (the command limiter downstream rounds such a corner within
    ``turn_s``, which keeps a straight approach within 0.3 mm of its line; one tick, 20 ms, makes the
    approach three times slower, none lets the limiter pull the hand 4 mm off it) and the whole move under
    the rest-to-rest limits of its end points.
    """
    w = np.asarray(waypoints, float)
    rate = (len(w) - 1) / (1.0 - ACCEL_FRACTION)
    t_leg = np.max(np.abs(np.diff(w, axis=0)) * rate / limits.velocity, initial=0.0)
    t_turn = np.max(np.abs(np.diff(w, n=2, axis=0)) * rate / (limits.acceleration * turn_s), initial=0.0)
    return PathSegment(w, max(float(t_leg), float(t_turn), min_duration(w[-1] - w[0], limits), float(min_duration_s)))


def plan_segment(start: np.ndarray, end: np.ndarray, limits: JointLimits, min_duration_s: float = 0.0) -> Segment:
    """The segment from ``start`` to ``end``, as fast as the limits allow but not under ``min_duration_s``."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    return Segment(start, end, max(min_duration(end - start, limits), float(min_duration_s)))


__all__ = ["ACCEL_FRACTION", "TURN_S", "JointLimits", "PathSegment", "Segment", "min_duration", "phase",
           "plan_path", "plan_segment"]
