"""How near the table the robot may stand: the front of its body at the height of each part of the fixture.

Calibration puts the object with the largest |x| at x_ref (0.4 m) and lowers the pelvis until the keyframes
reach. A far object (Hand Over's tray, up to 5 cm beyond its default) then brings the table's near edge to
7-12 cm in front of the pelvis, and a 14 cm drop raises the top to where the torso capsule is 9 cm deep: the
torso struck the edge as the arms began to move, pitched the waist 0.4 rad and swept the left arm across the
tray (8 of 33 Hand Over layouts, session 5). So the forward reference is moved back, for each candidate drop,
until every collision geom of the fixture keeps ``STANDOFF_MARGIN_M`` from the pelvis and torso.

Positions are in the robot (pelvis) frame; the fixture's geoms are bounded by their extreme points.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.robots.assembly import g1_revo2_model
from praxis_cli.robots.frames import link_transform
from praxis_cli.robots.model import Box, Capsule, Sphere
from praxis_cli.runtime.clearance import geom_extremes
from praxis_cli.tasks import ObjectDef

BODY_LINKS = ("pelvis", "torso_link")
"""Links whose collision primitives bound the body's front (waist at zero) [names]."""
STANDOFF_MARGIN_M = 0.03
"""Least gap kept between the body and the fixture [m]: the base drifted 2.4 cm on after calibration's stop
(Hand Over layout 7)."""
_CAPSULE_SAMPLES = 9


@dataclass(frozen=True)
class FixtureSlab:
    """One collision geom of the fixture seen from the robot: its nearest x and its height span [m]."""

    x_near_m: float
    z_low_m: float
    z_high_m: float


def fixture_slabs(fixture: ObjectDef, T_robot_fixture: SE3) -> tuple[FixtureSlab, ...]:
    """The fixture's collision geoms as :class:`FixtureSlab` in the robot frame at ``T_robot_fixture``."""
    out = []
    for g in fixture.geoms:
        if g.collide:
            pts = T_robot_fixture @ geom_extremes(g)
            out.append(FixtureSlab(float(pts[:, 0].min()), float(pts[:, 2].min()), float(pts[:, 2].max())))
    return tuple(out)


@functools.cache
def _body_parts() -> tuple[np.ndarray, np.ndarray]:
    """The ``BODY_LINKS`` primitives in the robot frame, neutral posture [m].

    Returns:
        (N, 4) spheres (x, y, z, r) covering the capsules and spheres, and (M, 3) boxes bounded as
        (front x, lowest z, highest z).
    """
    model = g1_revo2_model()
    spheres, boxes = [], []
    for link in model.links:
        if link.name not in BODY_LINKS:
            continue
        T = link_transform(model, link.name, {})
        R, t = T[:3, :3], T[:3, 3]
        for p in link.collision:
            if isinstance(p, Box):
                corners = np.asarray(p.center) + np.asarray(p.size) / 2.0 * _CORNERS
                pts = corners @ R.T + t
                boxes.append((pts[:, 0].max(), pts[:, 2].min(), pts[:, 2].max()))
            else:
                spheres += [(*(R @ c + t), r) for c, r in _covering(p)]
    out = (np.array(spheres, dtype=float).reshape(-1, 4), np.array(boxes, dtype=float).reshape(-1, 3))
    for a in out:
        a.setflags(write=False)
    return out


_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)


def _covering(p: Capsule | Sphere) -> list[tuple[np.ndarray, float]]:
    """(centre, radius) spheres along a capsule's segment (or the sphere itself)."""
    if isinstance(p, Sphere):
        return [(np.asarray(p.center, float), p.radius)]
    a, b = np.asarray(p.a, float), np.asarray(p.b, float)
    return [(a + s * (b - a), p.radius) for s in np.linspace(0.0, 1.0, _CAPSULE_SAMPLES)]


def body_front_m(z_low_m: float, z_high_m: float) -> float:
    """Largest x [m] of the pelvis and torso between heights ``z_low_m`` and ``z_high_m`` (-inf: none there)."""
    spheres, boxes = _body_parts()
    front = -np.inf
    for x, _, z, r in spheres:
        dz = max(z_low_m - z, z - z_high_m, 0.0)
        if dz <= r:
            front = max(front, x + float(np.sqrt(r * r - dz * dz)))
    for x, lo, hi in boxes:
        if lo <= z_high_m and z_low_m <= hi:
            front = max(front, float(x))
    return front


def forward_reference(x_ref_m: float, feature_x_m: float, slabs: Sequence[FixtureSlab], rise_m: float,
                      margin_m: float = STANDOFF_MARGIN_M) -> float:
    """The forward reference [m] at least ``x_ref_m`` that keeps the body ``margin_m`` behind every slab.

    Args:
        x_ref_m: Calibration's forward reference for the feature [m].
        feature_x_m: The feature's x now [m]; ``slabs`` are where the fixture is now.
        slabs: The fixture's geoms (:func:`fixture_slabs`).
        rise_m: How far the fixture will rise relative to the pelvis by the end of calibration [m].
        margin_m: Gap to keep [m].
    """
    need = x_ref_m
    for s in slabs:
        front = body_front_m(s.z_low_m + rise_m, s.z_high_m + rise_m)
        if np.isfinite(front):
            need = max(need, feature_x_m - s.x_near_m + front + margin_m)
    return float(need)


__all__ = ["BODY_LINKS", "STANDOFF_MARGIN_M", "FixtureSlab", "body_front_m", "fixture_slabs", "forward_reference"]
