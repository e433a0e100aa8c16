"""Via postures that route an arm over its target: the entry from the carry posture and empty-hand transits.

The demonstrated paths between keyframes are a human hand's; a joint-space segment sweeps the larger Revo2
on an arc. From the carry posture (hands raised at the chest) the blend to a first target beside an object
swung the fingers down through it (Pour Water's 20 cm bottle was knocked over that way), and so did an empty
hand's swing from its waiting pose to a pre-grasp beside a tall object. Both go over the target first; a hand
waiting low beside an object rises in place before it crosses over (its thumb clipped the bottle otherwise).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKOptions
from praxis_cli.runtime.clearance import ObjectBounds, hand_clearance, segment_clearance

ENTRY_LIFT_M = 0.20
"""How far above its first target an arm enters a skill from the carry posture [m]."""
TRANSIT_CLEARANCE_M = 0.03
"""Least clearance of an empty hand from every object on a transit move before it goes over instead [m]."""
TRANSIT_LIFTS_M = (0.06, 0.12, 0.20)
"""Heights above its target [m] at which an empty hand may pass over to keep that clearance."""
FAR_M = 0.05
"""Moves of the EE shorter than this are not routed [m]."""

Objects = Mapping[str, tuple[SE3, ObjectBounds]]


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

    def transit(self, side: Side, q_now: np.ndarray, q_target: np.ndarray, objects: Objects,
                thumb_aux_units: float) -> tuple[tuple[np.ndarray, ...] | None, float, str]:
        """An empty hand's vias over its target when its segment would pass too close to an object.

        Too close: within ``TRANSIT_CLEARANCE_M``, or within the target's own clearance if that is less.

        Returns:
            The via postures in order (None: no routing needed or none found), the direct segment's clearance
            [m] and its closest object ("" if no routing was needed).
        """
        if not objects or not self.far(side, q_now, q_target):
            return None, np.inf, ""
        at_target = hand_clearance(self.kin.forward(q_target, str(side)), objects, str(side), thumb_aux_units)[0]
        need = min(TRANSIT_CLEARANCE_M, at_target - 1e-3)
        clearance, name = segment_clearance(self.kin, str(side), q_now, q_target, objects,
                                            thumb_aux_units=thumb_aux_units)
        if clearance >= need:
            return None, clearance, ""
        return self._clearing(side, q_now, q_target, objects, need, thumb_aux_units), clearance, name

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

    def _route_clearance(self, side: Side, postures: tuple[np.ndarray, ...], objects: Objects, aux: float) -> float:
        """Least clearance [m] of the open hand along the joint-space legs between consecutive ``postures``."""
        return min(segment_clearance(self.kin, str(side), a, b, objects, thumb_aux_units=aux)[0]
                   for a, b in zip(postures[:-1], postures[1:], strict=True))


__all__ = ["ENTRY_LIFT_M", "FAR_M", "TRANSIT_CLEARANCE_M", "TRANSIT_LIFTS_M", "ViaPlanner"]
