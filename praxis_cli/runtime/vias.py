"""Via postures that route an arm over its target: the entry from the carry posture and empty-hand transits.

The demonstrated paths between keyframes are a human hand's; a joint-space segment sweeps the larger Revo2
on an arc. From the carry posture (hands raised at the chest) the blend to a first target beside an object
swung the fingers down through it (Pour Water's 20 cm bottle was knocked over that way), and so did an empty
hand's swing from its waiting pose to a pre-grasp beside a tall object. Both go over the target first; a hand
waiting low beside an object rises in place before it crosses over (its thumb clipped the bottle otherwise).
A hand that starts closer than the clearance (it has just let go of the object) cannot keep it on any leg; it
leaves by a straight exit instead, back out level and up, which gets no closer than it started, and
then crosses over.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Mapping

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.runtime.approach import joint_path
from praxis_cli.runtime.clearance import ObjectBounds, hand_clearance, segment_clearance

ENTRY_LIFT_M = 0.20
"""How far above its first target an arm enters a skill from the carry posture [m]."""
TRANSIT_CLEARANCE_M = 0.03
"""Least clearance of an empty hand from every object on a transit move before it goes over instead [m]."""
TRANSIT_LIFTS_M = (0.06, 0.12, 0.20)
"""Heights above its target [m] at which an empty hand may pass over to keep that clearance."""
FAR_M = 0.05
"""Moves of the EE shorter than this are not routed [m]."""
WAIT_LIFTS_M = (0.03, 0.06, 0.10)
"""Heights [m] by which an empty hand done with the objects is raised to wait clear of them (``clear_of``)."""
RISE_STEP_M = 0.02
"""Spacing of the IK samples of a straight rise out from beside an object [m]."""
RISE_SLACK_M = 0.005
"""How much nearer than it started a hand rising out from beside an object may come [m]: the straight-finger
model of the hand just opened around Pour Water's cup reads 8-13 mm inside it and 2-3 mm deeper on a vertical
rise (layout 0)."""
WITHDRAW_M = (0.03, 0.06)
"""How far an opened hand backs out level, away from where its palm faces, before it rises [m], in the order
tried (then straight up). Straight up, fingers still round Pour Water's tapered cup lifted it by the rim and
knocked it 178 mm (the default layout); a Hand Over hand that had put the cup on the tray dipped 15-36 mm into
it on the way up by the clearance model (layout 10)."""
LEVEL_MIN = 0.3
"""Least horizontal part of the palm normal for a level withdrawal (a palm facing down rises straight)."""
SLIDE_OUT_M = (0.03, 0.06, 0.09, 0.12)
"""Level withdrawals [m] tried first, in order, by a hand that starts inside an object by the clearance model:
the first that ends clear is taken (``ViaPlanner._sliding_out``)."""

Objects = Mapping[str, tuple[SE3, ObjectBounds]]
_Exit = tuple[np.ndarray, np.ndarray, np.ndarray]
"""A withdrawal (3,) [m], the exit's joint path (m, 7) [rad] and the via (7,) [rad] over the target."""


class ViaPlanner:
    """Via postures (7,) [rad] for arms at ``q_now`` moving to ``q_target`` (one arm each call)."""

    def __init__(self, kin: ArmKinematics, ik: IKOptions) -> None:
        self.kin, self.ik = kin, ik

    def above(self, side: Side, q: np.ndarray, lift_m: float) -> np.ndarray | None:
        """The posture with the EE of ``q`` ``lift_m`` [m] higher (robot z), or None (no IK)."""
        T = SE3.from_translation((0.0, 0.0, lift_m)) @ self.kin.forward(q, str(side))
        result = self.kin.solve_ik(T, str(side), q, self.ik)
        return np.array(result.q) if result.success else None

    def far(self, side: Side, q_now: np.ndarray, q_target: np.ndarray) -> bool:
        """Whether the EE moves at least ``FAR_M`` (a move worth routing over)."""
        a, b = (self.kin.forward(q, str(side)).translation for q in (q_now, q_target))
        return bool(np.linalg.norm(b - a) >= FAR_M)

    def entry(self, side: Side, q_now: np.ndarray, q_target: np.ndarray) -> np.ndarray | None:
        """The via ``ENTRY_LIFT_M`` over the first target, for a far move (None: go straight)."""
        return self.above(side, q_target, ENTRY_LIFT_M) if self.far(side, q_now, q_target) else None

    def clear_of(self, side: Side, q: np.ndarray, objects: Objects, thumb_aux_units: float) -> np.ndarray | None:
        """``q`` raised by the least of ``WAIT_LIFTS_M`` that takes the open hand ``TRANSIT_CLEARANCE_M`` clear.

        None where ``q`` is clear of every object already, or no raised posture is.

        The demonstrator's hand comes to rest beside what it put down; the Revo2 there, 9 mm from the cup by the
        clearance model, knocked it off Hand Over's tray on its way down (layout 9).
        """
        def clear(posture: np.ndarray) -> bool:
            return self.clearance(side, posture, objects, thumb_aux_units) >= TRANSIT_CLEARANCE_M

        if not objects or clear(q):
            return None
        raised = (self.above(side, q, lift) for lift in WAIT_LIFTS_M)
        return next((r for r in raised if r is not None and clear(r)), None)

    def waiting(self, side: Side, q_now: np.ndarray, q_target: np.ndarray, objects: Objects,
                thumb_aux_units: float) -> tuple[np.ndarray | None, str]:
        """Where an empty hand done with the objects waits instead of ``q_target``, and why; (None, "") to go on.

        Raised clear (:meth:`clear_of`); where no raised posture is, a hand clear of the objects at ``q_now``
        stays there. Pour Water's right, done with the bottle, went on to a demonstrated waiting pose 4 mm from
        it and 18 cm lower, which no raised posture reached; no way over kept clear, and the straight move
        knocked the bottle over with the thumb (layout 8).
        """
        raised = self.clear_of(side, q_target, objects, thumb_aux_units)
        if raised is not None:
            return raised, "waits raised clear of the objects"
        target_m, now_m = (self.clearance(side, q, objects, thumb_aux_units) for q in (q_target, q_now))
        if target_m < TRANSIT_CLEARANCE_M <= now_m:
            return np.array(q_now), f"waits where it is: its keyframe is {1000 * target_m:.0f} mm from an object"
        return None, ""

    def transit(self, side: Side, q_now: np.ndarray, q_target: np.ndarray, objects: Objects,
                thumb_aux_units: float) -> tuple[tuple[np.ndarray, ...] | None, float, str]:
        """An empty hand's vias over its target when its segment would pass too close to an object.

        Too close: within ``TRANSIT_CLEARANCE_M``, or within the target's own clearance if that is less.

        Returns:
            The legs in order (None: no routing needed or none found), the direct segment's clearance [m] and
            its closest object ("" if no routing was needed). A leg is a via posture (7,) [rad], reached by a
            joint-space segment, or a joint path (m, 7) [rad] from the current posture (a straight rise),
            followed waypoint by waypoint.
        """
        if not objects or not self.far(side, q_now, q_target):
            return None, np.inf, ""
        need = min(TRANSIT_CLEARANCE_M, self.clearance(side, q_target, objects, thumb_aux_units) - 1e-3)
        clearance, name = segment_clearance(self.kin, str(side), q_now, q_target, objects,
                                            thumb_aux_units=thumb_aux_units)
        if clearance >= need:
            return None, clearance, ""
        route = self._clearing(side, q_now, q_target, objects, need, thumb_aux_units)
        if route is None:
            at_start = self.clearance(side, q_now, objects, thumb_aux_units)
            if at_start < need:
                route = self._rising(side, q_now, q_target, objects, (at_start, need), thumb_aux_units, clearance)
        return route, clearance, name

    def _clearing(self, side: Side, q0: np.ndarray, q1: np.ndarray, objects: Objects, need: float,
                  aux: float) -> tuple[np.ndarray, ...] | None:
        """The lowest route over ``q1`` whose legs keep ``need`` [m].

        At each of ``TRANSIT_LIFTS_M`` in turn: the posture over ``q1``, else the posture over ``q0`` at the same
        height followed by it (rise, cross, descend).
        """
        for lift in TRANSIT_LIFTS_M:
            qv = self.above(side, q1, lift)
            if qv is None:
                continue
            routes = [(qv,)]
            z_via, z_now = (self.kin.forward(q, str(side)).translation[2] for q in (qv, q0))
            rise = float(z_via - z_now)
            qu = self.above(side, q0, rise) if rise > FAR_M else None
            if qu is not None:
                routes.append((qu, qv))
            for route in routes:
                if self._route_clearance(side, (q0, *route, q1), objects, aux) >= need:
                    return route
        return None

    def _rising(self, side: Side, q0: np.ndarray, q1: np.ndarray, objects: Objects, need: tuple[float, float],
                aux: float, direct: float) -> tuple[np.ndarray, ...] | None:
        """An exit from ``q0``: out level (``_withdrawals``), straight up, then over ``q1`` and down to it.

        Each withdrawal is tried up to each height of ``TRANSIT_LIFTS_M`` over ``q1`` in turn. ``need`` is the
        clearance [m] at ``q0`` and the least clearance of the other legs; the exit comes at most ``RISE_SLACK_M``
        nearer than it started. One that starts inside an object slides out first (:meth:`_sliding_out`).
        Released beside a placed cup, the open hand's joint-space segment up to its next keyframe turned the
        fingers 18 mm into it (Pour Water); so did every route that started with a joint-space rise.

        Where no exit keeps ``need[1]`` on its later legs, the one whose rise and later legs keep most (the least
        of the two) is taken if that is at most ``RISE_SLACK_M`` inside every object and beats ``direct`` [m], the
        clearance of the straight joint-space segment: Hand Over's left, still 26 mm inside the cup it had put on
        the tray, went straight through it (-30 mm) because the descent to its raised waiting pose, 30 mm clear,
        kept only 22-28 mm on every exit (layout 5); the giving right hand, whose one exit (straight up) kept legs
        2 mm inside the cup against 8 mm straight, went straight and dragged the cup out of the left hand (layout
        11). (Taken with legs 12 mm inside the tray, against -13 mm straight, an exit knocked the cup 348 mm.)
        Judged by its later legs alone, the first withdrawal that kept most won the ties: Hand Over's giving hand
        backed 3 cm out, its opposed thumb still 1 mm from the cup by the model (in contact in the simulator),
        and rising lifted the 12 g cup 6 cm out of the left hand (layout 11); 6 cm straight away from the cup
        its rise starts 31 mm clear. Besides the withdrawals against the palm normal, the exits back straight
        away from the nearest object's axis (``_away``): the palm of a hand that has let go faces the object
        only roughly, and the thumb it holds opposed reaches 9.7 cm out of it.
        """
        at_start, legs_need = need
        T0 = self.kin.forward(q0, str(side))
        exits = functools.partial(self._exits, side, q0, T0, [self.above(side, q1, lift) for lift in TRANSIT_LIFTS_M],
                                  objects, at_start - RISE_SLACK_M, aux)
        away = _away(T0, objects, side, aux)
        if at_start < 0.0:  # inside an object by the model: slide out level before rising
            out = self._sliding_out(side, q1, objects, legs_need, aux,
                                    exits(_withdrawals(T0, SLIDE_OUT_M)[:-1] + away))
            if out is not None:
                return out
        best, most = None, max(direct, -RISE_SLACK_M)
        for back, path, qv in exits(_withdrawals(T0) + away):
            legs = self._route_clearance(side, (path[-1], qv, q1), objects, aux)
            if legs >= legs_need:
                return path, qv
            kept = min(legs, self._rise_clearance(side, path, back, objects, aux))
            if kept > most:
                best, most = (path, qv), kept
        return best

    def _rise_clearance(self, side: Side, path: np.ndarray, back: np.ndarray, objects: Objects, aux: float) -> float:
        """Least clearance [m] of the open hand on an exit ``path`` (m, 7) from where its withdrawal ``back`` ends."""
        return min(self.clearance(side, q, objects, aux) for q in path[_withdrawn(back):])

    def _exits(self, side: Side, q0: np.ndarray, T0: SE3, overs: list[np.ndarray | None], objects: Objects,
               floor: float, aux: float, backs: list[np.ndarray]) -> Iterator[_Exit]:
        """(withdrawal, exit path, via over the target) of each exit from ``q0`` that keeps ``floor`` [m], in order.

        Each of ``backs`` with each of ``overs`` (via postures over the target; None where none was found).
        """
        for back in backs:
            for qv in overs:
                path = None if qv is None else self._exit_path(side, q0, T0, back, qv)
                if path is not None and min(self.clearance(side, q, objects, aux) for q in path[1:]) >= floor:
                    yield back, path, qv

    def _sliding_out(self, side: Side, q1: np.ndarray, objects: Objects, legs_need: float, aux: float,
                     exits: Iterator[_Exit]) -> tuple | None:
        """The first of ``exits`` whose level withdrawal ends clear and whose legs keep ``legs_need`` [m].

        ``exits`` withdraw by each of ``SLIDE_OUT_M`` in turn, against the palm normal, then straight away from
        the nearest object.

        Hand Over's giving right hand, its thumb opposed along the palm normal and trapped between the cup and
        the taking left hand, rose 3 cm back from the cup, still 1 mm inside it by the clearance model, and
        lifted the cup 7 cm out of the left hand by the thumb (layout 30); 9 cm back it is 13 mm clear.
        """
        for back, path, qv in exits:
            out = path[_withdrawn(back)]
            if (self.clearance(side, out, objects, aux) >= 0.0
                    and self._route_clearance(side, (path[-1], qv, q1), objects, aux) >= legs_need):
                return path, qv
        return None

    def _exit_path(self, side: Side, q0: np.ndarray, T0: SE3, back: np.ndarray, qv: np.ndarray) -> np.ndarray | None:
        """Joint path (m, 7) [rad] from ``q0``: the EE moved by ``back`` (3,) [m], then up to ``qv``'s EE height.

        None where the rise is shorter than ``FAR_M`` or the path has no IK solution.
        """
        s = str(side)
        back_m = float(np.linalg.norm(back))
        T_back = SE3.from_translation(back) @ T0
        rise = float(self.kin.forward(qv, s).translation[2] - T_back.translation[2])
        if rise < FAR_M:
            return None
        n_back, n_up = int(np.ceil(back_m / RISE_STEP_M)), int(np.ceil(rise / RISE_STEP_M))
        poses = [SE3.from_translation(back * (j / n_back)) @ T0 for j in range(1, n_back + 1)]
        poses += [SE3.from_translation((0.0, 0.0, rise * j / n_up)) @ T_back for j in range(1, n_up + 1)]
        return joint_path(self.kin, s, q0, poses, self.ik)

    def clearance(self, side: Side, q: np.ndarray, objects: Objects, aux: float) -> float:
        """Least clearance [m] of the open hand at the posture ``q`` (7,) [rad] from ``objects``."""
        return hand_clearance(self.kin.forward(q, str(side)), objects, str(side), aux)[0]

    def _route_clearance(self, side: Side, postures: tuple[np.ndarray, ...], objects: Objects, aux: float) -> float:
        """Least clearance [m] of the open hand along the joint-space legs between consecutive ``postures``."""
        return min(segment_clearance(self.kin, str(side), a, b, objects, thumb_aux_units=aux)[0]
                   for a, b in zip(postures[:-1], postures[1:], strict=True))


def _withdrawn(back: np.ndarray) -> int:
    """The index in an exit path (``ViaPlanner._exit_path``; its 0 is the start) where withdrawal ``back`` ends."""
    return int(np.ceil(float(np.linalg.norm(back)) / RISE_STEP_M))


def _away(T_robot_ee: SE3, objects: Objects, side: Side, aux: float,
          distances: tuple[float, ...] = SLIDE_OUT_M) -> list[np.ndarray]:
    """Level displacements (3,) [m] straight away from the axis of the object nearest the open hand.

    By each of ``distances`` [m]; none where the EE is over that axis.
    """
    if not objects:
        return []
    name = hand_clearance(T_robot_ee, objects, str(side), aux)[1]
    away = T_robot_ee.translation - objects[name][0].translation
    away[2] = 0.0
    norm = float(np.linalg.norm(away))
    return [away * (d / norm) for d in distances] if norm > 1e-6 else []


def _withdrawals(T_robot_ee: SE3, distances: tuple[float, ...] = WITHDRAW_M) -> list[np.ndarray]:
    """Displacements (3,) [m] an exit may start with, in order.

    Level against the palm normal by each of ``distances`` [m] (not where the palm faces down: ``LEVEL_MIN``),
    then none.
    """
    level = -T_robot_ee.rotation.as_matrix()[:, 2]
    level[2] = 0.0
    norm = float(np.linalg.norm(level))
    backs = [level * (d / norm) for d in distances] if norm >= LEVEL_MIN else []
    return [*backs, np.zeros(3)]


__all__ = ["ENTRY_LIFT_M", "FAR_M", "LEVEL_MIN", "RISE_SLACK_M", "RISE_STEP_M", "SLIDE_OUT_M", "TRANSIT_CLEARANCE_M",
           "TRANSIT_LIFTS_M", "WAIT_LIFTS_M", "WITHDRAW_M", "ViaPlanner"]
