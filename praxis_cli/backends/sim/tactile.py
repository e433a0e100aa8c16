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
        self._sites: dict[Side, list[int]] = {}  # touch site ids, in finger order
        for side in Side:
            for k, finger in enumerate(FINGERS):
                body = model.body(f"{side.value}_{finger}_distal_link").id
                for g in np.flatnonzero(model.geom_bodyid == body):
                    self._finger_of_geom[int(g)] = (side, k)
            self._sites[side] = [model.site(f"{side.value}_{finger}_touch").id for finger in FINGERS]

    def read(self, model, data) -> dict[Side, TactileReading]:  # noqa: ANN001
        """Tactile readings of both hands at the current contacts (after ``mj_step`` or ``mj_forward``)."""
        import mujoco

        normal = {s: np.zeros(5) for s in Side}
        tangential = {s: np.zeros((5, 3)) for s in Side}
        depth = {s: np.zeros(5) for s in Side}
        contacts = data.contact
        geoms = contacts.geom[: data.ncon].tolist()  # [[geom1, geom2], ...]
        hits = [i for i, (g1, g2) in enumerate(geoms) if g1 in self._finger_of_geom or g2 in self._finger_of_geom]
        if hits:
            frames = contacts.frame[hits].reshape(-1, 3, 3)  # rows: normal, tangent 1, tangent 2
            dists = contacts.dist[hits].tolist()
            f6 = np.zeros(6)
            for row, i in enumerate(hits):
                g1, g2 = geoms[i]
                for geom, sign in ((g2, 1.0), (g1, -1.0)):  # the contact-frame force acts on geom2
                    finger = self._finger_of_geom.get(geom)
                    if finger is not None:
                        side, k = finger
                        mujoco.mj_contactForce(model, data, i, f6)
                        normal[side][k] += f6[0]
                        tangential[side][k] += sign * (frames[row][1:].T @ f6[1:3])
                        depth[side][k] = max(depth[side][k], -dists[row])
        return {s: self._reading(data, s, normal[s], tangential[s], depth[s]) for s in Side}

    def _reading(self, data, side: Side, normal, tangential, depth) -> TactileReading:  # noqa: ANN001
        """Tangential forces rotated into each touch site frame (x, y kept)."""
        t_site = np.zeros((5, 2))
        xmats = data.site_xmat[self._sites[side]].reshape(5, 3, 3)
        for k in range(5):
            t_site[k] = (xmats[k].T @ tangential[k])[:2]
        return TactileReading(np.maximum(normal, 0.0), t_site, np.maximum(depth, 0.0))
