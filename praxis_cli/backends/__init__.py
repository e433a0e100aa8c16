"""Backends the runtime drives: the MuJoCo simulator, a pure-numpy fake, later the robot.

``create_backend`` builds one by name from the explicit registry ``BACKEND_NAMES``; the simulator's
``mujoco`` import happens only when it connects.
"""

from __future__ import annotations

from praxis_cli.backends.fake import FakeBackend, FakeOptions, closing_contact
from praxis_cli.backends.limits import clip_command
from praxis_cli.backends.sim import MujocoSimBackend, SimOptions, scaled_intrinsics
from praxis_cli.backends.wbc import KinematicBaseController, KinematicBaseOptions, WholeBodyController
from praxis_cli.errors import UnknownNameError
from praxis_cli.runtime.interface import Backend, BackendOptions
from praxis_cli.tasks import Layout, TaskDefinition

BACKEND_NAMES = ("sim", "fake")
"""Backends ``create_backend`` knows (the robot backend joins later)."""


def create_backend(
    name: str, task: TaskDefinition, layout: Layout | None = None, *, seed: int = 0
) -> Backend:
    """A new, unconnected backend.

    Args:
        name: ``sim`` (MuJoCo physics) or ``fake`` (no physics; objects stay at the layout).
        task: The task to run.
        layout: Initial object poses; the task's default layout when None.
        seed: Seed of the backend's random sources.

    Raises:
        UnknownNameError: ``name`` is not in ``BACKEND_NAMES``.
    """
    layout = layout or task.default_layout()
    if name == "sim":
        return MujocoSimBackend(task, layout, SimOptions(seed=seed))
    if name == "fake":
        # The table is perceived like the objects (the simulator's ground truth has it too); it never moves.
        return FakeBackend(FakeOptions(object_poses={task.fixture.name: task.T_robot_fixture, **layout.poses}))
    raise UnknownNameError("backend", name, BACKEND_NAMES)


def make_backend(name: str, task: TaskDefinition, layout: Layout | None, options: BackendOptions) -> Backend:
    """``create_backend`` with the CLI's ``BackendOptions`` (seed, start pose, camera size).

    Raises:
        UnknownNameError: ``name`` is not in ``BACKEND_NAMES``.
    """
    layout = layout or task.default_layout()
    if name == "sim":
        intrinsics = scaled_intrinsics(*options.camera_size)
        backend: Backend = MujocoSimBackend(
            task, layout, SimOptions(seed=options.seed, intrinsics=intrinsics)
        )
    else:
        backend = create_backend(name, task, layout, seed=options.seed)
    backend.start = options.start
    return backend


__all__ = [
    "BACKEND_NAMES",
    "FakeBackend",
    "FakeOptions",
    "KinematicBaseController",
    "KinematicBaseOptions",
    "MujocoSimBackend",
    "SimOptions",
    "WholeBodyController",
    "clip_command",
    "closing_contact",
    "create_backend",
    "make_backend",
    "scaled_intrinsics",
]
