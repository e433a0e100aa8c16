"""The frames of a completed hold: the grasp carried by the object, with its reach and withdrawal.

``compile/held_hands.py`` finds which hidden hand holds an object over which frames, and its grasp; this module
writes its frames (:func:`completed_frames`): through the run, the grasp carried by the object with the fingers
in the power wrap (``tasks.presets.POWER``); before it, where the side is not seen, a reach over ``REACH_S``
from the pre-grasp (``tasks.choreography.back_off``) in ``REACH_SHAPE`` and a closure over ``CLOSE_S`` at the
grasp; after it, an opening over ``OPEN_S`` and a withdrawal along the fingers over ``WITHDRAW_S``. The
completion owns its frames up to the end of the hold: a sighting during the reach is replaced (see
:func:`with_completed`); a run the side is seen holding just before (after) gets no reach (withdrawal).
Completed frames are valid, not detected, at confidence ``COMPLETED_CONFIDENCE``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

import numpy as np

from praxis_cli.compile import se3_batch
from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.hands.skeleton import REFERENCE_BONES_M, landmarks_in_frame
from praxis_cli.perception.hands.track import HandTrack
from praxis_cli.tasks import OPEN, POWER, PREGRASP
from praxis_cli.tasks.choreography import back_off, slid_back

REACH_S = 0.8
"""Duration of the completed reach from the pre-grasp [s] (the tasks' scripted reach into a grasp, 0.8 s)."""
WITHDRAW_S = 0.5
"""Duration of the completed withdrawal [s]."""
CLOSE_S = 0.5
"""Duration of the completed closure [s] (``tasks.choreography.GRASP_S``)."""
OPEN_S = 0.3
"""Duration of the completed opening [s]."""
PREGRASP_M = (0.10, 0.04)
"""The completed pre-grasp: back along the palm normal and up [m] (``back_off``)."""
WITHDRAW_M = (0.08, 0.03)
"""The completed withdrawal: back along the fingers and up [m] (``slid_back``): a hand backing off along its
palm normal pulls a wrapped cup with it."""
REACH_SHAPE = PREGRASP
"""The hand's shape through the completed reach and at the start of the closure (11 angles [deg]): fingers
slightly curled, the thumb half turned. Measured over 10 random Hand Over layouts (MediaPipe sample, right hand
completed): an open hand arriving at the grasp with a 0.5 s reach and a 0.3 s closure knocked the cup over in
the closing hand in 10 of 10 (its reach kept by the verification); this reach brought it to the left hand in 10."""
SEEN_CONFIDENCE = 0.5
"""A hand frame at this confidence or more is seen (the Hand Over right hand's hidden-hold frames: 0.19-0.30)."""
COMPLETED_CONFIDENCE = 0.3
"""Confidence of a completed frame (as a bridged one)."""


def seen_frames(track: HandTrack | None, frames: np.ndarray) -> np.ndarray:
    """(N,) the side is seen at each of ``frames`` (valid, confidence >= ``SEEN_CONFIDENCE``)."""
    if track is None:
        return np.zeros(len(frames), dtype=bool)
    return np.asarray(track.valid)[frames] & (np.asarray(track.confidence)[frames] >= SEEN_CONFIDENCE)


def blank_track(template: HandTrack, side: Side) -> HandTrack:
    """A track of ``side`` over ``template``'s frames that is nowhere valid (a side never seen)."""
    n = len(template.t_s)
    return HandTrack(side, template.t_s, template.frame_index, np.zeros(n, bool), np.zeros(n, bool),
                     np.tile(np.eye(4), (n, 1, 1)), np.zeros((n, 21, 3)), np.zeros((n, 11)), np.zeros(n),
                     template.bone_lengths_m)


def _lerp(a: Sequence[float], b: Sequence[float], n: int) -> np.ndarray:
    """(n, 11) angles from ``a`` toward ``b``, reaching ``b`` at the last row."""
    s = np.arange(1, n + 1)[:, None] / max(n, 1)
    return (1.0 - s) * np.asarray(a) + s * np.asarray(b)


def _in_robot(T_camera_wrist: np.ndarray, T_robot_camera: np.ndarray, move: Callable[[SE3], SE3]) -> np.ndarray:
    """(4, 4) ``move`` applied to a camera-frame wrist pose in the robot frame, back in the camera frame."""
    T_rc = SE3.from_matrix(T_robot_camera)
    return (T_rc.inverse() @ move(T_rc @ SE3.from_matrix(T_camera_wrist))).as_matrix()


def _segment(T_from: np.ndarray, T_to: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(len(s), 4, 4) poses at fractions ``s`` from ``T_from`` to ``T_to``."""
    return se3_batch.interpolate(np.repeat(T_from[None], len(s), 0), np.repeat(T_to[None], len(s), 0), s)


def completed_frames(run: np.ndarray, T_camera_object: np.ndarray, T_object_wrist: np.ndarray,
                     T_robot_camera: np.ndarray, dt_s: float, reach: bool = True,
                     withdraw: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(frames (M,), ``T_camera_wrist`` (M, 4, 4), angles (M, 11)) of a completed hold, reach and withdrawal.

    Frames may lie outside the clip; :func:`with_completed` keeps those inside it.

    Args:
        run: (N,) the frames the hand holds the object through.
        T_camera_object: (N, 4, 4) the object at those frames.
        T_object_wrist: (4, 4) the grasp.
        T_robot_camera: (4, 4) the camera in the robot frame.
        dt_s: Frame period [s].
        reach: Complete the reach and closure before the run (False: the hand is seen holding just before).
        withdraw: Complete the opening and withdrawal after it (False: it is seen holding just after).
    """
    n_close, n_open = max(int(round(CLOSE_S / dt_s)), 1), max(int(round(OPEN_S / dt_s)), 1)
    n_reach, n_withdraw = int(round(REACH_S / dt_s)), int(round(WITHDRAW_S / dt_s))
    n_close, n_reach = (n_close, n_reach) if reach else (0, 0)
    n_open, n_withdraw = (n_open, n_withdraw) if withdraw else (0, 0)
    held = T_camera_object @ T_object_wrist
    pre = _in_robot(held[0], T_robot_camera, lambda T: back_off(T, *PREGRASP_M))
    away = _in_robot(held[-1], T_robot_camera, lambda T: slid_back(T, *WITHDRAW_M))
    reach_poses = _segment(pre, held[0], np.arange(n_reach) / max(n_reach, 1))
    withdrawal = _segment(held[-1], away, np.arange(1, n_withdraw + 1) / max(n_withdraw, 1))
    poses = np.concatenate([reach_poses, np.repeat(held[:1], n_close, 0), held, np.repeat(held[-1:], n_open, 0),
                            withdrawal])
    angles = np.concatenate([np.tile(REACH_SHAPE, (n_reach, 1)), _lerp(REACH_SHAPE, POWER, n_close),
                             np.tile(POWER, (len(run), 1)), _lerp(POWER, OPEN, n_open),
                             np.tile(OPEN, (n_withdraw, 1))])
    first = int(run[0]) - n_close - n_reach
    return np.arange(first, first + len(poses)), poses, angles


def with_completed(track: HandTrack, frames: np.ndarray, T_camera_wrist: np.ndarray, angles_deg: np.ndarray,
                   run: np.ndarray) -> tuple[HandTrack, np.ndarray]:
    """``track`` with the completed frames written (all up to the end of ``run``; after it only where not seen).

    A sighting during the completed reach is replaced by it: Pour Water's right hand, seen for two frames on
    its way down onto the bottle from above, lay 6-9 cm above the reach from the side into the modelled grasp;
    kept, the keyframes went down, up to the sightings and down again, and the robot's hand, coming from
    them, knocked the bottle over on its way to its own pre-grasp (3 of 3 traced layouts; the reach through
    the sightings instead, knocked it over in 8 of 10).

    Returns:
        The new track and the frames written.
    """
    n = len(track.t_s)
    inside = (frames >= 0) & (frames < n)
    frames, T_camera_wrist, angles_deg = frames[inside], T_camera_wrist[inside], angles_deg[inside]
    keep = ~seen_frames(track, frames) | (frames <= run[-1])
    frames, T_camera_wrist, angles_deg = frames[keep], T_camera_wrist[keep], angles_deg[keep]
    arrays = {k: np.array(getattr(track, k)) for k in ("valid", "T_camera_wrist", "landmarks_camera",
                                                      "angles_deg", "confidence")}
    arrays["valid"][frames] = True
    arrays["T_camera_wrist"][frames] = T_camera_wrist
    arrays["angles_deg"][frames] = angles_deg
    arrays["confidence"][frames] = COMPLETED_CONFIDENCE
    left = track.side is Side.LEFT
    bones = track.bone_lengths_m if np.any(track.bone_lengths_m > 0) else REFERENCE_BONES_M
    arrays["landmarks_camera"][frames] = [landmarks_in_frame(T, bones, a, left=left)
                                          for T, a in zip(T_camera_wrist, angles_deg, strict=True)]
    return dataclasses.replace(track, **arrays), frames


__all__ = ["COMPLETED_CONFIDENCE", "SEEN_CONFIDENCE", "blank_track", "completed_frames", "seen_frames",
           "with_completed"]
