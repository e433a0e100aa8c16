"""Keyframe targets (runtime/grounding.py): the spins tried on round objects."""

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.runtime.attempt import AttemptState
from praxis_cli.runtime.clearance import ObjectBounds
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.grounding import SPIN_TRIES_DEG, KeyframeTargets


def _targets() -> KeyframeTargets:
    obstacles = {"cup": ObjectBounds(0.034, 0.0, 0.08, True), "box": ObjectBounds(0.05, 0.0, 0.1, False)}
    return KeyframeTargets(None, RunConfig(), None, obstacles)  # type: ignore[arg-type]


def test_an_empty_hand_tries_other_spins_of_a_round_object_after_the_chosen_one():
    attempt = AttemptState(spins={(Side.LEFT, "cup"): np.deg2rad(15.0)})
    spins = _targets()._spins((Side.LEFT, "cup"), attempt)
    assert spins[0] == np.deg2rad(15.0) and len(spins) == 1 + len(SPIN_TRIES_DEG)
    assert np.allclose(np.rad2deg(spins[1:]) - 15.0, SPIN_TRIES_DEG)
    assert _targets()._spins((Side.RIGHT, "cup"), attempt)[0] == 0.0


def test_no_other_spin_for_a_shaped_object_or_a_hand_holding_the_round_one():
    t = _targets()
    assert t._spins((Side.LEFT, "box"), AttemptState()) == [0.0]
    holding = AttemptState(in_hand={Side.LEFT: ("cup", SE3.identity())})
    assert t._spins((Side.LEFT, "cup"), holding) == [0.0]
