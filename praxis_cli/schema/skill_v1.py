"""Skill file schema, version 1 (``praxis.skill/1``).

A skill is what ``praxis compile`` writes and ``praxis run`` executes: the task's steps, where the demonstration
came from, the camera, the objects, and per arm an ordered list of keyframes with the EE pose in the robot
frame, its pose relative to the reference object (``T_object_ee = T_robot_object^-1 T_robot_ee``, the paper's
Delta T), the hand's 11 joint angles [deg] and 6 motor commands, and the verification record.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from praxis_cli.schema.common import (
    Camera,
    FiniteFloat,
    Name,
    Pose,
    SkillObject,
    Step,
    Strict,
)

SCHEMA_VERSION_V1 = "praxis.skill/1"

HandAnglesDeg = Annotated[list[FiniteFloat], Field(min_length=11, max_length=11)]
MotorCommands = Annotated[list[Annotated[int, Field(ge=0, le=1000)]], Field(min_length=6, max_length=6)]
Interaction = Literal["start", "end", "motion", "contact", "release", "closure_change"]


class IKSolution(Strict):
    """Joint positions that put the EE at the keyframe pose."""

    joint_names: list[Name] = Field(min_length=1, description="Joint names, in the order of positions_rad.")
    positions_rad: list[FiniteFloat] = Field(min_length=1, description="Joint positions [rad].")

    @model_validator(mode="after")
    def _same_length(self) -> IKSolution:
        if len(self.joint_names) != len(self.positions_rad):
            raise ValueError(
                f"ik has {len(self.joint_names)} joint names and {len(self.positions_rad)} positions, "
                "expected the same number"
            )
        return self


class Verification(Strict):
    """The result of checking one keyframe (IK reach, joint limits, self-collision, hand constraints)."""

    reached: bool
    position_error_m: FiniteFloat = Field(ge=0)
    rotation_error_rad: FiniteFloat = Field(ge=0)
    within_limits: bool
    collision_free: bool
    min_clearance_m: FiniteFloat = Field(description="Smallest distance between checked body pairs [m].")
    hand_ok: bool
    repaired: bool = Field(default=False, description="The pose was moved to a nearby feasible one.")
    repair_position_m: FiniteFloat = Field(default=0.0, ge=0, description="Repair deviation [m].")
    repair_rotation_rad: FiniteFloat = Field(default=0.0, ge=0, description="Repair deviation [rad].")
    reasons: list[str] = Field(default_factory=list, description="Why a check failed or was repaired.")


class Keyframe(Strict):
    """One keyframe of one arm."""

    t_s: FiniteFloat = Field(ge=0, description="Time from the first frame of the recording [s].")
    frame_index: int = Field(ge=0, description="Index of the source frame in the recording.")
    step: Name = Field(description="Name of the task step this keyframe belongs to.")
    interaction: Interaction = Field(description="Why this frame is a keyframe.")
    T_robot_ee: Pose = Field(description="EE pose in the robot (pelvis) frame.")
    reference_object: Name | None = Field(description="Object the EE pose is relative to, if any.")
    T_object_ee: Pose | None = Field(description="EE pose in the reference object's frame (Delta T).")
    object_poses: dict[Name, Pose] = Field(description="T_robot_object of each seen object at this keyframe.")
    hand_angles_deg: HandAnglesDeg = Field(description="11 Revo2 joint angles [deg], CONVENTIONS order.")
    motor_commands: MotorCommands = Field(description="6 Revo2 motor commands 0..1000, SDK order.")
    ik: IKSolution | None = Field(description="Arm joint solution, if solved.")
    verification: Verification | None = Field(description="Verification record, if verified.")

    @model_validator(mode="after")
    def _relative_pose_needs_reference(self) -> Keyframe:
        if (self.reference_object is None) != (self.T_object_ee is None):
            raise ValueError("reference_object and T_object_ee must be given together")
        return self


class Arms(Strict):
    """Keyframes per arm, each list ordered by time. An arm the task does not use has none."""

    left: list[Keyframe] = Field(default_factory=list)
    right: list[Keyframe] = Field(default_factory=list)


class Provenance(Strict):
    """Where the skill came from: enough to reproduce it."""

    recording: str = Field(description="File name of the source recording.")
    recording_sha256: Annotated[str, Field(pattern=r"^[0-9a-f]{64}$")]
    praxis_version: str
    settings: dict[str, str | int | float | bool | None] = Field(description="Compile settings, resolved.")


class Robot(Strict):
    """The robot model the skill was verified against."""

    model: str = Field(description="Robot model id, e.g. unitree_g1_29dof_rev_1_0+revo2.")
    hand_limits: str = Field(description="Revo2 joint-limit set used for motor commands.")
    ee_frame: str = Field(default="{side}_ee", description="EE frame name pattern on the robot model.")
    pelvis_drop_m: FiniteFloat = Field(
        default=0.0, ge=0.0,
        description="Stance the keyframes were verified at: the pelvis this far below its standing height [m]. "
                    "Object-anchored EE poses and object poses are recorded at the standing height; their IK "
                    "solutions are for the poses raised by this much in the robot frame.")


class SkillV1(Strict):
    """A compiled keyframe skill, schema version 1."""

    schema_version: Literal["praxis.skill/1"] = SCHEMA_VERSION_V1
    task: Name
    steps: list[Step] = Field(min_length=1)
    provenance: Provenance
    robot: Robot
    camera: Camera
    objects: list[SkillObject]
    arms: Arms

    @model_validator(mode="after")
    def _references_resolve(self) -> SkillV1:
        steps = {s.name for s in self.steps}
        objects = {o.name for o in self.objects}
        if len(objects) != len(self.objects):
            raise ValueError("object names are not unique")
        for side in ("left", "right"):
            previous = -1.0
            for k, kf in enumerate(getattr(self.arms, side)):
                where = f"arms.{side}[{k}]"
                if kf.step not in steps:
                    raise ValueError(f"{where}.step is {kf.step!r}, expected one of {sorted(steps)}")
                if kf.reference_object is not None and kf.reference_object not in objects:
                    raise ValueError(
                        f"{where}.reference_object is {kf.reference_object!r}, expected one of {sorted(objects)}"
                    )
                unknown = sorted(set(kf.object_poses) - objects)
                if unknown:
                    raise ValueError(
                        f"{where}.object_poses names {unknown}, expected names from {sorted(objects)}"
                    )
                if kf.t_s < previous:
                    raise ValueError(
                        f"{where}.t_s is {kf.t_s}, earlier than the keyframe before ({previous})"
                    )
                previous = kf.t_s
        return self
