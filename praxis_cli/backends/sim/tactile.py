"""Fingertip tactile sensing from MuJoCo contacts: normal force, 2D tangential force and indentation.

For each contact touching a distal phalanx, ``mj_contactForce`` gives the force in the contact frame.
The force on the finger is summed per fingertip; its component along the contact normal is the normal
force, the rest (the tangential force) is expressed in the fingertip's touch site frame and its x, y
components are reported. Indentation is the deepest penetration (``-dist``) of the fingertip's contacts,
which the soft pad (``scene.PAD_SOLIMP``) turns into a few millimetres under load. No contact reads zero.
"""

from __future__ import annotations

import numpy as np

from praxis_cli.geometry import Side
from praxis_cli.robots.revo2 import FINGERS
from praxis_cli.runtime.interface import TactileReading


class FingertipTactile:
    """Reads both hands' fingertip forces from a compiled model's contacts.

    Args:
        model: The compiled ``mujoco.MjModel`` with the praxis robot.
    """

    def __init__(self, model) -> None:  # noqa: ANN001
        self._finger_of_geom: dict[int, tuple[Side, int]] = {}
        self._site: dict[tuple[Side, int], int] = {}
        for side in Side:
            for k, finger in enumerate(FINGERS):
                body = model.body(f"{side.value}_{finger}_distal_link").id
                for g in np.flatnonzero(model.geom_bodyid == body):
                    self._finger_of_geom[int(g)] = (side, k)
                self._site[(side, k)] = model.site(f"{side.value}_{finger}_touch").id

    def read(self, model, data) -> dict[Side, TactileReading]:  # noqa: ANN001
        """Tactile readings of both hands at the current contacts (after ``mj_step`` or ``mj_forward``)."""
        normal = {s: np.zeros(5) for s in Side}
        tangential = {s: np.zeros((5, 3)) for s in Side}
        depth = {s: np.zeros(5) for s in Side}
        for i in range(data.ncon):
            contact = data.contact[i]
            for geom, sign in ((contact.geom2, 1.0), (contact.geom1, -1.0)):
                if geom in self._finger_of_geom:
                    side, k = self._finger_of_geom[geom]
                    n, t = _force_on_geom(model, data, i, sign)
                    normal[side][k] += n
                    tangential[side][k] += t
                    depth[side][k] = max(depth[side][k], -contact.dist)
        return {s: self._reading(data, s, normal[s], tangential[s], depth[s]) for s in Side}

    def _reading(self, data, side: Side, normal, tangential, depth) -> TactileReading:  # noqa: ANN001
        """Tangential forces rotated into each touch site frame (x, y kept)."""
        t_site = np.zeros((5, 2))
        for k in range(5):
            R_world_site = data.site_xmat[self._site[(side, k)]].reshape(3, 3)
            t_site[k] = (R_world_site.T @ tangential[k])[:2]
        return TactileReading(np.maximum(normal, 0.0), t_site, np.maximum(depth, 0.0))


def _force_on_geom(model, data, contact_id: int, sign: float) -> tuple[float, np.ndarray]:  # noqa: ANN001
    """Normal force [N] and world tangential force (3,) [N] of contact ``contact_id`` on one geom.

    ``sign`` is +1 for geom2, on which the contact-frame force acts, and -1 for geom1.
    """
    import mujoco

    f6 = np.zeros(6)
    mujoco.mj_contactForce(model, data, contact_id, f6)
    frame = data.contact[contact_id].frame.reshape(3, 3)  # rows: normal, tangent 1, tangent 2
    tangential_world = sign * (frame[1:].T @ f6[1:3])
    return float(f6[0]), tangential_world
