"""Addresses in the compiled model (joints, actuators, base, objects) and the floating-base state I/O."""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, SO3
from praxis_cli.robots import FULL_JOINT_NAMES
from praxis_cli.runtime.interface import BaseState
from praxis_cli.tasks import TaskDefinition

BASE_JOINT = "floating_base_joint"
PELVIS = "pelvis"


class SimIndex:
    """Name -> address tables of a compiled model.

    Attributes:
        qpos, dof: Joint name -> qpos / qvel address, for the 51 robot joints.
        actuator: Actuator name (= its joint) -> actuator id; ``actuator_names`` in id order.
        base_qpos, base_dof: Addresses of the floating base's 7 qpos and 6 qvel.
        objects: Task object (and fixture) name -> body id.
        camera: Head camera id.
    """

    def __init__(self, model, task: TaskDefinition) -> None:  # noqa: ANN001
        from praxis_cli.backends.sim.scene import HEAD_CAMERA

        self.qpos = {n: int(model.joint(n).qposadr[0]) for n in FULL_JOINT_NAMES}
        self.dof = {n: int(model.joint(n).dofadr[0]) for n in FULL_JOINT_NAMES}
        self.actuator_names = tuple(model.actuator(i).name for i in range(model.nu))
        self.actuator = {n: i for i, n in enumerate(self.actuator_names)}
        base = model.joint(BASE_JOINT)
        self.base_qpos, self.base_dof = int(base.qposadr[0]), int(base.dofadr[0])
        names = [o.name for o in (*task.objects, task.fixture)]
        self.objects = {n: int(model.body(n).id) for n in names}
        self.camera = int(model.camera(HEAD_CAMERA).id)


def pelvis_pose(data, index: SimIndex) -> SE3:  # noqa: ANN001
    """``T_world_pelvis`` from the floating base's qpos."""
    q = data.qpos[index.base_qpos : index.base_qpos + 7]
    return SE3.from_rotation_translation(SO3.from_quat_wxyz(q[3:]), q[:3])


def write_base(data, index: SimIndex, state: BaseState) -> None:  # noqa: ANN001
    """Set the floating base to ``state``: pose, world linear velocity and body angular velocity."""
    BaseWriter(index).write(data, state)


class BaseWriter:
    """Writes base states into the floating base, every physics step of a kinematic base.

    Keeps the qpos and rotation it derived from the last pose object, which a standing base repeats
    (``KinematicBaseController.state``): the same numbers as deriving them again, without the cost.
    """

    def __init__(self, index: SimIndex) -> None:
        self._a, self._d = index.base_qpos, index.base_dof
        self._T: SE3 | None = None
        self._qpos = np.zeros(7)
        self._R = np.eye(3)

    def write(self, data, state: BaseState) -> None:  # noqa: ANN001
        """Set the floating base to ``state``: pose, world linear velocity and body angular velocity."""
        if state.T_world_pelvis is not self._T:
            self._T = state.T_world_pelvis
            quat, pos = self._T.as_quat_wxyz_xyz()
            self._qpos = np.concatenate([pos, quat])
            self._R = self._T.rotation.as_matrix()
        a, d = self._a, self._d
        data.qpos[a : a + 7] = self._qpos
        vx, vy, wz = state.velocity
        data.qvel[d : d + 3] = self._R @ np.array([vx, vy, 0.0])
        data.qvel[d + 3 : d + 6] = (0.0, 0.0, wz)
