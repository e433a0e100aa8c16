"""Re-grounding keyframes on perceived object poses (T̂_a = T̂_o ΔT) and mirroring a skill across the sagittal plane.

A keyframe stores the EE pose relative to its reference object, ``ΔT = T_robot_object^-1 T_robot_ee``, at the
demonstration. While the hand carries that object, its demonstrated pose moves with the hand, so re-grounding
on the object's live pose would freeze the hand. Each keyframe is therefore anchored on the object's last
*resting* demonstrated pose (the keyframe where the carry began; the keyframe itself when the object is at
rest), and the live estimate of the object at that resting moment: ``T̂_a = T̂_o,anchor (T_o,anchor^-1 T_a)``.
An object held still in the closed hand (lifted, waiting) is not at rest: the carry goes on through it.

Round objects (a cup, a bottle) have no meaningful spin about their axis: the marker that perception reads
turns with the object when a hand nudges it, and re-grounding on that spin would swing the grasp around the
object. :func:`align_spin` turns such an estimate to the spin closest to the demonstrated pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from praxis_cli.geometry import SE3, Side, mirror_sagittal
from praxis_cli.schema import Keyframe, Pose, Skill

CLOSED_SUM = 1500
"""A hand whose six motor commands sum to less than this is open, whatever its arm's holds [units]."""
CLOSED_FRACTION = 0.5
"""... and a hand closes at this fraction of the arm's hold closure (:func:`closed_sum`), staying closed down to
``CLOSED_SUM`` (:func:`closed_flags`)."""
HOLD_PERCENTILE = 75.0
"""The arm's hold closure: this percentile of its keyframes' motor sums [%]."""
MOVED_M = 0.01
"""An object displaced by more than this between consecutive keyframes is being carried [m]."""
MOVED_RAD = np.deg2rad(5.0)
"""... or turned by more than this [rad]."""

ARM_MIRROR_SIGNS = np.array([1.0, -1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
"""Mirroring an arm configuration onto the other arm: pitch joints keep their sign, roll and yaw flip."""


def reground(T_robot_object_hat: SE3, T_object_ee: SE3) -> SE3:
    """The adapted EE pose ``T̂_robot_ee = T̂_robot_object ΔT`` (the paper's T̂_a = T̂_o ΔT)."""
    return T_robot_object_hat @ T_object_ee


def align_spin(T_robot_object_hat: SE3, T_robot_object_ref: SE3) -> SE3:
    """``T̂_robot_object`` turned about its own z axis to the spin closest to ``T_robot_object_ref``.

    For objects round about their z axis; the position and the axis direction are kept.
    """
    M = T_robot_object_hat.rotation.as_matrix().T @ T_robot_object_ref.rotation.as_matrix()
    theta = float(np.arctan2(M[1, 0] - M[0, 1], M[0, 0] + M[1, 1]))
    return T_robot_object_hat @ SE3.from_rpy_xyz((0.0, 0.0, theta), (0.0, 0.0, 0.0))


def relative_pose(T_robot_object: SE3, T_robot_ee: SE3) -> SE3:
    """The demonstrated ``ΔT = T_robot_object^-1 T_robot_ee``."""
    return T_robot_object.inverse() @ T_robot_ee


@dataclass(frozen=True)
class Anchor:
    """How one keyframe is re-grounded.

    Attributes:
        object: The reference object, or None (the keyframe is used as demonstrated, robot frame).
        anchor_index: Index (in the arm's keyframe list) of the keyframe whose object pose anchors it.
        T_object_ee: EE pose relative to the anchoring object pose (ΔT) [robot-frame units].
        carried: Whether the object moves with the hand at this keyframe in the demonstration.
        held: Whether this arm holds it (the object-to-EE relation stayed fixed while it moved).
    """

    object: str | None
    anchor_index: int
    T_object_ee: SE3 | None
    carried: bool
    held: bool = False


def _object_pose(kf: Keyframe, name: str) -> SE3 | None:
    pose = kf.object_poses.get(name)
    if pose is not None:
        return pose.to_se3()
    if kf.reference_object == name and kf.T_object_ee is not None:
        return kf.T_robot_ee.to_se3() @ kf.T_object_ee.to_se3().inverse()
    return None


def _moved(a: SE3, b: SE3) -> bool:
    shift, turn = a.distance_to(b)
    return shift > MOVED_M or turn > MOVED_RAD


def anchors(keyframes: list[Keyframe]) -> list[Anchor]:
    """The re-grounding anchor of every keyframe of one arm (see the module docstring)."""
    out: list[Anchor] = []
    closed = closed_flags(keyframes)
    for k, kf in enumerate(keyframes):
        name = kf.reference_object
        if name is None or kf.T_object_ee is None:
            out.append(Anchor(None, k, None, False))
            continue
        j = k
        while j > 0:
            here, before = _object_pose(keyframes[j], name), _object_pose(keyframes[j - 1], name)
            if here is None or before is None:
                break
            if not _moved(here, before) and not _held_still(keyframes, j, name, closed):
                break
            j -= 1
        T_anchor = _object_pose(keyframes[j], name)
        delta = relative_pose(T_anchor, kf.T_robot_ee.to_se3()) if T_anchor is not None else kf.T_object_ee.to_se3()
        out.append(Anchor(name, j, delta, carried=j != k or _carried_next(keyframes, k, name),
                          held=j != k and _relation_fixed(keyframes, k, name)))
    return out


def closed_sum(keyframes: list[Keyframe]) -> float:
    """The motor sum from which a hand of this arm is closed [units].

    ``CLOSED_SUM``, or ``CLOSED_FRACTION`` of the arm's hold closure where that is higher. A demonstrated hand
    approaching an object is partly curled, and an image-based estimate curls it more: MediaPipe gave Hand
    Over's left hand a 1782 pre-shape before it took the cup (1233 on the recorded hand track, 3900 once it
    held it), and at a fixed 1500 the runtime read the pre-shape as the grasp, found no in-place closure to
    approach straight and measured a hold of a cup the hand had not reached.
    """
    return max(float(CLOSED_SUM), CLOSED_FRACTION * hold_closure(keyframes))


def hold_closure(keyframes: list[Keyframe]) -> float:
    """The arm's hold closure: ``HOLD_PERCENTILE`` of its keyframes' motor sums (0 without keyframes) [units]."""
    if not keyframes:
        return 0.0
    return float(np.percentile([sum(kf.motor_commands) for kf in keyframes], HOLD_PERCENTILE))


def hysteresis(sums: list[float], close_at: float) -> list[bool]:
    """Closed at each of the motor sums ``sums`` [units] in order: from ``close_at`` up, then down to ``CLOSED_SUM``."""
    out, closed = [], False
    for total in sums:
        closed = total >= close_at or (closed and total >= CLOSED_SUM)
        out.append(closed)
    return out


def closed_flags(keyframes: list[Keyframe]) -> list[bool]:
    """Whether each keyframe's hand is closed: it closes at :func:`closed_sum` and opens below ``CLOSED_SUM``.

    The same sum is a pre-shape before a grasp and a hand still holding as it opens: Hand Over's left reads
    1782 before MediaPipe's contact and, on the recorded track, at its place (3889 -> 2731 -> 1782 -> 418);
    read as open there, the runtime routed the opening hand over the cup as an empty one and knocked it off
    the tray.
    """
    return hysteresis([float(sum(kf.motor_commands)) for kf in keyframes], closed_sum(keyframes))


def _held_still(keyframes: list[Keyframe], j: int, name: str, closed: list[bool]) -> bool:
    """Whether the closed hand held the object still from keyframe j-1 to j after carrying it.

    Held: the hand closed at both and the object fixed relative to the EE; after carrying: it had moved
    since the hand closed (a grasp closing on the object at rest is not a carry yet).
    """
    if not (closed[j - 1] and closed[j] and _relation_fixed(keyframes, j, name)):
        return False
    i = j - 1
    while i > 0 and closed[i - 1]:
        i -= 1
    first, now = _object_pose(keyframes[i], name), _object_pose(keyframes[j], name)
    return first is not None and now is not None and _moved(first, now)


def _relation_fixed(keyframes: list[Keyframe], k: int, name: str) -> bool:
    """Whether the object kept its pose relative to this arm's EE from keyframe k-1 to k."""
    a, b = _object_pose(keyframes[k - 1], name), _object_pose(keyframes[k], name)
    if a is None or b is None:
        return False
    rel_a = keyframes[k - 1].T_robot_ee.to_se3().inverse() @ a
    rel_b = keyframes[k].T_robot_ee.to_se3().inverse() @ b
    return not _moved(rel_a, rel_b)


def _carried_next(keyframes: list[Keyframe], k: int, name: str) -> bool:
    """Whether the object moves between keyframe k and k+1 (the hand is holding it from k on)."""
    if k + 1 >= len(keyframes):
        return False
    a, b = _object_pose(keyframes[k], name), _object_pose(keyframes[k + 1], name)
    return a is not None and b is not None and _moved(a, b)


def _mirror_pose(pose: Pose) -> Pose:
    return Pose.from_se3(mirror_sagittal(pose.to_se3()))


def _mirror_keyframe(kf: Keyframe, side_to: Side) -> Keyframe:
    """A keyframe reflected across the sagittal plane for the other arm (object frames reflected too)."""
    ik = kf.ik
    if ik is not None:
        names = [n.replace(f"{side_to.other.value}_", f"{side_to.value}_", 1) for n in ik.joint_names]
        q = np.asarray(ik.positions_rad)
        signs = ARM_MIRROR_SIGNS if len(q) == 7 else np.concatenate([[-1.0, -1.0, 1.0], ARM_MIRROR_SIGNS])
        ik = ik.model_copy(update={"joint_names": names, "positions_rad": [float(v) for v in signs * q]})
    return kf.model_copy(
        update={
            "T_robot_ee": _mirror_pose(kf.T_robot_ee),
            "T_object_ee": None if kf.T_object_ee is None else _mirror_pose(kf.T_object_ee),
            "object_poses": {n: _mirror_pose(p) for n, p in kf.object_poses.items()},
            "ik": ik,
            "verification": None,
        }
    )


_ARM_SWAP = {"L": "R", "R": "L", "both": "both"}


def mirror_skill(skill: Skill) -> Skill:
    """The skill reflected across the sagittal plane with the active hands swapped (paper, "Scene Variations").

    Poses are reflected with ``mirror_sagittal`` (a left-hand EE frame becomes a valid right-hand one); the
    object frames in ``T_object_ee`` are the reflected object frames, which is what perception of the
    mirrored layout's objects must report. Hand angles and motor commands carry over unchanged.
    Mirroring twice gives back the original skill.
    """
    left = [_mirror_keyframe(kf, Side.LEFT) for kf in skill.arms.right]
    right = [_mirror_keyframe(kf, Side.RIGHT) for kf in skill.arms.left]
    steps = [s.model_copy(update={"arm": _ARM_SWAP[s.arm]}) for s in skill.steps]
    arms = skill.arms.model_copy(update={"left": left, "right": right})
    return skill.model_copy(update={"arms": arms, "steps": steps})


__all__ = ["ARM_MIRROR_SIGNS", "CLOSED_FRACTION", "CLOSED_SUM", "HOLD_PERCENTILE", "Anchor", "align_spin", "anchors",
           "closed_flags", "closed_sum", "hold_closure", "hysteresis", "mirror_skill", "reground",
           "relative_pose"]
