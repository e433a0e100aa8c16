"""Objects and poses shared by several tasks: the paper cup, rest poses of the hands."""

from __future__ import annotations

from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.base import GeomDef, MarkerDef, ObjectDef
from praxis_cli.tasks.fixtures import TABLE_TOP_Z
from praxis_cli.tasks.grasps import side_grasp, top_grasp
from praxis_cli.tasks.shapes import cylinder, facing_robot, marker, ring_wall, wrist

CUP_RADIUS_M = 0.032
CUP_HEIGHT_M = 0.08
_PAPER = (0.95, 0.95, 0.92, 1.0)


def cup_geoms(height_m: float = CUP_HEIGHT_M) -> tuple[GeomDef, ...]:
    """A paper cup ``height_m`` [m] tall (~8 cm), ~7 cm across: a 2 mm floor and a 16-segment wall (open top)."""
    floor = cylinder(CUP_RADIUS_M, 0.001, (0.0, 0.0, 0.001), _PAPER)
    return (floor, *ring_wall(CUP_RADIUS_M, 0.002, 0.0, height_m, _PAPER))


def cup_marker(marker_id: int) -> MarkerDef:
    """A 2.5 cm marker on the cup's side toward the robot, tilted 10 degrees up."""
    return marker(marker_id, 0.025, facing_robot((-CUP_RADIUS_M - 0.004, 0.0, 0.042), tilt_deg=10.0))


def paper_cup(marker_id: int, name: str = "cup") -> ObjectDef:
    """The paper cup (10 g) with side grasps for both hands and a top (rim) grasp."""
    grasps = {
        "side_left": side_grasp(Side.LEFT, CUP_RADIUS_M, 0.035),
        "side_right": side_grasp(Side.RIGHT, CUP_RADIUS_M, 0.035),
        "top": top_grasp(CUP_HEIGHT_M, pitch_deg=20.0, drop_m=0.015),
    }
    return ObjectDef(name, "paper cup", cup_geoms(), 0.010, 0.7, (cup_marker(marker_id),), grasps=grasps,
                     round_about_z=True)


def rest_pose(side: Side) -> SE3:
    """Where an idle hand waits: palm down, 9 cm above the table's near edge, in front of its shoulder.

    The fingers turn slightly outward (turned inward, a robot hand 8 cm wide waiting there touched Pour Water's
    bottle).
    """
    s = 1.0 if side is Side.LEFT else -1.0
    return wrist((0.24, s * 0.26, TABLE_TOP_Z + 0.09), (1.0, 0.15 * s, -0.2), (0.0, 0.0, -1.0))
