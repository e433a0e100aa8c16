"""The pure core of compile: hand tracks and object observations to per-arm keyframes and a draft skill."""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from praxis_cli.compile import events as ev
from praxis_cli.compile import holds, retarget, se3_batch, settle, steps
from praxis_cli.compile import objects as obj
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
    """The EE trajectory, retargeted angles and motor commands over the valid frames of a hand track.

    Gaps (the hand out of view) across which a motor command changes by more than ``options.max_motor_step``
    are bridged with interpolated samples (see :func:`gap_bridges`), so keyframes can split the change.
    """
    valid = np.asarray(track.valid, dtype=bool)
    t_all, f_all = np.asarray(track.t_s, dtype=float), np.asarray(track.frame_index, dtype=int)
    angles = retarget.retarget_angles(np.asarray(track.angles_deg)[valid], options.hand_limits)
    T = ee_poses(T_robot_camera, np.asarray(track.T_camera_wrist)[valid])
    rows = np.flatnonzero(valid)
    motors = retarget.motor_commands(angles, options.hand_limits)
    for a, inner in reversed(gap_bridges(rows, motors, options.max_motor_step)):
        s = (t_all[inner] - t_all[rows[a]]) / (t_all[rows[a + 1]] - t_all[rows[a]])
        ends = np.repeat(T[a:a + 2][None], len(s), axis=0)
        T = np.insert(T, a + 1, se3_batch.interpolate(ends[:, 0], ends[:, 1], s), axis=0)
        angles = np.insert(angles, a + 1, angles[a] + s[:, None] * (angles[a + 1] - angles[a]), axis=0)
        rows = np.insert(rows, a + 1, inner)
    return ArmTrajectory(side=Side(track.side).value, t_s=t_all[rows], frame_index=f_all[rows], T_robot_ee=T,
                         angles_deg=angles, motors=retarget.motor_commands(angles, options.hand_limits))


def gap_bridges(rows: np.ndarray, motors: np.ndarray, max_step: int) -> list[tuple[int, np.ndarray]]:
    """Where to bridge: (sample a, track rows strictly between samples a and a + 1), in sample order.

    A gap between consecutive samples gets ``ceil(jump / (0.8 max_step)) - 1`` evenly spaced rows (as many as
    the gap holds) when its largest motor-command jump exceeds ``max_step``.
    """
    out = []
    for a in np.flatnonzero(np.diff(rows) > 1):
        jump = float(np.max(np.abs(motors[a + 1] - motors[a])))
        if jump > max_step:
            n = min(int(np.ceil(jump / (0.8 * max_step))) - 1, int(rows[a + 1] - rows[a]) - 1)
            inner = np.unique(np.round(np.linspace(rows[a], rows[a + 1], n + 2)[1:-1]).astype(int))
            out.append((int(a), inner))
    return out


def arm_keyframes(traj: ArmTrajectory, points: Mapping[str, np.ndarray], options: CompileOptions) -> ArmResult:
    """Interaction events and keyframes of one arm.

    Its holds are kept closed (``compile/holds.py``; the events are found again on the filled closure) and its
    grasps settled to one pose each (``compile/settle.py``).
    """
    closure, grasps, presses, interactions = _closure_events(traj, points, options)
    if options.fill_holds:
        spans = holds.hold_spans(closure, grasps, interactions)
        if spans:
            angles = holds.filled_holds(traj.angles_deg, spans)
            traj = dataclasses.replace(traj, angles_deg=angles,
                                       motors=retarget.motor_commands(angles, options.hand_limits))
            closure, grasps, presses, interactions = _closure_events(traj, points, options)
    if options.settle_grasps:
        T = settle.settled_grasps(traj.T_robot_ee, traj.t_s, grasps, interactions, points)
        traj = dataclasses.replace(traj, T_robot_ee=T)
    interactions += [ev.Event(i, "closure_change") for a, b, _ in presses for i in (a, b)]
    _, smooth = smoothed_magnitude(traj.T_robot_ee, traj.t_s, options.keyframes)
    interactions += ev.motion_events(smooth, options.events)
    selection = select_keyframes(traj.T_robot_ee, traj.t_s, interactions, options.keyframes, traj.motors,
                                 options.max_motor_step)
    return ArmResult(traj, selection, closure, tuple(sorted([*grasps, *presses])))


def _closure_events(traj: ArmTrajectory, points: Mapping[str, np.ndarray], options: CompileOptions) -> tuple[
        np.ndarray, list[tuple[int, int, float]], list[tuple[int, int, float]], list[ev.Event]]:
    """(mean closure (N,), closure stretches, single-joint stretches, closure events) of one arm."""
    normalised = np.clip(traj.angles_deg[:, _CONTROLLED] / retarget.h_max_deg(options.hand_limits), 0.0, 1.0)
    closure = normalised.mean(axis=1)
    grasps = ev.closure_changes(closure, traj.t_s, options.events)
    presses = ev.joint_changes(normalised, traj.t_s, options.events, grasps)
    palm = palm_points(traj.T_robot_ee, ev.PALM_IN_HAND_M)
    return closure, grasps, presses, ev.closure_events(grasps, palm, points, options.events)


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


DESTINATION_RADIUS_M = 0.15
"""A held object's keyframe is relative to another object (where it is put) within this of the palm [m]."""


def _reference(step_name: str, arm: ArmResult, palm: np.ndarray, poses: Mapping[str, np.ndarray], task: Any,
               step_span: tuple[float, float], carried: Collection[str] = ()) -> str | None:
    """The keyframe's reference object.

    A hand carrying an object moves relative to where it is put: the nearest other object within
    ``DESTINATION_RADIUS_M`` of the palm (the tray under the placed cup, the cup under the pouring bottle),
    else the carried object itself, whatever the step names ("move to tray" while the tray is still far).
    The runtime re-grounds a carried object's keyframes through the hold its hand achieved. Otherwise the
    step's object (:func:`_step_reference`).
    """
    held = [n for n in carried if n in poses]
    if not held:
        return _step_reference(step_name, arm, palm, poses, task, step_span)
    others = [n for n in poses if n not in held]
    near = min(others, key=lambda n: float(np.linalg.norm(poses[n][:3, 3] - palm)), default=None)
    if near is not None and float(np.linalg.norm(poses[near][:3, 3] - palm)) < DESTINATION_RADIUS_M:
        return near
    return held[0]


def _step_reference(step_name: str, arm: ArmResult, palm: np.ndarray, poses: Mapping[str, np.ndarray],
                    task: Any, step_span: tuple[float, float]) -> str | None:
    """The step's object: named in the step, else the arm's interaction in the step, else the nearest."""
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


def _held(arm: ArmResult, index: int) -> dict[str, tuple[int, int | None]]:
    """Objects this arm holds at sample ``index`` -> frames of their contact and release (None: never)."""
    held: dict[str, tuple[int, int | None]] = {}
    events = sorted(arm.selection.events, key=lambda e: e.index)
    for e in events:
        if e.index > index:
            break
        if e.kind == "contact" and e.object:
            release = next((int(arm.trajectory.frame_index[r.index]) for r in events
                            if r.index > e.index and r.kind == "release" and r.object == e.object), None)
            held[e.object] = (int(arm.trajectory.frame_index[e.index]), release)
        elif e.kind == "release" and e.object:
            held.pop(e.object, None)
    return held


def _holds(arms: Sequence[ArmResult]) -> dict[str, list[tuple[int, int | None]]]:
    """Object -> the (contact, release) frames of every arm's holds of it (release None: never let go)."""
    out: dict[str, list[tuple[int, int | None]]] = {}
    for a in arms:
        for e in a.selection.events:
            if e.kind == "contact" and e.object:
                held = _held(a, e.index).get(e.object)
                if held is not None:
                    out.setdefault(e.object, []).append(held)
    return out


def _ee_at_frame(traj: ArmTrajectory, frame: int) -> np.ndarray | None:
    """The arm's EE pose (4, 4) at a recording frame, when the trajectory has a sample there."""
    i = int(np.searchsorted(traj.frame_index, frame))
    return traj.T_robot_ee[i] if i < len(traj) and traj.frame_index[i] == frame else None


def _at_frame(arm: ArmResult, frame: int) -> int:
    """The sample index of ``arm`` at or just before a recording frame (0 before its first sample)."""
    return max(int(np.searchsorted(arm.trajectory.frame_index, frame, side="right")) - 1, 0)


def object_poses(arms: Sequence[ArmResult], observations: ObjectObservations, T_robot_camera: np.ndarray,
                 task: Any) -> Callable[[int], Mapping[str, np.ndarray]]:
    """A function of a recording frame: object -> ``T_robot_object`` (4, 4) there (read-only; cached).

    At rest: ``objects.resting_poses``; held: carried by the hand that holds it (``objects.carried_poses``),
    from the object's pose at that hand's contact. A later arm in ``arms`` overrides an earlier one where both
    hold an object (a hand-over).
    """
    holds, pivots = _holds(arms), obj.marker_centres(task)

    def unseen(name: str, rest: tuple[int, int]) -> np.ndarray | None:
        """The pose of an object never seen at ``rest``, from the hand that grasps it at the rest's end."""
        sightings = obj.poses_at(observations, rest[1], T_robot_camera)  # the nearest to the grasp
        for a in arms:
            hold = _held(a, _at_frame(a, rest[1])).get(name)
            T_ee = _ee_at_frame(a.trajectory, rest[1])
            if hold is None or hold[0] != rest[1] or T_ee is None or name not in sightings:
                continue
            pivot_ee = obj.pivot_in_hand(name, hold, observations, lambda g, a=a: _ee_at_frame(a.trajectory, g),
                                         T_robot_camera, pivots.get(name, np.zeros(3)))
            if pivot_ee is not None:
                return obj.unseen_rest_pose(sightings[name], pivots.get(name, np.zeros(3)), T_ee, pivot_ee)
        return None

    @functools.cache
    def at(f: int) -> Mapping[str, np.ndarray]:
        poses = obj.resting_poses(obj.poses_at(observations, f, T_robot_camera), f, holds, observations,
                                  T_robot_camera, pivots, unseen)
        for a in arms:
            poses = obj.carried_poses(poses, _held(a, _at_frame(a, f)), observations, f,
                                      lambda g, a=a: _ee_at_frame(a.trajectory, g), T_robot_camera,
                                      grasped=lambda name, g: at(g).get(name), pivots=pivots)
        return MappingProxyType(poses)

    return at


def draft_keyframes(side: str, arm: ArmResult, task: Any, starts: tuple[float, ...],
                    observations: ObjectObservations, T_robot_camera: np.ndarray,
                    others: Sequence[ArmResult] = ()) -> list[Keyframe]:
    """Schema keyframes of one arm (no verification yet); ``others``: the other arms, for what they hold."""
    names = [s.name for s in task.steps]
    bounds = (0.0, *starts, np.inf)
    traj, out = arm.trajectory, []
    poses_at = object_poses((arm, *others), observations, T_robot_camera, task)
    for e in arm.selection.events:
        t, frame = float(traj.t_s[e.index]), int(traj.frame_index[e.index])
        k = int(np.searchsorted(np.asarray(starts), t + 1e-9, side="right"))
        poses = poses_at(frame)
        T_ee = traj.T_robot_ee[e.index]
        palm = palm_points(T_ee[None], ev.PALM_IN_HAND_M)[0]
        carried = [name for name, (contact, _) in _held(arm, e.index).items() if contact < frame]
        ref = _reference(names[k], arm, palm, poses, task, (bounds[k], bounds[k + 1]), carried)
        out.append(Keyframe(
            t_s=round(t, 6), frame_index=frame, step=names[k], interaction=e.kind,
            T_robot_ee=Pose.from_se3(SE3.from_matrix(T_ee)), reference_object=ref,
            T_object_ee=None if ref is None else Pose.from_se3(SE3.from_matrix(obj.relative_pose(poses[ref], T_ee))),
            object_poses={n: Pose.from_se3(SE3.from_matrix(T)) for n, T in poses.items()},
            hand_angles_deg=[round(float(v), 6) for v in traj.angles_deg[e.index]],
            motor_commands=[int(v) for v in traj.motors[e.index]], ik=None, verification=None))
    return out
