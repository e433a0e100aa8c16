"""Transit clearance of an empty hand from the task objects (runtime/clearance.py)."""

import numpy as np
import pytest

from praxis_cli.geometry import SE3
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.clearance import (
    HAND_POINT_RADIUS_M,
    PALM_CENTRE_EE,
    ObjectBounds,
    hand_clearance,
    object_bounds,
    palm_distance,
    segment_clearance,
    thumb_clearance,
    thumb_sweep_dip,
)
from praxis_cli.tasks import get_task


def test_bounds_hug_the_objects():
    b = object_bounds(get_task("pour_water"))
    assert b["cup"].radius_m == pytest.approx(0.034, abs=0.002) and b["cup"].z_max_m == pytest.approx(0.08)
    assert b["bottle"].z_max_m == pytest.approx(0.2, abs=0.005)
    assert set(object_bounds(get_task("pull_drawer"))) == {"cabinet", "block"}


@pytest.mark.parametrize("dz", [0.30, 0.20, 0.12])
def test_clearance_above_a_cup_is_the_height_gap(dz):
    """A palm-down hand (its lowest points 1 cm below the EE frame origin, on the palm face) dz above the rim."""
    cup = object_bounds(get_task("hand_over"))["cup"]
    T_cup = SE3.from_translation((0.4, -0.1, 0.0))
    T_ee = SE3.from_rpy_xyz((np.pi, 0.0, 0.0), (0.4 - 0.045, -0.1, cup.z_max_m + dz))
    d, name = hand_clearance(T_ee, {"cup": (T_cup, cup)})
    assert name == "cup" and d == pytest.approx(dz - 0.010 - HAND_POINT_RADIUS_M, abs=1e-9)


def test_a_hand_inside_the_cup_has_negative_clearance_and_segments_take_the_worst_sample():
    cup = object_bounds(get_task("hand_over"))["cup"]
    kin = ArmKinematics()
    q_out = np.array([0.0, -0.25, 0.0, -0.8, 0.0, -0.5, 0.0])
    T = kin.forward(q_out, "right")
    inside = {"cup": (SE3.from_translation(T.translation - (0.0, 0.0, 0.04)), cup)}
    assert hand_clearance(T, inside)[0] < 0.0
    far = {"cup": (SE3.from_translation(T.translation + (0.0, 0.0, 1.0)), cup)}
    assert segment_clearance(kin, "right", q_out, q_out, far)[0] > 0.5


def test_palm_distance_is_zero_on_the_cylinder_and_grows_outside():
    bounds = ObjectBounds(0.03, 0.0, 0.2, True)
    T_object = SE3.from_translation((0.4, 0.0, 0.0))
    palm_on_surface = SE3.from_translation((0.4 - 0.03 - PALM_CENTRE_EE[0], 0.0, 0.1))
    assert abs(palm_distance(palm_on_surface, T_object, bounds)) < 1e-9
    away = SE3.from_translation((0.0, 0.0, 0.15)) @ palm_on_surface
    assert abs(palm_distance(away, T_object, bounds) - 0.05) < 1e-9  # 5 cm above the top
    assert palm_distance(SE3.from_translation((0.4 - PALM_CENTRE_EE[0], 0.0, 0.1)), T_object, bounds) < 0


@pytest.mark.parametrize("side", ["left", "right"])
def test_turning_the_thumb_out_sweeps_it_into_an_object_in_its_way_but_not_into_one_behind_it(side):
    """A bar along the fingers' axis between the opposed thumb and where it turns to (ThumbAux 1000 -> 0, the
    thumb on +y of the left hand, -y of the right): the turn brings the thumb into it; mirrored behind the
    thumb, the turn only takes it away; turning by nothing never dips."""
    bar = ObjectBounds(0.02, 0.0, 0.1, True)
    sign = 1.0 if side == "left" else -1.0

    def objects(y: float) -> dict:  # the bar's axis (its z) along the EE's x
        return {"bar": (SE3.from_rpy_xyz((0.0, np.pi / 2, 0.0), (0.0, sign * y, 0.07)), bar)}

    in_way = thumb_sweep_dip(SE3.identity(), objects(0.07), side, 1000.0, 0.0)
    start = thumb_clearance(SE3.identity(), objects(0.07), side, 1000.0)
    assert start > 0.0 and in_way > start  # clear at the start, inside the bar on the way
    assert thumb_sweep_dip(SE3.identity(), objects(-0.07), side, 1000.0, 0.0) == 0.0
    assert thumb_sweep_dip(SE3.identity(), objects(0.07), side, 400.0, 400.0) == 0.0
