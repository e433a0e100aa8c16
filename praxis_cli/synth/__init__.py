"""Synthetic demonstrations: a human hand model, headless MuJoCo rendering and realsense-like MCAPs.

Layers: :mod:`hand_skeleton` (numpy: 21 landmarks from 11 angles) -> :mod:`hand_mesh` (numpy: the
pieces' vertex clouds) -> :mod:`hand_bodies` (MuJoCo mocap bodies) -> :mod:`renderer` (scene, camera,
RGB + depth) -> :mod:`generator` (``synthesize``: script -> frames -> MCAP with ground truth). docs/SYNTH.md.
"""

from praxis_cli.synth.hand_skeleton import HandModel, pose_hand
from praxis_cli.synth.options import SynthOptions

__all__ = ["HandModel", "SynthOptions", "pose_hand", "synthesize"]


def synthesize(*args, **kwargs):  # noqa: ANN002, ANN003, ANN201 - thin lazy re-export
    """See :func:`praxis_cli.synth.generator.synthesize` (imported lazily: it pulls in MuJoCo)."""
    from praxis_cli.synth.generator import synthesize as run

    return run(*args, **kwargs)
