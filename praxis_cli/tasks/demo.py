"""Scripted demonstrations: hand waypoints, contact events, and sampling a script at any time.

Between two waypoints a hand moves on the geodesic of R^3 x SO(3) (``geometry.interpolate``) and its
finger angles change linearly. An object named in a waypoint's ``holding`` is rigidly attached to that
wrist from the waypoint on, with the wrist-to-object transform it has at that instant, until a waypoint
whose ``holding`` differs. Joint tracks are linear between samples and constant outside them.
"""

from __future__ import annotations

import bisect
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

import numpy as np

from praxis_cli.geometry import SE3, Side, interpolate
from praxis_cli.tasks.base import Layout

EventKind = Literal["contact", "release"]


@dataclass(frozen=True)
class HandWaypoint:
    """One keyframe of a scripted hand.

    Attributes:
        t_s: time from the start of the demonstration [s].
        T_robot_wrist: the human wrist frame (CONVENTIONS ``{side}_hand``) in the robot frame.
        finger_angles_deg: 11 Revo2-equivalent angles in CONVENTIONS order [deg].
        holding: the object rigidly carried from this waypoint on, or None.
    """

    t_s: float
    T_robot_wrist: SE3
    finger_angles_deg: tuple[float, ...]
    holding: str | None = None


@dataclass(frozen=True)
class DemoEvent:
    """A hand starting (contact) or ending (release) its hold on an object or part.

    Attributes:
        t_s: event time [s].
        kind: "contact" or "release".
        side: which hand.
        object: the object name (an articulated object's name for its parts).
    """

    t_s: float
    kind: EventKind
    side: Side
    object: str


@dataclass(frozen=True)
class DemoRide:
    """An object resting in a sliding part (a block in a drawer) from ``t_s`` on.

    The object translates with the part: its pose at ``t_s`` shifted by ``axis_robot * (q(t) - q(t_s))``,
    where q is the joint's track value [m].

    Attributes:
        t_s: when the ride starts (the object has been released in the part) [s].
        object: the riding object.
        joint: the slide joint whose track moves it.
        axis_robot: (3,) unit direction of positive joint motion in the robot frame.
    """

    t_s: float
    object: str
    joint: str
    axis_robot: tuple[float, float, float]


@dataclass(frozen=True)
class DemoScript:
    """A whole scripted demonstration of one task.

    Attributes:
        task: task name.
        duration_s: length of the demonstration [s].
        hands: the waypoints of each hand in the demonstration (a missing side stays out of view).
        joint_tracks: MuJoCo joint name -> (t_s, value) samples [s, m or rad] for hand-driven parts.
        events: contact and release events, time-ordered.
        steps: (t_start_s, t_end_s, step_name) in the task's step order.
        rides: objects carried by a sliding part after their release (see ``DemoRide``).
    """

    task: str
    duration_s: float
    hands: Mapping[Side, tuple[HandWaypoint, ...]]
    joint_tracks: Mapping[str, tuple[tuple[float, float], ...]]
    events: tuple[DemoEvent, ...]
    steps: tuple[tuple[float, float, str], ...]
    rides: tuple[DemoRide, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "hands", MappingProxyType(dict(self.hands)))
        object.__setattr__(self, "joint_tracks", MappingProxyType(dict(self.joint_tracks)))


def _bracket(times: Sequence[float], t: float) -> tuple[int, float]:
    """Index i and fraction s with t between times[i] and times[i + 1] (clamped at both ends)."""
    if t <= times[0]:
        return 0, 0.0
    if t >= times[-1]:
        return len(times) - 1, 0.0
    i = bisect.bisect_right(times, t) - 1
    return i, (t - times[i]) / (times[i + 1] - times[i])


def hand_state_at(waypoints: Sequence[HandWaypoint], t: float) -> tuple[SE3, np.ndarray, str | None]:
    """The wrist pose, finger angles (11,) [deg] and held object of a hand at time ``t`` [s]."""
    i, s = _bracket([w.t_s for w in waypoints], t)
    a = waypoints[i]
    if s == 0.0:
        return a.T_robot_wrist, np.asarray(a.finger_angles_deg, dtype=float), a.holding
    b = waypoints[i + 1]
    fingers = (1.0 - s) * np.asarray(a.finger_angles_deg) + s * np.asarray(b.finger_angles_deg)
    return interpolate(a.T_robot_wrist, b.T_robot_wrist, s), fingers, a.holding


def joint_value_at(track: Sequence[tuple[float, float]], t: float) -> float:
    """The value of a joint track at time ``t`` [s], linear between samples."""
    i, s = _bracket([p[0] for p in track], t)
    if s == 0.0:
        return track[i][1]
    return (1.0 - s) * track[i][1] + s * track[i + 1][1]


def object_poses_at(script: DemoScript, layout: Layout, t: float) -> dict[str, SE3]:
    """Every object's ``T_robot_object`` at time ``t`` [s] under the attachment rule of this module.

    Replays the holds in time order: an object starts at its layout pose, is carried by the wrist
    between its hold's first and last waypoints, and stays where it was released (or, with a ride,
    moves with its part afterwards).
    """
    poses = dict(layout.poses)
    for t_grab, t_drop, side, name in _holds(script):
        if t_grab > t:
            continue
        wrist_grab, _, _ = hand_state_at(script.hands[side], t_grab)
        T_wrist_object = wrist_grab.inverse() @ poses[name]
        wrist_now, _, _ = hand_state_at(script.hands[side], min(t, t_drop))
        poses[name] = wrist_now @ T_wrist_object
    for ride in script.rides:
        if t > ride.t_s:
            track = script.joint_tracks[ride.joint]
            dq = joint_value_at(track, t) - joint_value_at(track, ride.t_s)
            T = poses[ride.object]
            poses[ride.object] = SE3.from_rotation_translation(
                T.rotation, T.translation + dq * np.asarray(ride.axis_robot)
            )
    return poses


def _holds(script: DemoScript) -> list[tuple[float, float, Side, str]]:
    """(t_start, t_end, side, object) of every hold, sorted by start time."""
    holds = []
    for side, waypoints in script.hands.items():
        start: HandWaypoint | None = None
        for w in waypoints:
            if start is not None and w.holding != start.holding:
                holds.append((start.t_s, w.t_s, side, start.holding))
                start = None
            if start is None and w.holding is not None:
                start = w
        if start is not None:
            holds.append((start.t_s, waypoints[-1].t_s, side, start.holding))
    return sorted(holds, key=lambda h: h[0])
