"""Settings of the MuJoCo simulator backend."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from praxis_cli.backends.wbc import KinematicBaseController, KinematicBaseOptions, WholeBodyController
from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import Side
from praxis_cli.recording import Intrinsics

D435I_COLOR_640x480 = Intrinsics(width=640, height=480, fx=605.0, fy=605.0, cx=320.0, cy=240.0)
"""D435i-like colour intrinsics at 640x480 (the tasks' camera, robot-facts.md §3)."""


def scaled_intrinsics(width: int, height: int, base: Intrinsics = D435I_COLOR_640x480) -> Intrinsics:
    """``base`` resized to ``width`` x ``height`` [px] (same field of view), e.g. 160x120 for tests."""
    sx, sy = width / base.width, height / base.height
    return Intrinsics(width, height, base.fx * sx, base.fy * sy, base.cx * sx, base.cy * sy)


@dataclass(frozen=True)
class SimOptions:
    """MuJoCo backend settings.

    Attributes:
        intrinsics: Head-camera intrinsics (the render size).
        seed: Seed of every random source (base-controller noise).
        base: Kinematic base controller response (its own ``seed`` is replaced by ``seed``).
        whole_body: Factory of the whole-body controller; None = :class:`KinematicBaseController`.
            The place a learned balance policy plugs in (docs/SIMULATOR.md).
        arm_gravity_compensation: Compensate the arms' and hands' weight under a dynamic whole-body
            controller (a feed-forward torque, as a real arm controller adds); off = pure PD. None (default)
            = on. Under the kinematic base the whole robot is weightless regardless (the base controller
            carries it): see :meth:`compensates_gravity` and docs/SIMULATOR.md "Gravity".
        shadows: Render shadows and reflections (about 3x slower on CPU renderers).
        depth_range_m: (min, max) valid depth [m]; outside it depth reads 0 (the D435i's min-Z and range).
        physics_timestep_s: MuJoCo time step [s]; a 50 Hz tick is ``round(0.02 / timestep)`` steps.
        friction_impratio: MuJoCo ``impratio``, the frictional-to-normal constraint impedance ratio of the
            elliptic cones. At MuJoCo's default of 1 friction is soft and a held object creeps in a still hand
            (docs/SIMULATOR.md, "Friction").
        initial_left_arm_q: Left arm posture at reset [rad] (the right one mirrored): forearms raised 45 deg,
            so that no hand starts inside an object on the table (at zero the fingertips reach 0.42 m forward,
            into Pour Water's bottle).
    """

    intrinsics: Intrinsics = D435I_COLOR_640x480
    seed: int = 0
    base: KinematicBaseOptions = field(default_factory=KinematicBaseOptions)
    whole_body: Callable[[], WholeBodyController] | None = None
    arm_gravity_compensation: bool | None = None
    shadows: bool = False
    depth_range_m: tuple[float, float] = (0.1, 6.0)
    physics_timestep_s: float = 0.002
    friction_impratio: float = 100.0
    initial_left_arm_q: tuple[float, ...] = (0.0, 0.25, 0.0, -0.8, 0.0, 0.0, 0.0)

    def initial_arm_q(self, side: Side) -> tuple[float, ...]:
        """The arm posture at reset [rad]: ``initial_left_arm_q``, mirrored (roll, yaw negated) for the right."""
        q = self.initial_left_arm_q
        return q if side is Side.LEFT else tuple(v * m for v, m in zip(q, (1, -1, -1, 1, -1, 1, -1), strict=True))

    def __post_init__(self) -> None:
        if not 0.0 < self.physics_timestep_s <= 0.01:
            raise InvalidInputError(f"physics_timestep_s is {self.physics_timestep_s}, expected in (0, 0.01]")
        lo, hi = self.depth_range_m
        if not 0.0 <= lo < hi:
            raise InvalidInputError(f"depth_range_m is {self.depth_range_m}, expected 0 <= min < max")
        if not self.friction_impratio >= 1.0:
            raise InvalidInputError(f"friction_impratio is {self.friction_impratio}, expected a ratio >= 1")

    def compensates_gravity(self, kinematic_base: bool) -> bool:
        """Whether the arms get body gravity compensation under a base that is ``kinematic_base``.

        Under the kinematic base the scene compensates the whole robot instead (``scene._robot_spec``).
        """
        if self.arm_gravity_compensation is None:
            return not kinematic_base
        return self.arm_gravity_compensation

    def make_whole_body(self) -> WholeBodyController:
        """A fresh whole-body controller (kinematic, seeded with ``seed``, unless ``whole_body`` is set)."""
        if self.whole_body is not None:
            return self.whole_body()
        from dataclasses import replace

        return KinematicBaseController(replace(self.base, seed=self.seed))
