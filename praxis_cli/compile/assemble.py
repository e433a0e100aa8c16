"""The pure core of compile: hand tracks and object observations to per-arm keyframes and a draft skill."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from praxis_cli.compile import events as ev
from praxis_cli.compile import objects as obj
from praxis_cli.compile import retarget, steps
from praxis_cli.compile.keyframes import KeyframeSelection, select_keyframes
from praxis_cli.compile.options import CompileOptions
from praxis_cli.compile.robot_frame import ArmTrajectory, ee_poses, palm_points
from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.objects import ObjectObservations
from praxis_cli.robots.revo2 import REVO2_MOTOR_JOINTS, REVO2_JOINT_NAMES
from praxis_cli.schema import Keyframe, Pose

_CONTROLLED = [REVO2_JOINT_NAMES.index(n) for n in REVO2_MOTOR_JOINTS]


@dataclass(frozen=True)
class ArmResult:
    """One arm after keyframe selection: its trajectory, the selection and the closure signal."""

    trajectory: ArmTrajectory
    selection: KeyframeSelection
    closure: np.ndarray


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
    closure = ev.closure_signal(traj.angles_deg[:, _CONTROLLED], retarget.h_max_deg(options.hand_limits))
    palm = palm_points(traj.T_robot_ee, ev.PALM_IN_HAND_M)
    interactions = ev.closure_events(closure, traj.t_s, palm, points, options.events)
    from praxis_cli.compile.keyframes import smoothed_magnitude

    _, smooth = smoothed_magnitude(traj.T_robot_ee, traj.t_s, options.keyframes)
    interactions += ev.motion_events(smooth, options.events)
    selection = select_keyframes(traj.T_robot_ee, traj.t_s, interactions, options.keyframes, traj.motors)
    return ArmResult(traj, selection, closure)


def step_starts(task: Any, arms: Mapping[str, ArmResult], t_end_s: float) -> tuple[float, ...]:
    """Start times [s] of steps 2..n from every keyframe of both arms."""
    kfs = [steps.StepKeyframe(side, float(a.trajectory.t_s[e.index]), e.kind)
           for side, a in arms.items() for e in a.selection.events]
    activity = {side: steps.ArmActivity(a.trajectory.t_s, a.selection.magnitude_smooth) for side, a in arms.items()}
    return steps.segment_steps([(s.name, s.arm) for s in task.steps], kfs, activity, t_end_s)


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
