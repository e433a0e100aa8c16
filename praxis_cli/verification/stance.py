"""A skill at its stance: the robot-frame poses as the arms see them with the pelvis lowered.

``Robot.pelvis_drop_m`` records the stance a skill was verified at (``kinematics/stance.py``). The skill
keeps its poses at the standing height, where the recording put them; for the checks, every pose anchored
on an object (a keyframe with a reference object, and the object poses) rises by the drop. Keyframes
without a reference object are robot-frame poses and stay where they are, as at run time.
"""

from __future__ import annotations

from dataclasses import replace

from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.kinematics.stance import MAX_PELVIS_DROP_M, DropSearch, lowest_reaching_drop
from praxis_cli.schema import Keyframe, Pose, Skill


def raised_keyframe(kf: Keyframe, dz_m: float) -> Keyframe:
    """``kf`` with its object poses, and its EE pose when it has a reference object, moved up by ``dz_m`` [m]."""
    lift = SE3.from_translation((0.0, 0.0, dz_m))

    def up(pose: Pose) -> Pose:
        return Pose.from_se3(lift @ pose.to_se3())

    update = {"object_poses": {name: up(p) for name, p in kf.object_poses.items()}}
    if kf.reference_object is not None:
        update["T_robot_ee"] = up(kf.T_robot_ee)
    return kf.model_copy(update=update)


def _raised(skill: Skill, dz_m: float, drop_m: float) -> Skill:
    arms = {side: [raised_keyframe(kf, dz_m) for kf in getattr(skill.arms, side)] for side in ("left", "right")}
    return skill.model_copy(update={"arms": skill.arms.model_copy(update=arms),
                                    "robot": skill.robot.model_copy(update={"pelvis_drop_m": drop_m})})


def at_stance(skill: Skill) -> Skill:
    """The skill in the frame of its stance: anchored poses raised by its drop, recorded drop 0."""
    drop = skill.robot.pelvis_drop_m
    return skill if drop == 0.0 else _raised(skill, drop, 0.0)


def from_stance(skill: Skill, drop_m: float) -> Skill:
    """Inverse of :func:`at_stance` for a skill verified at ``drop_m`` [m]: poses back at the standing height."""
    return skill if drop_m == 0.0 else _raised(skill, -drop_m, drop_m)


def choose_drop(skill: Skill, kin: ArmKinematics, options: IKOptions,
                max_drop_m: float = MAX_PELVIS_DROP_M) -> DropSearch:
    """The smallest pelvis drop at which the most of the skill's object-anchored keyframes converge.

    The search solves without restarts (each arm warm-started along its keyframes), so it is cheap and
    picks the stance only; the verification at that stance then solves every keyframe in full.
    """
    targets = [(side, kf.T_robot_ee.to_se3()) for side in ("left", "right") for kf in getattr(skill.arms, side)
               if kf.reference_object is not None]
    quick = replace(options, max_restarts=0)
    return lowest_reaching_drop(kin, targets, quick, max_drop_m=max_drop_m)


__all__ = ["at_stance", "choose_drop", "from_stance", "raised_keyframe"]
