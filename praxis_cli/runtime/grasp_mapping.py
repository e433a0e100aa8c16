"""Human-to-Revo2 grasp mapping: where the robot hand must be for a demonstrated wrap grasp.

A person wraps a cup or a bottle with its axis at the palm centre, about 4.5 cm from the wrist along the
fingers (``tasks/grasps.py``). The Revo2 cannot: its opposed thumb stands out of the palm 3.5-5 cm along it
and its finger MCP axes sit at 8.5 cm, so a cylinder at 4.5 cm is where the thumb is (in simulation it is
pushed over as the thumb turns into opposition) and the fingers close beyond it. The Revo2's wrap holds the
cylinder about 8 cm along the fingers, between the opposed thumb and the curling fingers (docs/RUNTIME.md,
"Grasp mapping": side grasps rolled 0-75 deg lift the cup upright from 7-9.5 cm, none from 4.5-6 cm).

So the keyframes from the approach into a wrap grasp up to its closure put ``{side}_ee`` ``wrap_shift_m``
back along its own x (toward the wrist) from the demonstrated pose: the object ends up that much farther
along the robot's fingers. After the closure the runner measures the grasp it achieved and replays the rest
object-centrically, so later keyframes need no shift. A wrap is told from the demonstrated closure: the four
fingers closed alike (a pinch or a hook is not shifted).
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import SE3, SO3, Side
from praxis_cli.runtime.approach import SAME_POSE_M, is_grasp_approach
from praxis_cli.runtime.clearance import HAND_POINT_RADIUS_M, HAND_POINTS_EE, PALM_CENTRE_EE, ObjectBounds
from praxis_cli.runtime.regrounding import closed_flags
from praxis_cli.runtime.schedule import CLOSED_SUM, OPENING_UNITS, Schedule
from praxis_cli.schema import Keyframe

WRAP_MIN_FINGER_UNITS = 300
"""Each of index..pinky closes at least this far in a wrap [units]."""
WRAP_FINGER_RATIO = 0.6
"""... and the least closed finger at least this fraction of the most closed one."""
WRAP_MIN_THUMB_AUX_UNITS = 300
"""... with the thumb turned toward opposition at least this far (a hook keeps it beside the fingers)."""


def is_wrap(motors: np.ndarray | list[int]) -> bool:
    """Whether a demonstrated closure (6,) SDK order is a five-finger wrap (cup, bottle)."""
    m = np.asarray(motors, dtype=float)
    fingers = m[2:6]
    return bool(
        fingers.min() >= WRAP_MIN_FINGER_UNITS
        and fingers.min() >= WRAP_FINGER_RATIO * fingers.max()
        and m[1] >= WRAP_MIN_THUMB_AUX_UNITS
    )


def grasp_span(keyframes: list[Keyframe], i: int) -> tuple[int, int] | None:
    """(approach, closing) keyframes of the grasp that keyframe ``i`` approaches or closes, else None.

    An episode starts at a grasp approach (:func:`praxis_cli.runtime.approach.is_grasp_approach`) and runs
    through the keyframes at the same pose up to the first closed one.
    """
    closed = closed_flags(keyframes)
    for j in range(i, -1, -1):
        if _distance(keyframes[j], keyframes[i]) > SAME_POSE_M:
            return None
        if is_grasp_approach(keyframes, j):
            closing = _closing(keyframes, j, i)
            return None if closing is None else (j, closing)
        if j < i and closed[j]:
            return None
    return None


def grasp_episode(keyframes: list[Keyframe], i: int) -> int | None:
    """The closing keyframe of the grasp that keyframe ``i`` approaches or closes, else None (:func:`grasp_span`)."""
    span = grasp_span(keyframes, i)
    return None if span is None else span[1]


def mapped_target(T_demo: SE3, keyframes: list[Keyframe], i: int, shift_m: float, clearance_m: float = 0.0,
                  round_object: tuple[SE3, ObjectBounds] | None = None) -> SE3:
    """``T_demo`` of keyframe ``i``, mapped for the Revo2 if it belongs to a wrap episode.

    Moved ``shift_m`` [m] back along its x and ``clearance_m`` [m] back along its z (off the object: the Revo2
    palm face is 1.3 cm out of the EE frame where a human palm surface lies 1.2 cm from the wrist frame, so the
    demonstrated pose presses the palm into a cup). ``round_object``: the wrapped object's pose and bounds, for
    :func:`unrolled`.
    """
    closing = grasp_episode(keyframes, i)
    if closing is None or not is_wrap(keyframes[closing].motor_commands):
        return T_demo
    T = T_demo @ SE3.from_translation((-shift_m, 0.0, -clearance_m))
    if round_object is None or not round_object[1].round_about_z:
        return T
    return unrolled(T, *round_object)


UNROLL_STEPS_DEG = tuple(d for a in range(5, 65, 5) for d in (a, -a))
"""Rolls about the fingers' direction tried, in order, by :func:`unrolled` where the upright palm collides [deg]."""
RIM_MARGIN_M = 0.045
"""How far below an object's top a rolled wrap's EE may be raised [m]: half the Revo2 palm's width (3.9 cm)
and a little, so that the palm stays on the object."""



def unrolled(T_robot_ee: SE3, T_robot_object: SE3, bounds: ObjectBounds) -> SE3:
    """A wrap of a round object rolled about the fingers' direction to an upright palm, if the open hand collides.

    A person's palm tilted over a cylinder (45 deg, the back of the hand toward the head camera) fits; the flat
    8.6 x 7.8 cm Revo2 palm tilted the same way cuts into a tall cylinder above the grasp with its inner edge
    (Pour Water's 20 cm bottle was pushed over on the way in) while it clears a short cup. The pose turns
    about the line along its own x through the object's axis (the palm keeps its distance from the axis) to
    the palm normal square to the axis (:func:`upright_roll`), where the Revo2's wrap holds a cylinder; the
    smallest of ``UNROLL_STEPS_DEG`` that clears where the upright palm does not; unchanged when the open hand
    already clears or no roll does. The rolled pose then goes back up the axis to the demonstrated height
    (:func:`_kept_height`). (The smallest clearing roll alone was the upright one for the scripted
    and the recorded-track wraps, 45 and 60 deg; on Hand Over's MediaPipe left grasp, 6 deg off theirs, it
    was 20 deg, and the Revo2 fingers closed over the rim and lost the cup.)
    """
    if _open_hand_clear(T_robot_ee, T_robot_object, bounds):
        return T_robot_ee
    upright = upright_roll(T_robot_ee, T_robot_object)
    rolls = ([] if upright is None else [upright]) + [np.deg2rad(d) for d in UNROLL_STEPS_DEG]
    axis_point = _axis_point(T_robot_ee, T_robot_object)
    for angle in rolls:
        T = _kept_height(_rolled(T_robot_ee, angle, axis_point), T_robot_ee, T_robot_object, bounds)
        if _open_hand_clear(T, T_robot_object, bounds):
            return T
    return T_robot_ee


def _kept_height(T_rolled: SE3, T_demo: SE3, T_robot_object: SE3, bounds: ObjectBounds) -> SE3:
    """``T_rolled`` moved up the object's axis to ``T_demo``'s height on it, at most ``RIM_MARGIN_M`` below the top.

    Never moved down. The roll swings the EE round the axis line, and a palm rolled up from over the rim comes
    down the cup with it: Hand Over's left wrap (demonstrated 13-14 cm up the 14 cm cup) held it 5-8 cm up, the
    wrist 3 cm behind the palm came as low, and putting the cup in the tray laid the wrist on the tray's 3 cm
    wall (docs/RUNTIME.md, session 21).
    """
    a, o = T_robot_object.rotation.as_matrix()[:, 2], T_robot_object.translation
    h_demo, h_rolled = (float(a @ (T.translation - o)) for T in (T_demo, T_rolled))
    target = max(h_rolled, min(h_demo, bounds.z_max_m - RIM_MARGIN_M))
    return SE3.from_rotation_translation(T_rolled.rotation, T_rolled.translation + a * (target - h_rolled))


def upright_roll(T_robot_ee: SE3, T_robot_object: SE3) -> float | None:
    """The smallest roll about the EE x [rad] that puts the palm normal square to the object's z axis.

    None when the fingers point along the axis (a grasp from above: no roll makes the palm upright).
    """
    R, a = T_robot_ee.rotation.as_matrix(), T_robot_object.rotation.as_matrix()[:, 2]
    za, ya = float(R[:, 2] @ a), float(R[:, 1] @ a)
    if za * za + ya * ya < 1e-6:
        return None
    angle = float(np.arctan2(za, ya))  # z(t) = cos t z - sin t y; z(t) . a = 0 at tan t = za / ya
    return min((angle, angle - np.pi, angle + np.pi), key=abs)


def _rolled(T_robot_ee: SE3, angle: float, axis_point: np.ndarray) -> SE3:
    """``T_robot_ee`` turned by ``angle`` [rad] about its own x through ``axis_point`` (robot frame) [m]."""
    turn = SO3.exp(angle * T_robot_ee.rotation.as_matrix()[:, 0])
    R = turn.as_matrix()
    return SE3.from_rotation_translation(turn @ T_robot_ee.rotation,
                                         axis_point + R @ (T_robot_ee.translation - axis_point))


def _axis_point(T_robot_ee: SE3, T_robot_object: SE3) -> np.ndarray:
    """The point of the object's z axis nearest the palm normal through the palm centre (robot frame) [m].

    Where the palm presses toward the axis: a turn about the fingers' direction through it keeps the palm's
    distance from the axis. (The palm centre's own nearest axis point would not, for a tilted palm.)
    """
    palm, n = T_robot_ee @ PALM_CENTRE_EE, T_robot_ee.rotation.as_matrix()[:, 2]
    a, o = T_robot_object.rotation.as_matrix()[:, 2], T_robot_object.translation
    b, w = float(a @ n), o - palm
    if 1.0 - b * b < 1e-6:  # the palm faces along the axis (a top grasp)
        return o + a * float(np.dot(palm - o, a))
    t = (b * float(n @ w) - float(a @ w)) / (1.0 - b * b)
    return o + t * a


def _open_hand_clear(T_robot_ee: SE3, T_robot_object: SE3, bounds: ObjectBounds) -> bool:
    """Whether the open hand's points (palm and straight fingers) are outside the cylinder and above its base.

    The points must lie outside the cylinder itself (a finger's padding may graze a cup's rim) and their
    padding above the base plane.
    """
    local = (T_robot_object.inverse() @ T_robot_ee) @ HAND_POINTS_EE
    radial = np.hypot(local[:, 0], local[:, 1]) - bounds.radius_m
    above = local[:, 2] - bounds.z_min_m
    return bool(np.all((radial >= 0.0) | (local[:, 2] > bounds.z_max_m + HAND_POINT_RADIUS_M))
                and np.all(above >= HAND_POINT_RADIUS_M))


THUMB_OPPOSITION_UNITS = 1000
"""ThumbAux (motor 1) command of a grasping hand: the Revo2 thumb fully rotated into opposition [units]."""


def grasp_feedforward(motors: np.ndarray, in_grasp: bool, thumb_hold: float | None = None,
                      closed: bool | None = None) -> np.ndarray:
    """The demonstrated motor command (6,), with the Revo2 thumb in opposition and its fingers open for a grasp.

    A human thumb's carpometacarpal rotation of a power or pinch grasp (30-60 deg) retargets to a third to two
    thirds of the Revo2's metacarpal range, which leaves its thumb beside the object instead of against it (in
    simulation the paper cup slips out below ~900). Rotation toward opposition is what the grasp needs, and it
    must happen away from the object: the opposed Revo2 thumb stands 9.7 cm out of the palm, so turned at a
    demonstrated pre-grasp above a cup it knocks the cup over. ``in_grasp``: the knot approaches or closes a
    grasp (``grasp_mapping.grasp_episode``; the straight approach shapes the hand by its pre-grasp). There an
    open hand is the Revo2's pre-grasp, fingers straight and thumb opposed (a human pre-grasp curl of 15-30 deg
    puts the Revo2 fingertips into the far side of a cup it approaches; the closure then comes from the
    demonstrated command and the contact stops of the tactile regulator); a closed hand (``closed``,
    ``Schedule.closed_at``; None: a motor sum of at least ``CLOSED_SUM``) keeps the opposition everywhere;
    otherwise the demonstrated value stands. At the knot that
    opens a hand the thumb holds the rotation it has (``thumb_hold``, measured; see :func:`releasing`).
    """
    out = np.array(motors, dtype=float)
    closed = bool(out.sum() >= CLOSED_SUM) if closed is None else closed
    if in_grasp and not closed:
        out[[0, 2, 3, 4, 5]] = 0.0
    if in_grasp or closed:
        out[1] = max(out[1], THUMB_OPPOSITION_UNITS)
    if thumb_hold is not None:
        out[1] = thumb_hold
    return out


def releasing(schedule: Schedule, side: Side, k: int) -> bool:
    """Whether ``side``'s hand opens at knot ``k``: closed at the knot before, not at this one.

    There the thumb's rotation (ThumbAux) holds where it is until the fingers have opened: turned out of
    opposition meanwhile (1000 -> 95 in 0.6 s), it swung through where Pour Water's cup stood, which ended 9 cm
    from where it was put; commanded to full opposition, a thumb the load had pushed back to 680 sprang to 1000
    as the grip loosened and flung the bottle 7 cm. It turns to the demonstrated value on the way to the next
    knot, as the hand backs off.
    """
    return k > 0 and schedule.closed_at(side, k - 1) and not schedule.closed_at(side, k)


def in_grasp(schedule: Schedule, side: Side, k: int) -> bool:
    """Whether ``side``'s keyframe at knot ``k`` approaches or closes a grasp."""
    i = schedule.knots[k].keyframes.get(side)
    return i is not None and grasp_episode(schedule.keyframes[side], i) is not None


def grasp_relation(schedule: Schedule, side: Side, i: int) -> SE3:
    """The ΔT keyframe ``i`` is re-grounded with: for every keyframe of a grasp, the closing keyframe's.

    A person's wrist creeps on while the hand closes around an object at rest (1.2 cm down into Pour Water's
    cup after the compiled approach keyframe); the Revo2's straight approach then ended above the grasp and
    the hand, closing around the cup, pushed on down and tipped it 9 deg. The grasp is one pose: where the
    hand closed.
    """
    anchor, keyframes = schedule.anchors[side][i], schedule.keyframes[side]
    span = grasp_span(keyframes, i)
    if span is None or anchor.anchor_index != i or keyframes[i].T_robot_ee == keyframes[span[1]].T_robot_ee:
        return anchor.T_object_ee  # (a scripted grasp: the keyframes are at the closing pose already)
    closing = schedule.anchors[side][span[1]]
    at_rest = closing.object == anchor.object and closing.anchor_index == span[1]
    return closing.T_object_ee if at_rest else anchor.T_object_ee


def opening_start(keyframes: list[Keyframe], i: int) -> int | None:
    """Where the in-place opening that keyframe ``i`` is part of began, while the hand is still closed, else None.

    A person's hand opens over several frames: a compiled release has partly open keyframes (motor sum 3889 ->
    2731 -> 1782 at the Hand Over tray) before the open one. Keyframe ``i`` is one of them when it is still
    closed (``regrounding.closed_flags``), every keyframe back to the start is more open than the one before it by
    more than ``OPENING_UNITS``, and all lie within ``SAME_POSE_M`` of it; the start is the closed keyframe before them.
    """
    if i == 0 or not closed_flags(keyframes)[i]:
        return None
    j = i
    while j > 0 and _distance(keyframes[j - 1], keyframes[i]) <= SAME_POSE_M and (
            sum(keyframes[j - 1].motor_commands) - sum(keyframes[j].motor_commands) > OPENING_UNITS):
        j -= 1
    return j if j < i else None


def _closing(keyframes: list[Keyframe], start: int, i: int) -> int | None:
    closed = closed_flags(keyframes)
    for k in range(start + 1, len(keyframes)):
        if _distance(keyframes[k], keyframes[start]) > SAME_POSE_M:
            return None
        if closed[k]:
            return k if k >= i else None
    return None


def _distance(a: Keyframe, b: Keyframe) -> float:
    return float(np.linalg.norm(a.T_robot_ee.to_se3().translation - b.T_robot_ee.to_se3().translation))


__all__ = [
    "THUMB_OPPOSITION_UNITS",
    "UNROLL_STEPS_DEG",
    "WRAP_FINGER_RATIO",
    "WRAP_MIN_FINGER_UNITS",
    "WRAP_MIN_THUMB_AUX_UNITS",
    "grasp_episode",
    "grasp_feedforward",
    "grasp_relation",
    "grasp_span",
    "in_grasp",
    "is_wrap",
    "mapped_target",
    "opening_start",
    "releasing",
    "unrolled",
    "upright_roll",
]
