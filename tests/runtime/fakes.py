"""Test doubles for the runtime: a fake world whose objects follow a closed hand, and task-shaped skills."""

from __future__ import annotations

import hashlib
from collections.abc import Mapping

import numpy as np

from praxis_cli.backends.fake import FakeBackend, FakeOptions, closing_contact
from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, motors_from_angles
from praxis_cli.robots import arm_joint_names
from praxis_cli.runtime.interface import StartPose, TactileReading
from praxis_cli.schema import (
    Arms,
    ArucoPerception,
    Camera,
    Intrinsics,
    Keyframe,
    Marker,
    Pose,
    Provenance,
    Robot,
    SkillObject,
    SkillV1,
    Step,
)
from praxis_cli.tasks import demo_script, get_task, object_poses_at


class GraspingFake(FakeBackend):
    """FakeBackend whose objects attach to a closed hand near them and stay where they are released.

    Args:
        layout: Object name -> ``T_robot_object`` for the robot at its ready pose.
        start: Start pose relative to the ready pose.
    """

    def __init__(self, layout: Mapping[str, SE3], start: StartPose = StartPose(), tactile: bool = True) -> None:  # noqa: B008
        contacts = _both_hands() if tactile else None
        super().__init__(FakeOptions(object_poses=dict(layout), contacts=contacts, time_constant_s=0.03))
        self.start = start
        self.kin = ArmKinematics()
        self.attached: dict[str, tuple[Side, SE3]] = {}
        self.max_attached = 0

    def connect(self) -> None:
        if self._connected:
            return
        super().connect()
        ready = self._T_world_robot0
        self._base.reset(ready @ self.start.T_ready_start())
        self.world = {n: ready @ T for n, T in self.options.object_poses.items()}

    def tick(self) -> float:
        t = super().tick()
        T_world_pelvis = self._base.state().T_world_pelvis
        motors = self._motors()
        for side in Side:
            q = np.array([self._q[n] for n in arm_joint_names(str(side))])
            T_world_ee = T_world_pelvis @ self.kin.forward(q, str(side))
            closed = float(np.mean(np.asarray(motors[side])[[0, 2, 3, 4, 5]])) >= 400  # flexion, not thumb rotation
            held = [n for n, (s, _) in self.attached.items() if s == side]
            if not closed:
                for n in held:
                    del self.attached[n]
            elif not held:
                near = [n for n, T in self.world.items() if n not in self.attached
                        and np.linalg.norm(T.translation - T_world_ee.translation) < 0.14]
                if near:
                    self.attached[near[0]] = (side, T_world_ee.inverse() @ self.world[near[0]])
            for n, (s, T_ee_obj) in self.attached.items():
                if s == side:
                    self.world[n] = T_world_ee @ T_ee_obj
        self.max_attached = max(self.max_attached, len(self.attached))
        return t

    def object_poses(self) -> dict[str, SE3]:
        T_pelvis_world = self._base.state().T_world_pelvis.inverse()
        return {n: T_pelvis_world @ T for n, T in self.world.items()}


def _both_hands():  # noqa: ANN202
    left, right = closing_contact(Side.LEFT), closing_contact(Side.RIGHT)

    def script(t_s: float, motors: Mapping[Side, np.ndarray]) -> Mapping[Side, TactileReading]:
        return {**left(t_s, motors), **right(t_s, motors)}

    return script


def _reference(poses: Mapping[str, SE3], T_ee: SE3, holding: str | None) -> str:
    others = {n: T for n, T in poses.items() if n != holding}
    if not others:
        return holding or next(iter(poses))
    near = min(others, key=lambda n: np.linalg.norm(others[n].translation - T_ee.translation))
    if holding is None or np.linalg.norm(others[near].translation - T_ee.translation) < 0.15:
        return near
    return holding


def task_skill(task_name: str, layout=None) -> SkillV1:  # noqa: ANN001
    """A skill from a task's scripted demonstration: wrist waypoints are the EE keyframes (robot frame)."""
    task = get_task(task_name)
    layout = layout or task.default_layout()
    script = demo_script(task, layout)
    objects = [o.name for o in task.objects]
    arms: dict[str, list[Keyframe]] = {}
    for side, waypoints in script.hands.items():
        kfs = []
        for w in waypoints:
            T_ee = w.T_robot_wrist  # {side}_ee is the human wrist frame (CONVENTIONS); reach is the runtime's
            step = next((name for t0, t1, name in script.steps if t0 - 1e-9 <= w.t_s <= t1 + 1e-9), script.steps[0][2])
            poses = {n: T for n, T in object_poses_at(script, layout, w.t_s).items() if n in objects}
            ref = _reference(poses, T_ee, w.holding)
            kfs.append(Keyframe(
                t_s=w.t_s, frame_index=int(round(w.t_s * 15)), step=step, interaction="motion",
                T_robot_ee=Pose.from_se3(T_ee), reference_object=ref,
                T_object_ee=Pose.from_se3(poses[ref].inverse() @ T_ee),
                object_poses={n: Pose.from_se3(T) for n, T in poses.items()},
                hand_angles_deg=list(w.finger_angles_deg),
                motor_commands=[int(v) for v in motors_from_angles(w.finger_angles_deg)], ik=None, verification=None))
        arms[str(side)] = kfs
    marker = Marker(dictionary="DICT_4X4_50", marker_id=2, size_m=0.03, T_object_marker=Pose.from_se3(SE3.identity()))
    return SkillV1(
        task=task.name, steps=[Step(name=s.name, arm=s.arm) for s in task.steps],
        provenance=Provenance(recording="scripted", recording_sha256=hashlib.sha256(b"scripted").hexdigest(),
                              praxis_version="test", settings={}),
        robot=Robot(model="unitree_g1_29dof_rev_1_0+revo2", hand_limits="description"),
        camera=Camera(frame_id="camera_color_optical_frame",
                      intrinsics=Intrinsics(width=640, height=480, fx=605.0, fy=605.0, cx=320.0, cy=240.0),
                      T_robot_camera=Pose.from_se3(SE3.identity())),
        objects=[SkillObject(name=n, perception=ArucoPerception(markers=[marker])) for n in objects],
        arms=Arms(**arms),
    )
