"""Where an empty hand's thumb rotation may turn beside the objects (runtime/thumb.py)."""

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.runtime.clearance import ObjectBounds
from praxis_cli.runtime.thumb import beside, thumb_blocked


def _bar(y: float, z: float = 0.07) -> dict:
    """A bar of radius 2 cm along the left hand's fingers (the EE's x), at (y, z) in the EE frame [m]."""
    return {"bar": (SE3.from_rpy_xyz((0.0, np.pi / 2, 0.0), (0.0, y, z)), ObjectBounds(0.02, 0.0, 0.1, True))}


def test_turning_out_into_an_object_beside_the_hand_is_blocked():
    objects = _bar(0.07)  # between the opposed thumb and where ThumbAux 0 puts it
    assert beside(SE3.identity(), objects, "left", 1000.0)
    assert thumb_blocked(SE3.identity(), objects, "left", 1000.0, 0.0)
    assert not thumb_blocked(SE3.identity(), objects, "left", 0.0, 1000.0)  # into opposition: never here


@pytest.mark.parametrize("y, z", [(-0.05, 0.07), (0.07, 0.6)])
def test_turning_out_is_free_away_from_the_object_or_with_none_beside(y, z):
    """Behind the thumb the turn only takes it away; 60 cm out of the palm the bar is not beside the hand."""
    assert not thumb_blocked(SE3.identity(), _bar(y, z), "left", 1000.0, 0.0)
    assert bool(beside(SE3.identity(), _bar(y, z), "left", 1000.0)) == (z < 0.5)
