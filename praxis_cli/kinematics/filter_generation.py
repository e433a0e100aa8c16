"""Generate the self-collision filter, MoveIt setup-assistant style (scripts/generate_collision_filter.py).

Excluded link pairs:
- ``adjacent``: joined by a joint, possibly through links without geometry (e.g. pelvis-torso through the
  waist links);
- ``same_hand``: two links of one Revo2 hand (its linkage keeps its own phalanges apart; our primitives
  are too coarse to judge finger-finger contact);
- ``always``: in contact in every one of ``samples`` uniformly random configurations (seeded).
"""

from __future__ import annotations

import itertools

import numpy as np
import pinocchio as pin

from praxis_cli.kinematics.collision import build_geometry, link_pairs
from praxis_cli.kinematics.pin_model import full_model, to_pinocchio_q
from praxis_cli.robots.assembly import FULL_JOINT_NAMES, g1_revo2_model
from praxis_cli.robots.collision_filter import CollisionFilter
from praxis_cli.robots.model import RobotModel
from praxis_cli.robots.revo2 import FINGERS

DEFAULT_SAMPLES = 2000
DEFAULT_SEED = 0


def adjacent_pairs(robot: RobotModel) -> set[tuple[str, str]]:
    """Link pairs joined by a joint, skipping over intermediate links that have no geometry."""
    has_geometry = {link.name for link in robot.links if link.collision}
    parent = {j.child: j.parent for j in robot.joints}
    pairs = set()
    for link in has_geometry:
        up = parent.get(link)
        while up is not None and up not in has_geometry:
            up = parent.get(up)
        if up is not None:
            pairs.add((min(link, up), max(link, up)))
    return pairs


def _hand_of(link: str) -> str | None:
    side, _, rest = link.partition("_")
    if rest.startswith("hand_base") or rest.split("_")[0] in FINGERS:
        return side
    return None


def same_hand_pairs(robot: RobotModel) -> set[tuple[str, str]]:
    """Pairs of links belonging to the same Revo2 hand."""
    links = sorted(link.name for link in robot.links if link.collision)
    return {(a, b) for a, b in itertools.combinations(links, 2) if _hand_of(a) and _hand_of(a) == _hand_of(b)}


def random_configurations(robot: RobotModel, samples: int, seed: int) -> np.ndarray:
    """(samples, 51) uniform configurations within limits, mimic joints following their sources."""
    joints = [robot.joint(n) for n in FULL_JOINT_NAMES]
    lo = np.array([j.limits.lower for j in joints])
    hi = np.array([j.limits.upper for j in joints])
    q = np.random.default_rng(seed).uniform(lo, hi, size=(samples, len(joints)))
    index = {n: i for i, n in enumerate(FULL_JOINT_NAMES)}
    for i, j in enumerate(joints):
        if j.mimic is not None:
            q[:, i] = j.mimic.multiplier * q[:, index[j.mimic.joint]] + j.mimic.offset
    return q


def always_colliding_pairs(
    robot: RobotModel, samples: int, seed: int, skip: set[tuple[str, str]]
) -> set[tuple[str, str]]:
    """Link pairs (not in ``skip``) in contact in every sampled configuration."""
    model = full_model()
    geom, owners = build_geometry(model, robot)
    geom.addAllCollisionPairs()
    data, gdata = model.createData(), pin.GeometryData(geom)
    keys = [
        (min(owners[p.first], owners[p.second]), max(owners[p.first], owners[p.second]))
        for p in geom.collisionPairs
    ]
    candidates = {k for k in keys if k[0] != k[1] and k not in skip}
    for q_full in random_configurations(robot, samples, seed):
        pin.computeCollisions(model, data, geom, gdata, to_pinocchio_q(model, q_full), False)
        hit = {keys[i] for i, r in enumerate(gdata.collisionResults) if r.isCollision()}
        candidates &= hit
        if not candidates:
            break
    return candidates


def generate_collision_filter(samples: int = DEFAULT_SAMPLES, seed: int = DEFAULT_SEED) -> CollisionFilter:
    """The collision filter of the praxis robot (deterministic for given ``samples`` and ``seed``)."""
    robot = g1_revo2_model()
    reasons = {p: "adjacent" for p in adjacent_pairs(robot)}
    reasons.update({p: "same_hand" for p in same_hand_pairs(robot) if p not in reasons})
    reasons.update({p: "always" for p in always_colliding_pairs(robot, samples, seed, set(reasons))})
    pairs = tuple(sorted(reasons))
    assert set(pairs) <= set(link_pairs(tuple(link.name for link in robot.links if link.collision)))
    return CollisionFilter(pairs, tuple(reasons[p] for p in pairs), samples, seed)
