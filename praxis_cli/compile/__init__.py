"""The compile pipeline: one egocentric RGB-D recording to a verified keyframe skill (``praxis compile``)."""

from praxis_cli.compile.keyframes import KeyframeOptions, ReconstructionError, reconstruction_error, select_keyframes
from praxis_cli.compile.options import CompileOptions
from praxis_cli.compile.pipeline import CompileResult, compile_demo, compile_perception, write_outputs
from praxis_cli.compile.repair import RepairOptions, verify_and_repair
from praxis_cli.compile.retarget import apply_mimic, h_max_deg, motor_commands

__all__ = [
    "CompileOptions",
    "CompileResult",
    "KeyframeOptions",
    "ReconstructionError",
    "RepairOptions",
    "apply_mimic",
    "compile_demo",
    "compile_perception",
    "h_max_deg",
    "motor_commands",
    "reconstruction_error",
    "select_keyframes",
    "verify_and_repair",
    "write_outputs",
]
