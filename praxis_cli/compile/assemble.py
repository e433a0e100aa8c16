"""The pure core of compile: hand tracks and object observations to per-arm keyframes and a draft skill."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from praxis_cli.compile import events as ev
from praxis_cli.compile import objects as obj
from praxis_cli.compile import retarget, se3_batch, steps
from praxis_cli.compile.keyframes import KeyframeSelection, select_keyframes, smoothed_magnitude
from praxis_cli.compile.options import CompileOptions
from praxis_cli.compile.robot_frame import ArmTrajectory, ee_poses, palm_points
from praxis_cli.compile.signals import gaussian_smooth
from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.objects import ObjectObservations
from praxis_cli.robots.revo2 import REVO2_JOINT_NAMES, REVO2_MOTOR_JOINTS
from praxis_cli.schema import Keyframe, Pose

_CONTROLLED = [REVO2_JOINT_NAMES.index(n) for n in REVO2_MOTOR_JOINTS]


@dataclass(frozen=True)
class ArmResult:
    """One arm after keyframe selection.

    Attributes:
        trajectory: The arm's samples.
        selection: Its keyframes and motion signals.
        closure: (N,) mean closure 0..1.
        stretches: (start, end, change) sample indices of every closure change (mean or one joint).
    """

    trajectory: ArmTrajectory
    selection: KeyframeSelection
    closure: np.ndarray
    stretches: tuple[tuple[int, int, float], ...] = ()


def arm_trajectory(track: Any, T_robot_camera: np.ndarray, options: CompileOptions) -> ArmTrajectory:
    """The EE trajectory, retargeted angles and motor commands over the valid frames of a hand track."""
    valid = np.asarray(track.valid, dtype=bool)
    angles = retarget.retarget_angles(np.asarray(track.angles_deg)[valid], options.hand_limits)
    return ArmTrajectory(
        side=Side(track.side).value, t_s=np.asarray(track.t_s, dtype=float)[valid],
        frame_index=np.asarray(track.frame_index, dtype=int)[valid],
        T_robot_ee=ee_poses(T_robot_camera, np.asarray(track.T_camera_wrist)[valid]),
        angles_deg=angles, motors=retarget.motor_commands(angles, options.hand_limits))


def arm_keyframes(traj: ArmTrajectory, points: Mapping[str, np.ndarray], options: CompileOptions) -> ArmResult:
    """Interaction events and keyframes of one arm."""
    normalised = np.clip(traj.angles_deg[:, _CONTROLLED] / retarget.h_max_deg(options.hand_limits), 0.0, 1.0)
    closure = normalised.mean(axis=1)
    grasps = ev.closure_changes(closure, traj.t_s, options.events)
    presses = ev.joint_changes(normalised, traj.t_s, options.events, grasps)
    palm = palm_points(traj.T_robot_ee, ev.PALM_IN_HAND_M)
    interactions = ev.closure_events(grasps, palm, points, options.events)
    interactions += [ev.Event(i, "closure_change") for a, b, _ in presses for i in (a, b)]
    _, smooth = smoothed_magnitude(traj.T_robot_ee, traj.t_s, options.keyframes)
    interactions += ev.motion_events(smooth, options.events)
    selection = select_keyframes(traj.T_robot_ee, traj.t_s, interactions, options.keyframes, traj.motors)
    return ArmResult(traj, selection, closure, tuple(sorted([*grasps, *presses])))


def _activity(arm: ArmResult, options: CompileOptions) -> steps.ArmActivity:
    traj = arm.trajectory
    angular = np.zeros(len(traj))
    if len(traj) > 1:
        w = np.linalg.norm(se3_batch.body_twists(traj.T_robot_ee, traj.t_s)[:, 3:], axis=1)
        angular = gaussian_smooth(np.concatenate([w[:1], w]), traj.t_s, options.keyframes.smoothing_s)
    t = traj.t_s
    stretches = tuple((float(t[a]), float(t[b]), c) for a, b, c in arm.stretches)
    return steps.ArmActivity(t, arm.selection.magnitude_smooth, angular, stretches)


def step_starts(task: Any, arms: Mapping[str, ArmResult], t_end_s: float, options: CompileOptions) -> tuple[float, ...]:
    """Start times [s] of steps 2..n from every keyframe of both arms."""
    kfs = [steps.StepKeyframe(side, float(a.trajectory.t_s[e.index]), e.kind)
           for side, a in arms.items() for e in a.selection.events]
    activity = {side: _activity(a, options) for side, a in arms.items()}
    seg = steps.SegmentOptions(motion_threshold=options.events.motion_threshold)
    return steps.segment_steps([(s.name, s.arm) for s in task.steps], kfs, activity, t_end_s, seg)


def _reference(step_name: str, side: str, t_s: float, arm: ArmResult, palm: np.ndarray,
               poses: Mapping[str, np.ndarray], task: Any, step_span: tuple[float, float]) -> str | None:
    """The step's reference object: named in the step, else the arm's interaction in the step, else nearest."""
    names = [o.name for o in task.objects if o.name in poses]
    for name in names:
        if name in step_name.lower().split():
            return name
    a, b = step_span
    for e in arm.selection.events:
        if e.object in poses and a <= arm.trajectory.t_s[e.index] < b:
            return e.object
    if not names:
        return None
    return min(names, key=lambda n: float(np.linalg.norm(poses[n][:3, 3] - palm)))


def draft_keyframes(side: str, arm: ArmResult, task: Any, starts: tuple[float, ...],
                    observations: ObjectObservations, T_robot_camera: np.ndarray) -> list[Keyframe]:
    """Schema keyframes of one arm (no verification yet)."""
    names = [s.name for s in task.steps]
    bounds = (0.0, *starts, np.inf)
    traj, out = arm.trajectory, []
    for e in arm.selection.events:
        t = float(traj.t_s[e.index])
        k = int(np.searchsorted(np.asarray(starts), t + 1e-9, side="right"))
        poses = obj.poses_at(observations, int(traj.frame_index[e.index]), T_robot_camera)
        T_ee = traj.T_robot_ee[e.index]
        palm = palm_points(T_ee[None], ev.PALM_IN_HAND_M)[0]
        ref = _reference(names[k], side, t, arm, palm, poses, task, (bounds[k], bounds[k + 1]))
        out.append(Keyframe(
            t_s=round(t, 6), frame_index=int(traj.frame_index[e.index]), step=names[k], interaction=e.kind,
            T_robot_ee=Pose.from_se3(SE3.from_matrix(T_ee)), reference_object=ref,
            T_object_ee=None if ref is None else Pose.from_se3(SE3.from_matrix(obj.relative_pose(poses[ref], T_ee))),
            object_poses={n: Pose.from_se3(SE3.from_matrix(T)) for n, T in poses.items()},
            hand_angles_deg=[round(float(v), 6) for v in traj.angles_deg[e.index]],
            motor_commands=[int(v) for v in traj.motors[e.index]], ik=None, verification=None))
    return out
