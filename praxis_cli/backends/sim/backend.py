"""``MujocoSimBackend``: the task scene with the G1 + Revo2 in MuJoCo physics, behind the runtime's Backend.

One control tick (20 ms) is ten 2 ms physics steps. Each step the whole-body controller moves the floating
base (kinematic base, ``backends/wbc.py``), the Revo2 motor targets slew toward their commands at the
joints' velocity limits, and MuJoCo integrates the arms, waist, hands, objects and contacts. Arm and
waist targets go straight to their position actuators (``actuators.py``); the legs hold the standing
posture of the commanded pelvis height (``legs.py``).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from praxis_cli.backends.limits import (
    angles_from_motor_commands,
    arm_joints,
    body_targets,
    clip_command,
    joint_ranges,
    motor_joint_names,
    motor_positions_from_angles,
)
from praxis_cli.backends.sim.camera import HeadCameraRenderer
from praxis_cli.backends.sim.contacts import contact_forces
from praxis_cli.backends.sim.legs import standing_leg_posture
from praxis_cli.backends.sim.options import SimOptions
from praxis_cli.backends.sim.scene import HEAD_CAMERA, build_sim_spec
from praxis_cli.backends.sim.state import BaseWriter, SimIndex, pelvis_pose, write_base
from praxis_cli.backends.sim.tactile import FingertipTactile
from praxis_cli.errors import BackendUnavailableError, UnknownNameError
from praxis_cli.geometry import SE3, SO3, Side
from praxis_cli.robots import FULL_JOINT_NAMES
from praxis_cli.runtime.interface import (
    CONTROL_DT_S,
    BaseState,
    CameraFrame,
    Command,
    Observation,
    StartPose,
)
from praxis_cli.tasks import Layout, TaskDefinition


class MujocoSimBackend:
    """The MuJoCo simulator backend (Backend + GroundTruth).

    Args:
        task: The task whose scene is simulated.
        layout: Initial object poses (robot frame); the task's default layout when None.
        options: Simulator settings.

    The constructor only stores its arguments; :meth:`connect` builds and compiles the model.
    """

    name = "sim"

    def __init__(
        self, task: TaskDefinition, layout: Layout | None = None, options: SimOptions | None = None
    ) -> None:
        self.task = task
        self.layout = layout or task.default_layout()
        self.options = options or SimOptions()
        self.model = self.data = None
        self._camera: HeadCameraRenderer | None = None
        self.start = StartPose()
        """Start pose relative to the layout's ready pose; set before ``connect`` (navigation protocols)."""

    # -- lifecycle ---------------------------------------------------------------------------------
    def connect(self) -> None:
        """Build, compile and reset the simulation (idempotent)."""
        if self.model is not None:
            return
        import mujoco

        try:
            spec = build_sim_spec(self.task, self.layout, self.options)
            spec.option.timestep = self.options.physics_timestep_s
            self.model = spec.compile()
        except (ValueError, RuntimeError) as exc:
            raise BackendUnavailableError(f"cannot compile the {self.task.name} simulation: {exc}") from exc
        self.data = mujoco.MjData(self.model)
        self._index = SimIndex(self.model, self.task)
        self._tactile = FingertipTactile(self.model)
        self._base_writer = BaseWriter(self._index)
        dt = float(self.model.opt.timestep)
        self._hand_slew = {side: _HandSlew(side, dt, self._index.actuator) for side in Side}
        self._steps_per_tick = max(1, round(CONTROL_DT_S / self.options.physics_timestep_s))
        self._reset()

    def _reset(self) -> None:
        import mujoco

        mujoco.mj_resetData(self.model, self.data)
        self._wbc = self.options.make_whole_body()
        self._wbc.reset(pelvis_pose(self.data, self._index) @ self.start.T_ready_start())
        write_base(self.data, self._index, self._wbc.state())
        self._base_command = None
        self._hand_targets = {s: np.zeros(6) for s in Side}  # actuated joint targets [rad]
        self._hand_motors: dict[Side, np.ndarray] = {}  # the motor commands they come from
        self._ctrl = np.zeros(self.model.nu)  # actuator targets [rad], in actuator id order
        self._leg_height: float | None = None
        self._hold_legs()
        for side in Side:
            for name, value in zip(arm_joints(side), self.options.initial_arm_q(side), strict=True):
                self._ctrl[self._index.actuator[name]] = value
                self.data.qpos[self._index.qpos[name]] = value
        self.data.ctrl[:] = self._ctrl
        mujoco.mj_forward(self.model, self.data)

    def _set_targets(self, targets: dict[str, float]) -> None:
        """Actuator name -> target [rad] into the control vector."""
        for name, value in targets.items():
            self._ctrl[self._index.actuator[name]] = value

    def _hold_legs(self) -> None:
        """Leg targets for the controller's current pelvis height (recomputed when the height changes)."""
        height = self._wbc.state().height_m
        if height != self._leg_height:
            self._leg_height = height
            self._set_targets(standing_leg_posture(height))

    def close(self) -> None:
        """Release the renderer and the model (idempotent)."""
        if self._camera is not None:
            self._camera.close()
            self._camera = None
        self.model = self.data = None

    def __enter__(self) -> MujocoSimBackend:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _require(self) -> None:
        if self.model is None:
            raise BackendUnavailableError("the sim backend is not connected, expected connect() first")

    # -- I/O -----------------------------------------------------------------------------------------
    def command(self, command: Command) -> Command:
        """Clip ``command`` to the limits and queue it for the next tick; returns the clipped command."""
        self._require()
        sent = clip_command(command)
        self._set_targets(body_targets(sent))
        for side, motors in sent.hand_motors.items():
            if not np.array_equal(motors, self._hand_motors.get(side)):  # unchanged: the slew knows the array
                self._hand_motors[side] = motors
                self._hand_targets[side] = angles_from_motor_commands(side, motors)
        self._base_command = sent.base
        return sent

    def tick(self) -> float:
        """Advance one 20 ms control tick; returns the simulation time [s]."""
        import mujoco

        self._require()
        m, d = self.model, self.data
        self._hold_legs()
        kinematic = self._wbc.kinematic
        for _ in range(self._steps_per_tick):
            self._wbc.update(self._base_command, m.opt.timestep)
            base = self._wbc.state()
            self._slew_hands()
            d.ctrl[:] = self._ctrl
            if kinematic:  # the base where the controller puts it; physics moves the rest
                self._base_writer.write(d, base)
            mujoco.mj_step(m, d)
        if kinematic:  # each step's write before mj_step undoes the previous step's integration of the base
            self._base_writer.write(d, base)
        mujoco.mj_forward(m, d)
        return float(d.time)

    def _slew_hands(self) -> None:
        """Move each Revo2 motor's joint target toward its command at the joint's velocity limit, one step."""
        for side in Side:
            self._hand_slew[side].step(self._ctrl, self._hand_targets[side])

    def observe(self) -> Observation:
        """Joint states, hand motor positions, fingertip tactile and base odometry at the current tick."""
        self._require()
        d, idx = self.data, self._index
        q = {n: float(d.qpos[idx.qpos[n]]) for n in FULL_JOINT_NAMES}
        dq = {n: float(d.qvel[idx.dof[n]]) for n in FULL_JOINT_NAMES}
        motors = {
            s: motor_positions_from_angles(s, np.array([q[n] for n in motor_joint_names(s)])) for s in Side
        }
        for m in motors.values():
            m.setflags(write=False)
        return Observation(
            t_s=float(d.time),
            q=q,
            dq=dq,
            hand_motors=motors,
            tactile=self._tactile.read(self.model, d),
            base=self._base_state(),
        )

    def _base_state(self) -> BaseState:
        """Pelvis pose from the simulation, velocity from the whole-body controller."""
        T = pelvis_pose(self.data, self._index)
        return BaseState(
            T_world_pelvis=T, velocity=self._wbc.state().velocity, height_m=float(T.translation[2])
        )

    def capture(self) -> CameraFrame:
        """Render the head camera (RGB + depth in mm) at the current state."""
        self._require()
        if self._camera is None:
            o = self.options
            self._camera = HeadCameraRenderer(
                self.model, HEAD_CAMERA, o.intrinsics, shadows=o.shadows, depth_range_m=o.depth_range_m
            )
        rgb, depth = self._camera.render(self.data)
        for a in (rgb, depth):
            a.setflags(write=False)
        return CameraFrame(
            t_s=float(self.data.time),
            color_rgb=rgb,
            depth_mm=depth,
            intrinsics=replace(self.options.intrinsics),
            T_robot_camera=self.T_robot_camera(),
        )

    def T_robot_camera(self) -> SE3:
        """The colour optical frame in the robot (pelvis) frame, from the simulated torso pose."""
        cam = self._index.camera
        R = self.data.cam_xmat[cam].reshape(3, 3) @ SO3.from_rpy(np.pi, 0.0, 0.0).as_matrix()
        T_world_camera = SE3.from_rotation_translation(SO3.from_matrix(R), self.data.cam_xpos[cam])
        return pelvis_pose(self.data, self._index).inverse() @ T_world_camera

    # -- ground truth ----------------------------------------------------------------------------
    def object_poses(self) -> dict[str, SE3]:
        """``T_robot_object`` of every task object and the fixture, robot = the current pelvis."""
        self._require()
        T_pelvis_world = pelvis_pose(self.data, self._index).inverse()
        out = {}
        for name, body in self._index.objects.items():
            R = SO3.from_quat_wxyz(self.data.xquat[body])
            out[name] = T_pelvis_world @ SE3.from_rotation_translation(R, self.data.xpos[body])
        return out

    def contact_forces(self, name: str) -> dict[str, float]:
        """Body name -> normal force [N] on the task object or fixture ``name`` now (``contacts.contact_forces``).

        Raises:
            UnknownNameError: ``name`` is not a task object or the fixture (the message lists them).
        """
        self._require()
        if name not in self._index.objects:
            raise UnknownNameError("object", name, self._index.objects)
        return contact_forces(self.model, self.data, self._index.objects[name])

    @property
    def time_s(self) -> float:
        """Simulation time [s]."""
        self._require()
        return float(self.data.time)


class _HandSlew:
    """One hand's Revo2 joint targets [rad], moved toward their commands at the joints' velocity limits."""

    def __init__(self, side: Side, dt: float, actuator: dict[str, int]) -> None:
        """``dt``: the physics step [s] each :meth:`step` covers; ``actuator``: name -> actuator id."""
        names = motor_joint_names(side)
        ranges = joint_ranges()
        self._limit = np.array([ranges[n].velocity for n in names]) * dt
        self._ids = np.array([actuator[n] for n in names])
        self._reached: np.ndarray | None = None  # the command the targets have reached

    def step(self, ctrl: np.ndarray, command: np.ndarray) -> None:
        """Move this hand's entries of ``ctrl`` toward ``command`` (6,) [rad] by one physics step at the limits."""
        if command is self._reached:
            return
        current = ctrl[self._ids]
        ctrl[self._ids] = target = current + np.clip(command - current, -self._limit, self._limit)
        if np.array_equal(target, command):
            self._reached = command
