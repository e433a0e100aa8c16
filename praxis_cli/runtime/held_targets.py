"""EE targets through the object a hand holds: object-centric replay of a carry and its fallbacks.

A hand holding an object puts *the object* where the demonstration had it (:func:`through_held_object`);
where that is out of reach, :func:`held_fallbacks` keeps the object's place at another spin or tilt. The
other hand's keyframes anchored on a carried object are re-grounded on the anchoring pose its carried pose
implies (:func:`implied_anchor`). A carry from one anchor to another (Hand Over's cup, taken at the meeting
point and put on the tray) moves its waypoints over from the first to the second (:func:`carry_destination`,
:func:`toward_destination`). Used by ``grounding.KeyframeTargets``.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, Side, interpolate
from praxis_cli.runtime.attempt import HOLD_TILT_RAD
from praxis_cli.runtime.regrounding import Anchor, closed_flags
from praxis_cli.schema import Keyframe

HELD_SPINS_DEG = (15, -15, 30, -30, 45, -45)
"""Turns about a held round object's axis tried when the object-centric target is out of reach [deg]."""
HELD_TILT_SHARES = (0.25, 0.5)
"""Shares of the way from the object-centric wrist rotation to the wrist path's tried after those."""
PUT_DOWN_SHIFTS_M = (0.02, 0.04, 0.06)
"""How much nearer the arm an object put down on another may stand, upright, before it is tilted [m] (the
Hand Over cup on its 26 x 20 cm tray; 4 cm left it 25-31 mm out of reach at layout 7)."""
UPRIGHT_RAD = np.deg2rad(1.0)
"""How far a put-down target may turn the held object's axis and still stand it as upright [rad]."""


def implied_anchor(T_carried: SE3, keyframes: list[Keyframe], name: str, anchor_index: int, i: int) -> SE3:
    """The anchoring pose of ``name`` for keyframe ``i`` implied by its pose ``T_carried`` at keyframe ``i``.

    Keyframe ``i``'s ``ΔT`` is relative to the object's demonstrated pose at ``anchor_index`` (where it last
    rested); the other hand carries it meanwhile. Re-grounded directly on the carried pose, the target moved by
    the whole demonstrated carry: a Hand Over left-hand approach over the meeting point came out 33 cm above it.
    So the carried pose is taken back to the anchor by the demonstrated motion between the two keyframes.
    """
    demo_i, demo_anchor = keyframes[i].object_poses.get(name), keyframes[anchor_index].object_poses.get(name)
    if anchor_index == i or demo_i is None or demo_anchor is None:
        return T_carried
    return T_carried @ demo_i.to_se3().inverse() @ demo_anchor.to_se3()


def through_held_object(kf: Keyframe, anchor: Anchor, T_reference: SE3, held: tuple[str, SE3] | None,
                         T_target: SE3) -> SE3:
    """The EE target that puts the held object where the demonstration had it (object-centric replay).

    The Revo2 holds an object elsewhere in the hand than the demonstrating person (deeper along the fingers,
    at another roll): replaying the wrist's path would carry the object off the demonstrated path by that
    difference. With the measured grasp ``T_ee_object`` the target becomes
    ``T̂_reference (T_robot_reference^-1 T_robot_held)_demo T_ee_held^-1``. Without a hold, or when the keyframe
    does not show the held object, the wrist target stays as re-grounded.
    """
    if held is None:
        return T_target
    name, T_ee_held = held
    demo_held, demo_ref = kf.object_poses.get(name), kf.object_poses.get(anchor.object or "")
    if demo_held is None:
        return T_target
    if anchor.object == name:
        demo_ref = None  # the held object's own keyframes are anchored on its resting pose
    T_robot_ref = (demo_ref.to_se3() if demo_ref is not None
                   else kf.T_robot_ee.to_se3() @ anchor.T_object_ee.inverse())
    return T_reference @ T_robot_ref.inverse() @ demo_held.to_se3() @ T_ee_held.inverse()


def held_fallbacks(T_centric: SE3, held: tuple[str, SE3], T_wrist: SE3, round_held: bool,
                   toward: np.ndarray | None = None) -> list[tuple[SE3, str]]:
    """EE targets that still bring the held object to its demonstrated place, for when ``T_centric`` is not reachable.

    The Revo2's grasp slips and turns during a carry (Pour Water's bottle: about 20 deg over a pour), so the
    object-centric target can demand a wrist turn beyond the arm's limits; the wrist's demonstrated path
    would then put the object down tilted by the whole slip (60 deg over, and it falls). In order: a round
    object turned about its own axis (``HELD_SPINS_DEG``; it stands the same at any spin), then the wrist
    rotation moved part of the way (``HELD_TILT_SHARES``) toward the wrist path's, with the EE placed so that
    the object's origin still lands where it was demonstrated.

    ``toward`` (3,), a horizontal unit vector in the robot frame, is given where the object is put down on
    another (a cup on a tray): before the tilts the object then stands upright ``PUT_DOWN_SHIFTS_M`` nearer
    that way, at each spin in turn. Tilted 38-41 deg instead, Hand Over's cup fell off the tray (layouts 2, 5).
    """
    name, T_ee_held = held
    T_goal = T_centric @ T_ee_held
    spins = HELD_SPINS_DEG if round_held else ()
    out = [(T_goal @ _turn(d) @ T_ee_held.inverse(), f"{name} turned {d} deg about its axis") for d in spins]
    for shift in PUT_DOWN_SHIFTS_M if toward is not None else ():
        T_moved = SE3.from_translation(shift * np.asarray(toward, float)) @ T_goal
        out += [(T_moved @ _turn(d) @ T_ee_held.inverse(), f"{name} put down {100 * shift:.0f} cm nearer the arm"
                 + (f", turned {d} deg" if d else "")) for d in (0, *spins)]
    for share in HELD_TILT_SHARES:
        R = interpolate(T_centric, T_wrist, share).rotation
        T = SE3(R, T_goal.translation - R @ T_ee_held.translation)
        out.append((T, f"{name} tilted {share:.0%} of the way to the wrist path "
                       f"({np.rad2deg(share * T_centric.rotation.angle_to(T_wrist.rotation)):.0f} deg)"))
    return out


def held_tilt(T_first: SE3, T_chosen: SE3, T_ee_held: SE3) -> float:
    """Angle [rad] between the held object's axis (its z) under the EE targets ``T_chosen`` and ``T_first``."""
    return (T_first @ T_ee_held).rotation.tilt_to((T_chosen @ T_ee_held).rotation)


def tips(T_first: SE3, T_chosen: SE3, T_ee_held: SE3) -> bool:
    """Whether ``T_chosen`` turns the held object's axis more than ``HOLD_TILT_RAD`` from where ``T_first`` has it."""
    return held_tilt(T_first, T_chosen, T_ee_held) > HOLD_TILT_RAD


def tipping_waypoint(anchors: list[Anchor], keyframes: list[Keyframe], i: int, held: tuple[str, SE3],
                     T_first: SE3, T_chosen: SE3) -> bool:
    """Whether keyframe ``i``, a waypoint of a carry of ``held``, is tipped by ``T_chosen`` (``tips``).

    A carry waypoint is anchored on the held object and headed to another one (``carry_destination``);
    ``T_first`` is the keyframe's first-choice EE target. At Hand Over layout 16 the wrist's demonstrated path,
    the one target that converged at a waypoint of the carry to the tray, turned the cup 87 deg in the hand
    while every upright target was 22-110 mm out of reach.
    """
    if anchors[i].object != held[0] or carry_destination(anchors, keyframes, i) is None:
        return False
    return tips(T_first, T_chosen, held[1])


def put_down_offset(T_first: SE3, T_chosen: SE3, T_ee_held: SE3) -> np.ndarray | None:
    """How far (3,) [m], level, the EE target ``T_chosen`` puts the held object from where ``T_first`` would.

    None where it keeps the object's place (a turn about its axis, a tilt) or does not stand it as upright.
    Tried afresh at each keyframe of a put-down, Hand Over's cup went down 4 cm nearer the arm at one and back
    to its demonstrated place at the next, and pushed the tray 39 mm (layout 23).
    """
    if held_tilt(T_first, T_chosen, T_ee_held) > UPRIGHT_RAD:
        return None
    offset = (T_chosen @ T_ee_held).translation - (T_first @ T_ee_held).translation
    offset[2] = 0.0
    return offset if float(np.linalg.norm(offset)) > 1e-3 else None


def record_put_down(shifts: dict, key: tuple[Side, str, str] | None, T_first: SE3, T_chosen: SE3,
                    held: tuple[str, SE3] | None) -> None:
    """Add to ``shifts[key]`` how far ``T_chosen`` puts the ``held`` object nearer the arm than ``T_first``.

    ``shifts`` is ``AttemptState.put_down_shifts``, ``key`` from :func:`put_down_key` (None: not a put-down, no
    change); the offset is :func:`put_down_offset`'s.
    """
    offset = None if key is None or held is None else put_down_offset(T_first, T_chosen, held[1])
    if offset is not None:
        shifts[key] = shifts.get(key, np.zeros(3)) + offset


def put_down_key(side: Side, held: tuple[str, SE3] | None, anchor: Anchor) -> tuple[Side, str, str] | None:
    """The key of ``attempt.put_down_shifts`` where ``side`` puts its held object down on another, else None."""
    if held is None or anchor.object in (None, held[0]):
        return None
    return side, held[0], anchor.object


def _turn(deg: float) -> SE3:
    return SE3.from_rpy_xyz((0.0, 0.0, np.deg2rad(deg)), (0.0, 0.0, 0.0))


def carry_destination(anchors: list[Anchor], keyframes: list[Keyframe], i: int) -> tuple[str, float] | None:
    """Where the carry at keyframe ``i`` is headed, and how far along it is, or None.

    The destination is the next keyframe anchored on another object, with the hand closed from ``i`` to it; the
    share is the demonstrated EE's distance from ``i``'s anchoring keyframe over that distance plus the one
    still to go to the destination (0 at the anchor, 1 at the destination).
    """
    closed = closed_flags(keyframes)
    source = anchors[i].object
    if source is None or not closed[i]:
        return None
    j = next((j for j in range(i + 1, len(keyframes)) if not closed[j] or anchors[j].object not in (None, source)),
             None)
    if j is None or not closed[j] or anchors[j].object is None:
        return None
    p = [keyframes[k].T_robot_ee.to_se3().translation for k in (anchors[i].anchor_index, i, j)]
    done, left = float(np.linalg.norm(p[1] - p[0])), float(np.linalg.norm(p[2] - p[1]))
    return anchors[j].object, done / (done + left) if done + left > 0.0 else 0.0


def toward_destination(T_centric: SE3, held: tuple[str, SE3], kf: Keyframe, T_destination: SE3,
                       destination: str, share: float) -> SE3:
    """The EE target of a carry waypoint re-grounded ``share`` of the way from its anchor to its destination.

    ``T_centric`` puts the held object where the demonstration had it relative to the carry's anchor (where the
    hand took it); relative to the destination's perceived pose ``T_destination`` the same waypoint puts it
    ``T̂_destination (T_robot_destination^-1 T_robot_held)_demo``. The object's pose is interpolated between
    the two. Re-grounded on the anchor alone, Hand Over's carry toward a tray that the layout had moved 4-5 cm
    the other way from the cup ran 47-52 mm out of the left arm's reach before the place, itself in reach.
    ``T_centric`` is returned where the keyframe lacks either demonstrated pose.
    """
    name, T_ee_held = held
    demo_held, demo_dest = kf.object_poses.get(name), kf.object_poses.get(destination)
    if demo_held is None or demo_dest is None or share <= 0.0:
        return T_centric
    C_dest = T_destination @ demo_dest.to_se3().inverse() @ demo_held.to_se3()
    return interpolate(T_centric @ T_ee_held, C_dest, share) @ T_ee_held.inverse()


__all__ = ["HELD_SPINS_DEG", "HELD_TILT_SHARES", "PUT_DOWN_SHIFTS_M", "UPRIGHT_RAD", "carry_destination",
           "held_fallbacks", "held_tilt", "put_down_key", "put_down_offset", "record_put_down", "tips",
           "implied_anchor", "through_held_object", "tipping_waypoint", "toward_destination"]
