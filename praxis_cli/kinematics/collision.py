"""Whole-body self-collision checks on the primitive geometry (pinocchio + coal), with the committed filter.

Every collision primitive of the praxis description becomes a coal shape on its link; every pair of links
not in the collision filter is checked (both arms, both hands, torso, head, pelvis, legs). A report gives
the colliding link pairs and the minimum clearance (signed distance, negative when penetrating).
"""

from __future__ import annotations

import functools
import itertools
import warnings
from collections import OrderedDict
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from praxis_cli.kinematics.pin_model import full_model, full_q_indices
from praxis_cli.robots.assembly import FULL_JOINT_NAMES, g1_revo2_model, hand_joint_names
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


@functools.lru_cache(maxsize=2)
def ee_fixed_links(side: str) -> frozenset[str]:
    """Links whose pose the ``{side}_ee`` pose alone fixes: the wrist yaw link, the hand base and the fingers."""
    fingers = {j.replace("_joint", "_link") for j in hand_joint_names(side)}
    return frozenset({f"{side}_wrist_yaw_link", f"{side}_hand_base_link"} | fingers)


def without_hand_contacts(collision_filter: CollisionFilter | None = None) -> CollisionFilter:
    """``collision_filter`` (the committed one by default) that also skips every left-hand/right-hand pair.

    For checking a demonstration: where both hands work at one object (a hand-over, a bimanual hold) the
    demonstrated EE poses fix both hands, and the person's hands touch there; the larger Revo2 hands overlap
    by up to 18 mm at the Hand Over sample's meeting point. No arm configuration changes that, and the
    runtime maps those grasps onto the robot hand and checks its own targets.
    """
    base = collision_filter or load_collision_filter()
    extra = {(min(a, b), max(a, b)) for a in ee_fixed_links("left") for b in ee_fixed_links("right")}
    rows = dict(zip(base.pairs, base.reasons, strict=True))
    rows.update({p: "hands" for p in extra if p not in rows})
    pairs = tuple(sorted(rows))
    return CollisionFilter(pairs, tuple(rows[p] for p in pairs), base.samples, base.seed)


def _history_free(gdata: pin.GeometryData) -> None:
    """Every collision request starts GJK from the default guess, never the previous query's.

    pinocchio turns coal's (deprecated) ``enable_cached_gjk_guess`` on; with it each query starts from the
    last one's simplex, so a result depends on the order of the queries (a distance in its last bits).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        for request in gdata.collisionRequests:
            request.enable_cached_gjk_guess = False
            request.gjk_initial_guess = coal.GJKInitialGuess.DefaultGuess


class SelfCollisionChecker:
    """Self-collision checks over the full praxis body.

    :meth:`in_collision` is memoised per configuration (the last ``cache_size`` distinct ``q_full``, compared
    byte for byte): verification samples the same paths again in each repair round. Its GJK starts from the
    default guess, not the previous query's, so a yes/no depends on ``q_full`` alone and the memo is exact.
    :meth:`check` is not memoised: its distances keep pinocchio's cached GJK guess, which makes the last bits
    of a clearance depend on the previous distance query (up to 1.4e-17 m), and the skills record them.

    Args:
        collision_filter: Pairs to skip; the committed filter by default.
        cache_size: Configurations remembered (0: none).
    """

    def __init__(self, collision_filter: CollisionFilter | None = None, cache_size: int = 4096) -> None:
        self.model, self.geometry, self._owners = _checker_parts(collision_filter)
        self._data = self.model.createData()
        self._gdata = pin.GeometryData(self.geometry)
        _history_free(self._gdata)
        idx = full_q_indices(self.model)
        self._present, self._q_index = np.flatnonzero(idx >= 0), idx[idx >= 0]
        self._neutral = pin.neutral(self.model)
        self._hits: OrderedDict[bytes, bool] = OrderedDict()
        self._cache_size = cache_size

    @property
    def num_pairs(self) -> int:
        """Number of primitive pairs checked."""
        return len(self.geometry.collisionPairs)

    def _pair_links(self, k: int) -> tuple[str, str]:
        pair = self.geometry.collisionPairs[k]
        a, b = self._owners[pair.first], self._owners[pair.second]
        return (min(a, b), max(a, b))

    def _pin_q(self, q_full: np.ndarray) -> np.ndarray:
        """Pinocchio's (nq,) configuration of a praxis ``q_full`` (51,) (``pin_model.to_pinocchio_q``)."""
        q = self._neutral.copy()
        q[self._q_index] = q_full[self._present]
        return q

    def in_collision(self, q_full: np.ndarray) -> bool:
        """Fast yes/no: is any checked pair in contact at ``q_full`` (51,) [rad] (FULL_JOINT_NAMES order)?"""
        q_full = np.ascontiguousarray(q_full, dtype=np.float64)
        key = q_full.tobytes()
        if key in self._hits:
            self._hits.move_to_end(key)
            return self._hits[key]
        hit = bool(pin.computeCollisions(self.model, self._data, self.geometry, self._gdata, self._pin_q(q_full), True))
        if self._cache_size > 0:
            self._hits[key] = hit
            if len(self._hits) > self._cache_size:
                self._hits.popitem(last=False)
        return hit

    def check(self, q_full: np.ndarray) -> CollisionReport:
        """Colliding pairs and minimum clearance at ``q_full`` (51,) [rad] (FULL_JOINT_NAMES order)."""
        q = self._pin_q(np.asarray(q_full, dtype=np.float64))
        pin.updateGeometryPlacements(self.model, self._data, self.geometry, self._gdata, q)
        k = int(pin.computeDistances(self.geometry, self._gdata))  # the first pair of least distance
        results = self._gdata.distanceResults
        best = float(results[k].min_distance)
        if best > 0.0:  # nothing in contact: no need to read every pair's distance
            return CollisionReport(True, best, self._pair_links(k), ())
        dist = np.array([r.min_distance for r in results])
        colliding = sorted({self._pair_links(i) for i in map(int, np.flatnonzero(dist <= 0.0))})
        return CollisionReport(not colliding, best, self._pair_links(k), tuple(colliding))


def zero_configuration() -> np.ndarray:
    """A (51,) all-zero praxis configuration."""
    return np.zeros(len(FULL_JOINT_NAMES))
