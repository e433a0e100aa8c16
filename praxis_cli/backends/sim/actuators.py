"""Position actuators of the simulated G1 + Revo2: which joints, with which gains and effort limits.

Gains (kp [N m/rad], kd [N m s/rad]) are HOMIE's deploy PD (``HomieDeploy/lcm_agent.py``, robot-facts.md
§5): legs 150/150/150/300/40/40 and 2/2/2/4/4/4 (hip pitch, roll, yaw, knee, ankle pitch, roll), waist
300/5, arms 200/200/200/100/20/20/20 and 4/4/4/1/0.5/0.5/0.5 (shoulder pitch, roll, yaw, elbow, wrist
roll, pitch, yaw). Force ranges are the joints' effort limits (robot-facts.md §1.2: arm 25 N m, wrist
pitch/yaw 5 N m, waist 88/50 N m). Revo2 motors drive the 6 actuated hand joints with a stiffness that
reaches the joint's effort limit (0.5 / 1.1 / 2 N m, robot-facts.md §2) at ``HAND_SATURATION_RAD`` of
error, critically damped; the distal joints follow through the model's mimic equality constraints.
"""

from __future__ import annotations

from dataclasses import dataclass

from praxis_cli.backends.limits import joint_ranges, motor_joint_names
from praxis_cli.geometry import Side
from praxis_cli.robots import G1_JOINT_NAMES

_LEG_GAINS = ((150.0, 2.0), (150.0, 2.0), (150.0, 2.0), (300.0, 4.0), (40.0, 4.0), (40.0, 4.0))
_WAIST_GAINS = ((300.0, 5.0),) * 3
_ARM_GAINS = ((200.0, 4.0), (200.0, 4.0), (200.0, 4.0), (100.0, 1.0), (20.0, 0.5), (20.0, 0.5), (20.0, 0.5))

HAND_SATURATION_RAD = 0.15
"""Position error [rad] at which a Revo2 motor reaches its joint's effort limit."""


@dataclass(frozen=True)
class ActuatorSpec:
    """One position actuator: its joint, gains and symmetric force limit.

    Attributes:
        joint: The joint it drives (the actuator has the same name).
        kp: Position gain [N m/rad].
        kv: Velocity gain [N m s/rad]; negative means "critically damped" (MuJoCo ``dampratio`` 1).
        force_limit: Largest absolute torque [N m].
    """

    joint: str
    kp: float
    kv: float
    force_limit: float


def body_actuators() -> tuple[ActuatorSpec, ...]:
    """The 29 G1 joint actuators in DDS order (legs, waist, left arm, right arm)."""
    gains = _LEG_GAINS * 2 + _WAIST_GAINS + _ARM_GAINS * 2
    ranges = joint_ranges()
    return tuple(
        ActuatorSpec(name, kp, kv, ranges[name].effort)
        for name, (kp, kv) in zip(G1_JOINT_NAMES, gains, strict=True)
    )


def hand_actuators(side: Side) -> tuple[ActuatorSpec, ...]:
    """The 6 Revo2 motor actuators of ``side`` in SDK motor order."""
    ranges = joint_ranges()
    return tuple(
        ActuatorSpec(name, ranges[name].effort / HAND_SATURATION_RAD, -1.0, ranges[name].effort)
        for name in motor_joint_names(side)
    )


def all_actuators() -> tuple[ActuatorSpec, ...]:
    """Body actuators, then the left hand's, then the right hand's (the model's actuator order)."""
    return body_actuators() + hand_actuators(Side.LEFT) + hand_actuators(Side.RIGHT)


def add_position_actuators(spec, actuators: tuple[ActuatorSpec, ...]) -> None:  # noqa: ANN001
    """Add one MuJoCo position actuator per entry, control range = the joint's position range."""
    import mujoco

    ranges = joint_ranges()
    for a in actuators:
        act = spec.add_actuator(name=a.joint, target=a.joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        if a.kv < 0:
            act.set_to_position(kp=a.kp, dampratio=1.0)
        else:
            act.set_to_position(kp=a.kp, kv=a.kv)
        act.ctrlrange = [ranges[a.joint].lower, ranges[a.joint].upper]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-a.force_limit, a.force_limit]
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
