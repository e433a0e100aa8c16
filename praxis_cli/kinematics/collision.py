"""Whole-body self-collision checks on the primitive geometry (pinocchio + coal), with the committed filter.

Every collision primitive of the praxis description becomes a coal shape on its link; every pair of links
not in the collision filter is checked (both arms, both hands, torso, head, pelvis, legs). A report gives
the colliding link pairs and the minimum clearance (signed distance, negative when penetrating).
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from praxis_cli.kinematics.pin_model import full_model, to_pinocchio_q
from praxis_cli.robots.assembly import FULL_JOINT_NAMES, g1_revo2_model
from praxis_cli.robots.collision_filter import CollisionFilter, load_collision_filter
from praxis_cli.robots.model import Box, Capsule, Primitive, RobotModel, z_to_direction


@dataclass(frozen=True)
class CollisionReport:
    """Self-collision status of one configuration.

    Attributes:
        collision_free: No checked pair is in contact.
        min_clearance_m: Smallest signed distance over checked pairs [m] (negative: penetration).
        closest_pair: The link pair attaining ``min_clearance_m``.
        colliding_pairs: Link pairs in contact, sorted.
    """

    collision_free: bool
    min_clearance_m: float
    closest_pair: tuple[str, str]
    colliding_pairs: tuple[tuple[str, str], ...]


def _shape(p: Primitive) -> tuple[coal.CollisionGeometry, pin.SE3]:
    """A coal shape and its placement in the link frame."""
    if isinstance(p, Capsule):
        a, b = np.asarray(p.a, float), np.asarray(p.b, float)
        length = float(np.linalg.norm(b - a))
        return coal.Capsule(p.radius, length), pin.SE3(z_to_direction(b - a), (a + b) / 2)
    if isinstance(p, Box):
        return coal.Box(*p.size), pin.SE3(np.eye(3), np.asarray(p.center, float))
    return coal.Sphere(p.radius), pin.SE3(np.eye(3), np.asarray(p.center, float))


def build_geometry(model: pin.Model, robot: RobotModel) -> tuple[pin.GeometryModel, tuple[str, ...]]:
    """A geometry model with one object per primitive; returns it and each object's link name."""
    geom = pin.GeometryModel()
    owners = []
    for link in robot.links:
        frame_id = model.getFrameId(link.name, pin.FrameType.BODY)
        frame = model.frames[frame_id]
        for i, primitive in enumerate(link.collision):
            shape, placement = _shape(primitive)
            obj = pin.GeometryObject(
                f"{link.name}/{i}", frame.parentJoint, frame_id, frame.placement * placement, shape
            )
            geom.addGeometryObject(obj)
            owners.append(link.name)
    return geom, tuple(owners)


def link_pairs(owners: tuple[str, ...]) -> list[tuple[str, str]]:
    """All unordered pairs of distinct links that own geometry, sorted."""
    return sorted({(min(a, b), max(a, b)) for a, b in itertools.combinations(sorted(set(owners)), 2)})


@functools.lru_cache(maxsize=2)
def _checker_parts(
    collision_filter: CollisionFilter | None,
) -> tuple[pin.Model, pin.GeometryModel, tuple[str, ...]]:
    model = full_model()
    geom, owners = build_geometry(model, g1_revo2_model())
    filt = collision_filter or load_collision_filter()
    excluded = set(filt.pairs)
    for i, j in itertools.combinations(range(len(owners)), 2):
        a, b = owners[i], owners[j]
        if a != b and (min(a, b), max(a, b)) not in excluded:
            geom.addCollisionPair(pin.CollisionPair(i, j))
    return model, geom, owners


class SelfCollisionChecker:
    """Self-collision checks over the full praxis body.

    Args:
        collision_filter: Pairs to skip; the committed filter by default.
    """

    def __init__(self, collision_filter: CollisionFilter | None = None) -> None:
        self.model, self.geometry, self._owners = _checker_parts(collision_filter)
        self._data = self.model.createData()
        self._gdata = pin.GeometryData(self.geometry)

    @property
    def num_pairs(self) -> int:
        """Number of primitive pairs checked."""
        return len(self.geometry.collisionPairs)

    def _pair_links(self, k: int) -> tuple[str, str]:
        pair = self.geometry.collisionPairs[k]
        a, b = self._owners[pair.first], self._owners[pair.second]
        return (min(a, b), max(a, b))

    def in_collision(self, q_full: np.ndarray) -> bool:
        """Fast yes/no: is any checked pair in contact at ``q_full`` (51,) [rad] (FULL_JOINT_NAMES order)?"""
        q = to_pinocchio_q(self.model, q_full)
        return bool(pin.computeCollisions(self.model, self._data, self.geometry, self._gdata, q, True))

    def check(self, q_full: np.ndarray) -> CollisionReport:
        """Colliding pairs and minimum clearance at ``q_full`` (51,) [rad] (FULL_JOINT_NAMES order)."""
        q = to_pinocchio_q(self.model, q_full)
        pin.updateGeometryPlacements(self.model, self._data, self.geometry, self._gdata, q)
        pin.computeDistances(self.geometry, self._gdata)
        dist = np.array([r.min_distance for r in self._gdata.distanceResults])
        k = int(np.argmin(dist))
        colliding = sorted({self._pair_links(i) for i in map(int, np.flatnonzero(dist <= 0.0))})
        return CollisionReport(not colliding, float(dist[k]), self._pair_links(k), tuple(colliding))


def zero_configuration() -> np.ndarray:
    """A (51,) all-zero praxis configuration."""
    return np.zeros(len(FULL_JOINT_NAMES))
