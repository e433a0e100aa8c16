"""Pinocchio models of the praxis robot: the full fixed-base model and per-arm reduced models.

Models are built by pure, cached builder functions keyed by the description file (or the built-in
description), so repeated construction costs nothing and no module-level state is mutated.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pinocchio as pin

from praxis_cli.robots.assembly import EE_RPY, EE_XYZ, FULL_JOINT_NAMES, SIDES, arm_joint_names, ee_frame_name
from praxis_cli.robots.files import shipped_urdf_path
from praxis_cli.robots.g1 import OPTICAL_RPY, WAIST_JOINT_NAMES
from praxis_cli.robots.loader import load_robot_file
from praxis_cli.robots.model import origin_matrix


def _se3(xyz: tuple[float, float, float], rpy: tuple[float, float, float]) -> pin.SE3:
    T = origin_matrix(xyz, rpy)
    return pin.SE3(T[:3, :3], T[:3, 3])


def _add_frame(model: pin.Model, name: str, parent_frame: str, placement: pin.SE3) -> None:
    parent = model.frames[model.getFrameId(parent_frame)]
    frame = pin.Frame(
        name,
        parent.parentJoint,
        model.getFrameId(parent_frame),
        parent.placement * placement,
        pin.FrameType.OP_FRAME,
    )
    model.addFrame(frame)


def _add_derived_frames(model: pin.Model) -> None:
    """Add ``{side}_ee`` and ``d435_optical_frame`` when a user model lacks them."""
    for side in SIDES:
        if not model.existFrame(ee_frame_name(side)):
            _add_frame(model, ee_frame_name(side), f"{side}_wrist_yaw_link", _se3(EE_XYZ, EE_RPY[side]))
    if not model.existFrame("d435_optical_frame"):
        _add_frame(model, "d435_optical_frame", "d435_link", _se3((0.0, 0.0, 0.0), OPTICAL_RPY))


@functools.lru_cache(maxsize=4)
def full_model(robot_file: Path | None = None) -> pin.Model:
    """The fixed-base pinocchio model rooted at ``pelvis`` (the built-in URDF when ``robot_file`` is None).

    Raises:
        InvalidInputError: A user file cannot be parsed.
        UnknownNameError: A user file lacks required joints or links.
    """
    path = robot_file or shipped_urdf_path()
    robot = load_robot_file(path)
    if robot.kind == "urdf":
        model = pin.buildModelFromUrdf(str(path))
    else:
        model = pin.buildModelFromMJCF(str(path))
        if model.names[1] in ("root_joint", "floating_base_joint") or model.joints[1].nq == 7:
            model = pin.buildReducedModel(model, [1], pin.neutral(model))
    _add_derived_frames(model)
    return model


def q_index(model: pin.Model, joint: str) -> int:
    """Index in ``q`` of the 1-DoF joint called ``joint``."""
    return int(model.joints[model.getJointId(joint)].idx_q)


def full_q_indices(model: pin.Model, names: tuple[str, ...] = FULL_JOINT_NAMES) -> np.ndarray:
    """For each praxis joint name present in ``model``, its index in pinocchio's ``q`` (-1 when absent)."""
    return np.array([q_index(model, n) if model.existJointName(n) else -1 for n in names], dtype=int)


def to_pinocchio_q(model: pin.Model, q_full: np.ndarray) -> np.ndarray:
    """Map a praxis ``q_full`` (51,) (FULL_JOINT_NAMES order) to pinocchio's (nq,) configuration."""
    idx = full_q_indices(model)
    q = pin.neutral(model)
    present = idx >= 0
    q[idx[present]] = np.asarray(q_full, dtype=float)[present]
    return q


@functools.lru_cache(maxsize=16)
def arm_model(
    side: str, with_waist: bool = False, robot_file: Path | None = None
) -> tuple[pin.Model, tuple[str, ...]]:
    """Reduced model with only the 7 arm joints of ``side`` (10 with the waist first) free.

    Every other joint is locked at zero. Returns the model and its joint names in ``q`` order.
    """
    full = full_model(robot_file)
    keep = (WAIST_JOINT_NAMES if with_waist else ()) + arm_joint_names(str(side))
    lock = [jid for jid in range(1, full.njoints) if full.names[jid] not in keep]
    reduced = pin.buildReducedModel(full, lock, pin.neutral(full))
    order = tuple(sorted(keep, key=lambda n: q_index(reduced, n)))
    return reduced, order
