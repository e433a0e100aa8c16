"""praxis: one egocentric RGB-D demonstration to a verified keyframe skill for a Unitree G1 with Revo2 hands."""

from praxis_cli.errors import PraxisError
from praxis_cli.headless import prefer_egl

prefer_egl()

__version__ = "0.1.0"

__all__ = ["PraxisError", "__version__"]
