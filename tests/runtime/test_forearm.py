"""The carrying arm's forearm against the objects: exact geom distances, link poses, spheres, the lift."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKResult
from praxis_cli.robots.assembly import g1_revo2_model
from praxis_cli.robots.model import Capsule
from praxis_cli.runtime.branches import BranchResult
from praxis_cli.runtime.clearance import FOREARM_LINKS, forearm_clearance, forearm_spheres, object_bounds
from praxis_cli.runtime.forearm import FOREARM_CLEARANCE_M, FOREARM_LIFTS_M, forearm_lift
from praxis_cli.tasks import get_task
from praxis_cli.tasks.base import GeomDef
from praxis_cli.tasks.bounds import ObjectBounds, geom_distance, outside_distance, shape_distance

_KIN = ArmKinematics()
_Q = np.array([0.3, 0.3, 0.0, 0.6, 0.0, -0.3, 0.0])


@pytest.mark.parametrize("shape,size", [("box", (0.03, 0.02, 0.01)), ("cylinder", (0.02, 0.05)),
                                        ("sphere", (0.04,)), ("capsule", (0.01, 0.03))])
def test_geom_distance_is_the_gap_outside_and_negative_inside(shape, size):
    """Along the geom's x from its (turned, moved) centre: distance = offset - extent (2 mm inside: -2 mm)."""
    T = SE3.from_rpy_xyz((0.3, -0.2, 0.9), (0.1, -0.2, 0.3))
    g = GeomDef(shape, size, T)
    extent = size[0]
    for offset in (extent - 0.002, extent + 0.01, extent + 0.05):
        point = T @ np.array([[offset, 0.0, 0.0]])
        assert geom_distance(point, g)[0] == pytest.approx(offset - extent, abs=1e-9)


def test_an_open_tray_is_free_inside_its_walls_where_its_cylinder_is_not():
    tray = object_bounds(get_task("hand_over"))["tray"]
    inside = np.array([[0.0, 0.0, 0.02]])  # over the floor, below the rim
    assert outside_distance(inside, tray)[0] < 0.0 < shape_distance(inside, tray)[0]
    wall = np.array([[-0.128, 0.0, 0.02]])  # in the near wall
    assert shape_distance(wall, tray)[0] < 0.0
    assert shape_distance(inside, ObjectBounds(tray.radius_m, tray.z_min_m, tray.z_max_m))[0] < 0.0


def test_object_bounds_carry_the_geoms_of_articulated_parts_where_the_part_puts_them():
    cabinet = object_bounds(get_task("pull_drawer"))["cabinet"]
    task = get_task("pull_drawer")
    obj = next(o for o in task.objects if o.name == "cabinet")
    assert len(cabinet.geoms) == sum(g.collide for g in obj.geoms) + sum(g.collide for p in obj.parts for g in p.geoms)
    part = obj.parts[0]
    g = next(g for g in part.geoms if g.collide)
    centre = (part.T_object_part @ g.T_object_geom).translation
    assert shape_distance(centre[None], cabinet)[0] < 0.0


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=7, max_size=7))
def test_the_wrist_yaw_link_moves_rigidly_with_the_ee(q):
    """The hand is fixed to the last link: T_ee^-1 T_link is the same at any arm posture."""
    q = np.asarray(q)
    rel = _KIN.forward(q, "left").inverse() @ _KIN.link_poses(q, "left", ["left_wrist_yaw_link"])[0]
    ref = _KIN.forward(_Q, "left").inverse() @ _KIN.link_poses(_Q, "left", ["left_wrist_yaw_link"])[0]
    assert np.allclose(rel.as_matrix(), ref.as_matrix(), atol=1e-9)


def test_forearm_spheres_cover_every_collision_capsule_of_the_links():
    """Every point on a capsule's surface lies within 3 % of its radius of the spheres' union."""
    links = {link.name: link for link in g1_revo2_model().links}
    for name, centres, radii in forearm_spheres("right"):
        assert name.removeprefix("right_") in FOREARM_LINKS
        for p in links[name].collision:
            if not isinstance(p, Capsule):
                continue
            a, b = np.asarray(p.a), np.asarray(p.b)
            u = np.cross(b - a, (0.0, 0.0, 1.0))
            for s in np.linspace(0.0, 1.0, 41):
                point = a + s * (b - a) + p.radius * u / np.linalg.norm(u)
                assert np.min(np.linalg.norm(centres - point, axis=1) - radii) <= 0.03 * p.radius


def _box_at(point: np.ndarray, half: float = 0.02) -> dict:
    g = GeomDef("box", (half, half, half), SE3.identity())
    return {"block": (SE3.from_translation(point), ObjectBounds(half * 1.5, -half, half, geoms=(g,)))}


def test_forearm_clearance_is_negative_with_a_block_at_the_wrist_and_the_gap_far_from_it():
    wrist = _KIN.link_poses(_Q, "left", ["left_wrist_pitch_link"])[0].translation
    d, name = forearm_clearance(_KIN, "left", _Q, _box_at(wrist))
    assert name == "block" and d < -0.02
    far, _ = forearm_clearance(_KIN, "left", _Q, _box_at(wrist + (0.0, 0.0, 0.5)))
    assert 0.3 < far < 0.5
    assert forearm_clearance(_KIN, "left", _Q, {}) == (np.inf, "")


def _solver(reachable_up_to_m: float, T0: SE3):
    """IK that converges to the posture whose EE is the target (by the real arm) up to a height above T0."""
    def solve(T: SE3) -> BranchResult:
        lift = float(T.translation[2] - T0.translation[2])
        ok = lift <= reachable_up_to_m + 1e-9
        result = _KIN.solve_ik(T, "left", _Q) if ok else None
        if result is None or not result.success:
            return BranchResult(IKResult(False, _Q, 0.1, 0.0, 100, 3), False, False)
        return BranchResult(result, False, True)
    return solve


def test_a_target_whose_wrist_cuts_into_a_block_is_raised_by_the_least_lift_that_clears_it():
    T0 = _KIN.forward(_Q, "left")
    wrist = _KIN.link_poses(_Q, "left", ["left_wrist_pitch_link"])[0].translation
    objects = _box_at(wrist - (0.0, 0.0, 0.045))  # its top 2.5 cm below the wrist's axis, the link 3 cm thick
    lift = forearm_lift(_KIN, Side.LEFT, T0, _Q, objects, _solver(0.1, T0))
    assert lift is not None and lift.obstacle == "block" and lift.before_m < 0.0 <= FOREARM_CLEARANCE_M <= lift.after_m
    solve = _solver(0.1, T0)
    for smaller in FOREARM_LIFTS_M[: FOREARM_LIFTS_M.index(lift.lift_m)]:
        q = solve(SE3.from_translation((0.0, 0.0, smaller)) @ T0).ik.q
        assert forearm_clearance(_KIN, "left", np.asarray(q), objects)[0] < FOREARM_CLEARANCE_M
    assert lift.T_robot_ee.translation[2] == pytest.approx(T0.translation[2] + lift.lift_m)


def test_no_lift_where_the_forearm_is_clear_or_no_lift_converges():
    T0 = _KIN.forward(_Q, "left")
    wrist = _KIN.link_poses(_Q, "left", ["left_wrist_pitch_link"])[0].translation
    assert forearm_lift(_KIN, Side.LEFT, T0, _Q, _box_at(wrist + (0.0, 0.0, 0.3)), _solver(0.1, T0)) is None
    into = _box_at(wrist - (0.0, 0.0, 0.045))
    assert forearm_lift(_KIN, Side.LEFT, T0, _Q, into, _solver(0.0, T0)) is None
