"""``compile_demo``: one recording and a task to a verified keyframe skill and a compile report.

Stages (each a function over values): perceive (hands + ArUco, the only pass over images) -> input checks
-> robot frame -> events and keyframes per arm -> steps -> objects and Delta T -> draft skill ->
verification and repair. I/O is only here (opening the recording) and in :func:`write_outputs`.
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

from praxis_cli import __version__
from praxis_cli.compile import assemble, checks, held_hands
from praxis_cli.compile import objects as obj
from praxis_cli.compile.options import CompileOptions
from praxis_cli.compile.perceive import Perception, ProgressFn, perceive, working_sides
from praxis_cli.compile.repair import VerifiedSkill, verify_and_repair
from praxis_cli.errors import VerificationError
from praxis_cli.geometry import SE3
from praxis_cli.schema import (
    Arms,
    ArucoPerception,
    Camera,
    Intrinsics,
    Marker,
    Pose,
    Provenance,
    Robot,
    SkillObject,
    SkillV1,
    Step,
)  # fmt: skip

ROBOT_MODEL_ID = "unitree_g1_29dof_rev_1_0+revo2"


@dataclass(frozen=True)
class CompileResult:
    """The compiled skill and the report data (``report`` is JSON-ready; see compile/report.py)."""

    skill: SkillV1
    report: dict[str, Any]


def sha256_file(path: Path) -> str:
    """Hex SHA-256 of a file, streamed."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _skill_objects(task: Any) -> list[SkillObject]:
    return [SkillObject(name=o.name, perception=ArucoPerception(markers=[
        Marker(dictionary=m.dictionary, marker_id=m.marker_id, size_m=m.size_m,
               T_object_marker=Pose.from_se3(m.T_object_marker)) for m in o.markers]))
        for o in task.objects if o.markers]


def _camera(perception: Perception) -> Camera:
    i = perception.intrinsics
    return Camera(frame_id=perception.camera_frame_id, intrinsics=Intrinsics(
        width=i.width, height=i.height, fx=i.fx, fy=i.fy, cx=i.cx, cy=i.cy,
        distortion_model=i.distortion_model, distortion=list(i.distortion)),
        T_robot_camera=Pose.from_se3(SE3.from_matrix(perception.T_robot_camera)))


def _with_held_hands(task: Any, perception: Perception,
                      options: CompileOptions) -> tuple[Perception, tuple[held_hands.HeldHand, ...]]:
    """``perception`` with hands hidden behind what they hold completed (``options.held_hands``)."""
    if not options.held_hands:
        return perception, ()
    hands, held = held_hands.complete_held_hands(perception.hands, perception.objects, task, working_sides(task),
                                                 perception.T_robot_camera)
    return dataclasses.replace(perception, hands=MappingProxyType(hands)), held


def compile_perception(task: Any, perception: Perception, options: CompileOptions,
                       provenance: Provenance) -> tuple[SkillV1, dict[str, Any]]:
    """The geometry of compile: checks, robot frame, keyframes, steps, objects; returns a draft skill.

    Raises:
        InvalidInputError: no hands, missing markers, missing wrist depth, inconsistent handedness.
    """
    checks.check_markers(task, perception)
    perception, held = _with_held_hands(task, perception, options)
    sides = checks.usable_sides(perception, options, {h.side: h.completed for h in held})
    depth_missing = checks.check_wrist_depth(perception, sides, options)
    trajs = {s.value: assemble.arm_trajectory(perception.hands[s], perception.T_robot_camera, options) for s in sides}
    checks.check_handedness({k: t.T_robot_ee for k, t in trajs.items()}, options)
    arms = {}
    for side, traj in trajs.items():
        points = obj.object_points(perception.objects, traj.frame_index, perception.T_robot_camera, task)
        arms[side] = assemble.arm_keyframes(traj, points, options)
    t_end = max(float(t.t_s[-1]) for t in trajs.values())
    starts = assemble.step_starts(task, arms, t_end, options)
    keyframes = {side: assemble.draft_keyframes(side, a, task, starts, perception.objects, perception.T_robot_camera,
                                                [b for other, b in arms.items() if other != side])
                 for side, a in arms.items()}
    skill = SkillV1(task=task.name, steps=[Step(name=s.name, arm=s.arm) for s in task.steps],
                    provenance=provenance, robot=Robot(model=ROBOT_MODEL_ID, hand_limits=options.hand_limits.value),
                    camera=_camera(perception), objects=_skill_objects(task), arms=Arms(**keyframes))
    data = {"arms": arms, "step_starts_s": starts, "depth_missing": depth_missing, "held_hands": held,
            "detection_rates": checks.detection_rates(perception.hands, perception.frame_count)}
    return skill, data


def at_chosen_stance(draft: SkillV1, options: CompileOptions) -> SkillV1:
    """``draft`` with the stance it is to be verified at (``Robot.pelvis_drop_m``, verification/stance.py)."""
    if options.max_pelvis_drop_m <= 0.0:
        return draft
    from praxis_cli.kinematics import ArmKinematics, IKOptions
    from praxis_cli.verification.stance import choose_drop

    drop = choose_drop(draft, ArmKinematics(), IKOptions(), options.max_pelvis_drop_m).drop_m
    return draft.model_copy(update={"robot": draft.robot.model_copy(update={"pelvis_drop_m": round(drop, 6)})})


def check_strict(verified: VerifiedSkill, options: CompileOptions) -> None:
    """With ``options.strict``, any dropped keyframe is an error.

    Raises:
        VerificationError: one line naming the count and the first drop (exit 4).
    """
    if options.strict and verified.dropped:
        first = verified.dropped[0]
        reason = first.reasons[0] if first.reasons else "infeasible"
        raise VerificationError(
            f"--strict: {len(verified.dropped)} keyframe(s) dropped, first {first.side} arm t={first.t_s:.2f} s "
            f"(step {first.step!r}): {reason[:200]}")


def compile_demo(recording_path: str | Path, options: CompileOptions, estimator: Any = None,
                 progress: ProgressFn | None = None) -> CompileResult:
    """Compile one demonstration into a verified skill.

    Args:
        recording_path: The MCAP recording.
        options: Task and settings.
        estimator: Hand estimator (``estimate(recording, hand_options) -> {Side: HandTrack}``); the default
            is MediaPipe + depth (``praxis_cli.perception.hands.estimate_hands``).
        progress: Called with (frames done, frames total) while the recording is read.

    Raises:
        InvalidInputError: bad input (exit 3), see :func:`compile_perception`.
        UnknownNameError: unknown task.
        VerificationError: with ``options.strict``, when a keyframe was dropped (exit 4).
    """
    from praxis_cli.compile import report as report_mod
    from praxis_cli.recording import ReadOptions, open_recording
    from praxis_cli.tasks import get_task

    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    task = get_task(options.task)
    path = Path(recording_path)
    recording = open_recording(path, ReadOptions(extrinsic_file=options.extrinsic_file,
                                                 intrinsics_file=options.intrinsics_file))
    perception = perceive(recording, task, options, estimator, progress)
    timings["perception_s"] = time.perf_counter() - t0
    provenance = Provenance(recording=path.name, recording_sha256=sha256_file(path), praxis_version=__version__,
                            settings=options.settings())
    t1 = time.perf_counter()
    draft, data = compile_perception(task, perception, options, provenance)
    timings["geometry_s"] = time.perf_counter() - t1
    t2 = time.perf_counter()
    verified = verify_and_repair(at_chosen_stance(draft, options), options.repair)
    timings["verification_s"] = time.perf_counter() - t2
    check_strict(verified, options)
    report = report_mod.build_report(verified, perception, data, timings)
    return CompileResult(verified.skill, report)


def write_outputs(result: CompileResult, skill_path: Path, report_dir: Path | None) -> None:
    """Write the skill (atomically) and, with ``report_dir``, ``compile_report.json`` and ``.html``."""
    from praxis_cli.compile import report as report_mod
    from praxis_cli.schema import save_skill

    if report_dir is not None:
        report_mod.write_report(result.report, report_dir)
    save_skill(result.skill, skill_path)


__all__ = [
    "CompileResult",
    "VerifiedSkill",
    "at_chosen_stance",
    "check_strict",
    "compile_demo",
    "compile_perception",
    "write_outputs",
]
