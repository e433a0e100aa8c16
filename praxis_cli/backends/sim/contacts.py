"""Ground-truth contact forces on a body, by the body touching it: what a sensorless link presses on (diagnostics).

The fingertip tactile model (``tactile.py``) is what the runtime senses; a Revo2's palm and proximal links have
no sensor, and a hand-over lost in simulation was traced to them (docs/RUNTIME.md, session 19). This reads,
from the simulator's contacts, the normal force every other body exerts on one body.
"""

from __future__ import annotations

import numpy as np


def contact_forces(model, data, body_id: int) -> dict[str, float]:  # noqa: ANN001
    """Body name -> summed normal force [N] of its contacts with body ``body_id`` at the current step.

    Args:
        model: The compiled ``mujoco.MjModel``.
        data: Its ``MjData``, after ``mj_step`` or ``mj_forward``.
        body_id: The body whose contacts are read.
    """
    import mujoco

    out: dict[str, float] = {}
    f6 = np.zeros(6)
    bodies = model.geom_bodyid
    for i, (g1, g2) in enumerate(data.contact.geom[: data.ncon].tolist()):
        b1, b2 = int(bodies[g1]), int(bodies[g2])
        if body_id not in (b1, b2) or b1 == b2:
            continue
        other = model.body(b2 if b1 == body_id else b1).name
        mujoco.mj_contactForce(model, data, i, f6)
        out[other] = out.get(other, 0.0) + float(f6[0])
    return out
