"""The table every task stands at, in front of the robot.

The top is 0.74 m above the floor (0.053 m below the pelvis), 0.6 m deep and 1.0 m wide, its near edge
0.15 m in front of the pelvis, so objects sit around x = 0.4 m, y = 0 (the arms' low-IK-error region) and
inside the head camera's view.
"""

from __future__ import annotations

from praxis_cli.geometry import SE3
from praxis_cli.tasks.base import ObjectDef
from praxis_cli.tasks.shapes import box, facing_up, marker

TABLE_TOP_Z = -0.053
"""Height of the table top in the robot frame [m] (0.74 m above the floor)."""

TABLE_CENTRE_X = 0.45
TABLE_SIZE = (0.6, 1.0)
TABLE_THICKNESS = 0.03

T_ROBOT_TABLE = SE3.from_translation((TABLE_CENTRE_X, 0.0, TABLE_TOP_Z))
"""The table frame: centre of the top surface, axes of the robot frame."""

_LAMINATE = (0.80, 0.80, 0.78, 1.0)
_LEG = (0.3, 0.3, 0.3, 1.0)


def table(marker_ids: tuple[int, int] = (0, 1)) -> ObjectDef:
    """The table as a fixed object, with two 5 cm markers on its top, far left and far right."""
    hx, hy = TABLE_SIZE[0] / 2.0, TABLE_SIZE[1] / 2.0
    leg_h = 0.74 - TABLE_THICKNESS
    geoms = [box((hx, hy, TABLE_THICKNESS / 2.0), (0.0, 0.0, -TABLE_THICKNESS / 2.0), _LAMINATE)]
    for sx in (-1, 1):
        for sy in (-1, 1):
            xyz = (sx * (hx - 0.04), sy * (hy - 0.04), -TABLE_THICKNESS - leg_h / 2.0)
            geoms.append(box((0.02, 0.02, leg_h / 2.0), xyz, _LEG))
    markers = tuple(
        marker(i, 0.05, facing_up((0.21, side * 0.25, 0.001)))
        for i, side in zip(marker_ids, (1, -1), strict=True)
    )
    return ObjectDef("table", "table", tuple(geoms), 20.0, 0.6, markers, fixed=True)


def on_table(x: float, y: float, yaw_rad: float = 0.0) -> SE3:
    """Pose ``T_robot_object`` of an object standing on the table at (x, y) [m] with yaw [rad]."""
    return SE3.from_rpy_xyz((0.0, 0.0, yaw_rad), (x, y, TABLE_TOP_Z))
