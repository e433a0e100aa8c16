"""The MuJoCo simulator backend (``mujoco`` is imported only when a simulation is built)."""

from praxis_cli.backends.sim.backend import MujocoSimBackend
from praxis_cli.backends.sim.options import D435I_COLOR_640x480, SimOptions, scaled_intrinsics

__all__ = ["D435I_COLOR_640x480", "MujocoSimBackend", "SimOptions", "scaled_intrinsics"]
