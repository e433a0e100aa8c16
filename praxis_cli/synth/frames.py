"""Sampling a scripted demonstration at the camera's frame times (no rendering)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from praxis_cli.geometry import Side

START_NS = 1_700_000_000_000_000_000
"""Time stamp of frame 0 [ns]: a fixed epoch, so files do not depend on the wall clock."""


@dataclass(frozen=True)
class HandState:
    """One hand at one frame.

    Attributes:
        T_robot_wrist: (4, 4) wrist pose (CONVENTIONS ``{side}_hand``) in the robot frame [m].
        angles_deg: (11,) Revo2-equivalent angles [deg].
        holding: Object held, or None.
    """

    T_robot_wrist: np.ndarray
    angles_deg: np.ndarray
    holding: str | None


@dataclass(frozen=True)
class FrameState:
    """The scripted scene at one frame time.

    Attributes:
        index: Frame index from 0.
        t_ns: Frame time stamp [ns] (``START_NS + index * 1e9 / fps``, rounded).
        t_s: Time from the start of the demonstration [s].
        hands: Per side in the demonstration, its state.
        objects: Object name -> (4, 4) ``T_robot_object`` [m].
        joints: Hand-driven MuJoCo joint -> value [m or rad].
        step: Name of the step the frame is in, or None between steps.
    """

    index: int
    t_ns: int
    t_s: float
    hands: MappingProxyType
    objects: MappingProxyType
    joints: MappingProxyType
    step: str | None


def frame_count(duration_s: float, fps: float, max_duration_s: float | None = None) -> int:
    """Frames covering ``[0, duration]`` at ``fps`` [1/s], both ends included, optionally truncated."""
    if max_duration_s is not None:
        duration_s = min(duration_s, max_duration_s)
    return int(math.floor(duration_s * fps + 1e-9)) + 1


def frame_time_ns(index: int, fps: float) -> int:
    """Time stamp [ns] of frame ``index`` at ``fps`` [1/s]."""
    return START_NS + round(index * 1e9 / fps)


def sample_frame(script, layout, index: int, fps: float) -> FrameState:
    """The scene of ``script`` (a ``tasks.DemoScript`` on ``layout``) at frame ``index``."""
    from praxis_cli.tasks import hand_state_at, joint_value_at, object_poses_at

    t_s = index / fps
    hands = {}
    for side, waypoints in script.hands.items():
        T_robot_wrist, angles, holding = hand_state_at(waypoints, t_s)
        hands[Side(side)] = HandState(_frozen(T_robot_wrist.as_matrix()), _frozen(angles), holding)
    objects = {name: _frozen(T.as_matrix()) for name, T in object_poses_at(script, layout, t_s).items()}
    joints = {name: float(joint_value_at(track, t_s)) for name, track in script.joint_tracks.items()}
    step = next((name for t0, t1, name in script.steps if t0 <= t_s < t1), None)
    return FrameState(index, frame_time_ns(index, fps), t_s, MappingProxyType(hands),
                      MappingProxyType(objects), MappingProxyType(joints), step)


def _frozen(values) -> np.ndarray:
    array = np.array(values, dtype=np.float64)
    array.setflags(write=False)
    return array
