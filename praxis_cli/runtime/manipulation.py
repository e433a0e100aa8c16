"""Stage 3: executing one skill's schedule with re-grounding, IK, limits, tactile regulation and verification.

At every knot the keyframes are re-grounded on the current object estimate and solved by IK (``grounding.py``),
and both arms (and hands) move to the knot in one velocity/acceleration-limited joint-space segment while the
lower body holds its height; into a grasp keyframe the grasping arm follows a straight approach along its palm
normal instead, and a holding hand that would turn off its path follows the straight one (``approach.py``);
empty hands route over objects in their way (``vias.py``). After the feed-forward closure of a grasp the tactile
regulator adjusts the hand commands. At the knot the verifier decides: success advances, uncertain observes
again, failure ends the attempt (the executor re-perceives and restarts, ``attempt.py``).
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial

import numpy as np

from praxis_cli.geometry import SE3, Side, interpolate
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.approach import (
    APPROACH_M,
    CARRY_STEP_RAD,
    approach_poses,
    carry_poses,
    is_grasp_approach,
    joint_path,
)
from praxis_cli.runtime.attempt import AttemptOutcome, AttemptState, holds_intact, step_start
from praxis_cli.runtime.clearance import ObjectBounds, hand_clearance, posed
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.expectations import held_poses, knot_expectations, standing_attitudes
from praxis_cli.runtime.grasp_mapping import grasp_feedforward, in_grasp, releasing
from praxis_cli.runtime.grounding import KeyframeTargets
from praxis_cli.runtime.holds import HoldTracker
from praxis_cli.runtime.interface import CONTROL_DT_S, BaseCommand, TactileReading
from praxis_cli.runtime.loop import ControlLoop, arm_q
from praxis_cli.runtime.schedule import CLOSED_SUM, Schedule
from praxis_cli.runtime.tactile import TactileRegulator, contacts
from praxis_cli.runtime.thumb import thumb_blocked, turns_out_giving
from praxis_cli.runtime.trajectory import JointLimits, plan_path
from praxis_cli.runtime.verifier import Decision, Verdict, Verifier, VerifierQuery
from praxis_cli.runtime.vias import TRANSIT_CLEARANCE_M, ViaPlanner
from praxis_cli.runtime.waypoints import arm_hand_rows

RELEASE_S = 0.6
"""Duration of the opening, and of the lift, of a hand released before a restart [s]."""
RELEASE_LIFT_M = 0.08
"""How far a released hand rises before a restart [m]."""
PREGRASP_BACKOFFS_M = (APPROACH_M, APPROACH_M + 0.03, APPROACH_M + 0.06)
"""Distances back along the palm normal from a grasp at which the robot's pre-grasp may be [m]."""
OPEN_FINGERS_S = 0.3
"""Least duration of the fingers' opening in place before a hand leaves beside an object [s]."""
OPEN_KEEP = np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0])
"""What of a hand command stays when its fingers open fully: the thumb's rotation (ThumbAux) alone."""


class SkillRunner:
    """Runs a schedule on the control loop (see the module docstring)."""

    def __init__(self, loop: ControlLoop, verifier: Verifier, config: RunConfig, kin: ArmKinematics,
                 obstacles: Mapping[str, ObjectBounds] | None = None) -> None:
        self.loop, self.verifier, self.config, self.kin = loop, verifier, config, kin
        self.obstacles = dict(obstacles or {})
        self.vias = ViaPlanner(kin, config.ik)
        self.grounding = KeyframeTargets(loop, config, kin, self.obstacles)
        self.holds = HoldTracker(loop, kin, self.grounding, self.obstacles)
        self.regulators = {s: TactileRegulator(config.tactile_config) for s in Side}
        sc = config.safety
        n = 14 + 12
        vel = np.concatenate([np.full(14, sc.arm_velocity_radps), np.full(12, sc.hand_velocity_ups)])
        acc = np.concatenate([np.full(14, sc.arm_acceleration_radps2), np.full(12, sc.hand_acceleration_ups2)])
        self.limits = JointLimits(vel[:n] * 0.9, acc[:n] * 0.9)
        self.tactile_log: list[tuple[float, Side, bool, float]] = []
        self._feedforward: dict[Side, np.ndarray] = {}
        """The last demonstrated (unregulated) hand command per side; holds regulate around it."""
        self.attempt = AttemptState()
        """The state of the latest attempt."""

    def release(self, schedule: Schedule, first_knot: int, height_m: float) -> None:
        """Before a restart at ``first_knot``: open the hands that will not hold anything there and lift them.

        A hand still closed on an object it failed to carry would re-ground its next grasp on that object in
        the air. It lets go where it is and rises ``RELEASE_LIFT_M`` clear, so the object settles and is
        perceived again.
        """
        st = self.loop.state
        sides = [s for s in Side if float(st.hands.get(s, np.zeros(6)).sum()) >= CLOSED_SUM / 2
                 and not (first_knot > 0 and schedule.hand_closed_after(s, first_knot - 1))]
        if not sides:
            return
        self.loop.log.event(self.loop.t_s, "manipulation", f"releasing {', '.join(map(str, sides))} before the restart")
        arms = {s: st.arm[s].copy() for s in Side}
        self._move(arms, {s: np.zeros(6) for s in sides}, {}, RELEASE_S, height_m)
        for s in sides:
            self.attempt.in_hand.pop(s, None)
            lifted = self.vias.above(s, arms[s], RELEASE_LIFT_M)
            arms[s] = lifted if lifted is not None else arms[s]
        self._move(arms, {}, {}, RELEASE_S, height_m)

    def restart_knot(self, schedule: Schedule, failed_knot: int, retry_from: str) -> int:
        """Where a recovery after a failure at ``failed_knot`` restarts (``attempt.py``)."""
        first = step_start(schedule, failed_knot) if retry_from == "step" else 0
        if first == 0:
            return 0
        estimate = self.loop.fresh_estimate(0.5)
        T_ee = {s: self.kin.forward(arm_q(self.loop.obs, s), str(s)) for s in Side}
        return first if holds_intact(self.attempt, schedule, first, T_ee, dict(estimate.poses)) else 0

    def run(self, schedule: Schedule, height_m: float, first_knot: int = 0) -> AttemptOutcome:
        """One attempt from ``first_knot``; the arms blend in from where they are.

        From a later knot (a step restart, ``attempt.py``) the holds of the hands still closed carry over.
        """
        attempt = self.attempt = self.attempt.resumed(schedule, first_knot) if first_knot else AttemptState()
        start = {s: self.loop.state.arm[s].copy() for s in Side}
        for side, reg in self.regulators.items():
            if side not in attempt.in_hand:
                reg.reset()
        prev_t = schedule.knots[first_knot].t_s if schedule.knots else 0.0
        decision = Decision(Verdict.SUCCESS, "")
        for k in range(first_knot, len(schedule.knots)):
            knot = schedule.knots[k]
            targets, why = self.grounding.targets(schedule, k, attempt, start)
            if targets is None:
                return AttemptOutcome(k, k, why, abort=why.startswith("stale"))
            motors = {s: grasp_feedforward(schedule.motors(s, k), in_grasp(schedule, s, k),
                                           self._hold_thumb(schedule, s, k), schedule.closed_at(s, k))
                      for s in schedule.sides}
            self._use_robot_pregrasps(schedule, k, attempt, targets, motors)
            closed = {s: k > 0 and schedule.hand_closed_after(s, k - 1) for s in schedule.sides}
            routes = self._entry_vias(targets) if k == 0 else self._transit_vias(schedule, k, attempt, targets, motors)
            self._follow(routes, targets, closed, height_m)
            paths = {**self._carry_paths(attempt, targets), **self._approach_paths(schedule, k, targets)}
            self._move(targets, motors, closed, (knot.t_s - prev_t) / self.config.speed, height_m, paths)
            prev_t = knot.t_s
            self._settle_grasps(schedule, k, closed, height_m)
            self.holds.update(schedule, k, attempt)
            decision = self._verify(schedule, k, attempt, closed, height_m)
            unverified = " (advanced unverified)" if decision.advanced else ""
            self.loop.log.event(self.loop.t_s, "manipulation",
                                f"keyframe {k} ({knot.step}): {decision.verdict.value}{unverified}",
                                {"reason": decision.reason})
            if decision.verdict is Verdict.FAILURE:
                return AttemptOutcome(k, k, decision.reason)
            self.holds.drop(schedule, k, attempt)
            self.holds.track(schedule, k, attempt)
        return AttemptOutcome(len(schedule.knots), None, ends_unverified=decision.advanced)

    # --- motion --------------------------------------------------------------------------------------
    def _approach_paths(self, schedule: Schedule, k: int, targets: dict[Side, np.ndarray]) -> dict[Side, np.ndarray]:
        """Side -> joint waypoints of a straight final approach into a grasp keyframe at knot ``k``."""
        paths = {}
        for side, i in schedule.knots[k].keyframes.items():
            if not self.config.straight_approach or not is_grasp_approach(schedule.keyframes[side], i):
                continue
            q0 = self.loop.state.arm[side]
            poses = approach_poses(self.kin.forward(q0, str(side)), self.kin.forward(targets[side], str(side)))
            path = self._clear_path(side, q0, poses)
            if path is not None:
                paths[side] = path
                self.loop.log.event(self.loop.t_s, "manipulation", f"{side} keyframe {i}: straight approach",
                                    {"waypoints": len(path)})
        return paths

    def _carry_paths(self, attempt: AttemptState, targets: dict[Side, np.ndarray]) -> dict[Side, np.ndarray]:
        """Side -> joint waypoints that keep a holding hand on the straight, slerped EE path to its target.

        Only where the joint-space segment would turn the hand off that path by more than ``CARRY_STEP_RAD``
        halfway (a short lift stays in joint space: its straight-line version set the waiting cup swinging).
        """
        paths = {}
        for side in attempt.in_hand:
            q0, q1 = self.loop.state.arm[side], targets[side]
            T0, T1 = (self.kin.forward(q, str(side)) for q in (q0, q1))
            halfway = self.kin.forward(0.5 * (q0 + q1), str(side))
            if halfway.rotation.angle_to(interpolate(T0, T1, 0.5).rotation) <= CARRY_STEP_RAD:
                continue
            path = self._clear_path(side, q0, carry_poses(T0, T1))
            if path is not None:
                paths[side] = path
        return paths

    def _clear_path(self, side: Side, q0: np.ndarray, poses: list[SE3]) -> np.ndarray | None:
        """``approach.joint_path`` from ``q0`` through ``poses``; None where it does not converge or hits the body.

        The path stays on ``q0``'s IK branch, which may run into the torso where the target took another
        (``branches.py``); the joint-space segment to the target is taken instead.
        """
        path = joint_path(self.kin, str(side), q0, poses, self.config.ik)
        return None if path is None or self.grounding.ik.path_collides(side, path) else path

    def _entry_vias(self, targets: dict[Side, np.ndarray]) -> dict[Side, tuple[np.ndarray, ...]]:
        """Before the first knot, each arm far from its target goes over it first (``vias.py``)."""
        vias = {s: self.vias.entry(s, self.loop.state.arm[s], q) for s, q in targets.items()}
        return {s: (v,) for s, v in vias.items() if v is not None}

    def _follow(self, routes: dict[Side, tuple[np.ndarray, ...]], targets: dict[Side, np.ndarray],
                closed: dict[Side, bool], height_m: float) -> None:
        """The legs of ``routes`` (``vias.py``), in step for both arms; an arm with fewer legs waits at its last.

        A leg is a via posture (7,) or a joint path (m, 7) from where the arm is. Arms without a route move to
        their target on the first leg. A hand whose route starts with a path (it leaves beside an object) opens
        its fingers fully in place first (``_open_fingers``).
        """
        self._open_fingers([s for s, r in routes.items() if r[0].ndim == 2], closed, height_m)
        for j in range(max((len(r) for r in routes.values()), default=0)):
            legs = {s: r[min(j, len(r) - 1)] for s, r in routes.items()}
            paths = {s: r[j] for s, r in routes.items() if j < len(r) and r[j].ndim == 2}
            vias = {s: leg[-1] if leg.ndim == 2 else leg for s, leg in legs.items()}
            self._move({**targets, **vias}, {}, closed, 0.0, height_m, paths)

    def _open_fingers(self, sides: list[Side], closed: dict[Side, bool], height_m: float) -> None:
        """The fingers of ``sides`` to 0 (open) in place, the thumb's rotation held (arms still).

        A person's hand relaxes as it lets go; the Revo2's fingers at the demonstrated 130-210 /1000, rising
        beside Pour Water's tapered cup, lifted it by the rim.
        """
        if not sides:
            return
        st = self.loop.state
        keep = {s: 0.0 if self._turns_thumb_out(s) else OPEN_KEEP for s in sides}
        motors = {s: self._feedforward.get(s, st.hands[s]) * keep[s] for s in sides}
        self._move(dict(st.arm), motors, closed, OPEN_FINGERS_S, height_m)

    def _turns_thumb_out(self, side: Side) -> bool:
        """Whether ``side``'s empty hand, giving, turns its thumb out as it opens (``thumb.turns_out_giving``)."""
        held = {h[0] for s, h in self.attempt.in_hand.items() if s != side}
        objects = {n: o for n, o in self._obstacle_poses().items() if n in held}
        T_ee = self.kin.forward(self.loop.state.arm[side], str(side))
        return turns_out_giving(T_ee, objects, str(side), self._measured_aux(side))

    def _measured_aux(self, side: Side) -> float:
        """The measured thumb rotation (ThumbAux) of ``side``'s hand [/1000]."""
        return float(self.loop.obs.hand_motors.get(side, self.loop.state.hands[side])[1])

    def _use_robot_pregrasps(self, schedule: Schedule, k: int, attempt: AttemptState,
                             targets: dict[Side, np.ndarray], motors: dict[Side, np.ndarray]) -> None:
        """Replace a demonstrated pre-grasp (the keyframe before a grasp approach) by the robot's own one.

        A person's pre-grasp beside a tall object is too close for the larger Revo2 (Pour Water's bottle was
        pushed there); the straight approach starts ``APPROACH_M`` back along the palm normal of the mapped
        grasp anyway, so the hand goes there directly, or farther back along that line (``PREGRASP_BACKOFFS_M``)
        where the hand, its thumb shaped for the grasp, would be within ``TRANSIT_CLEARANCE_M`` of an object.
        Kept when no such pose has an IK solution. The replacement is kept (``AttemptState.waits``), so the
        arm waits there while the other arm's knots come first (``schedule.interpolate_targets``): held at the
        demonstrated pre-grasp instead, a compiled Pour Water hand swept from the robot's pre-grasp back to the
        person's, beside the bottle, and tipped it.
        """
        if not self.config.straight_approach:
            return
        for side, i in schedule.knots[k].keyframes.items():
            kfs = schedule.keyframes[side]
            if side in attempt.in_hand or i + 1 >= len(kfs) or not is_grasp_approach(kfs, i + 1):
                continue
            if self.grounding.solve(schedule, side, i + 1, attempt, store=False):
                continue
            T_grasp = self.kin.forward(attempt.solved[side][i + 1], str(side))
            for T_pre in self._pregrasps(side, T_grasp, float(motors[side][1])):
                path = self._clear_path(side, targets[side], [T_pre])  # on the line, tightly
                if path is not None:
                    targets[side] = attempt.waits[side][i] = path[-1]  # later knots wait here too
                    break

    def _pregrasps(self, side: Side, T_grasp: SE3, thumb_aux_units: float) -> list[SE3]:
        """Pre-grasp candidates back along the palm normal: the first clear of the objects, then the rest."""
        poses = [T_grasp @ SE3.from_translation((0.0, 0.0, -back)) for back in PREGRASP_BACKOFFS_M]
        objects = self._obstacle_poses()
        clear = [hand_clearance(T, objects, str(side), thumb_aux_units)[0] >= TRANSIT_CLEARANCE_M for T in poses]
        first = clear.index(True) if True in clear else 0
        return [poses[first]] + [T for j, T in enumerate(poses) if j != first]

    def _transit_vias(self, schedule: Schedule, k: int, attempt: AttemptState, targets: dict[Side, np.ndarray],
                      motors: dict[Side, np.ndarray]) -> dict[Side, tuple[np.ndarray, ...]]:
        """Vias over the target for the empty hands whose segment to knot ``k`` passes an object (``vias.py``).

        A hand that closes on nothing more in this skill first has its target raised clear of the objects
        (``ViaPlanner.clear_of``; ``targets`` is updated).
        """
        objects = self._obstacle_poses()
        vias = {}
        for side in schedule.knots[k].keyframes:
            if side in attempt.in_hand or in_grasp(schedule, side, k):
                continue
            aux = float(max(motors[side][1], self.loop.state.hands.get(side, np.zeros(6))[1]))
            aux = 0.0 if self._turns_thumb_out(side) else aux
            if not any(schedule.closed_at(side, j) for j in range(k, len(schedule.knots))):
                waiting, note = self.vias.waiting(side, self.loop.state.arm[side], targets[side], objects, aux)
                if waiting is not None:  # kept, so that the knots between this keyframe and the next wait too
                    targets[side] = attempt.waits[side][schedule.knots[k].keyframes[side]] = waiting
                    self.loop.log.event(self.loop.t_s, "manipulation", f"{side} {note}")
            via, clearance, name = self.vias.transit(side, self.loop.state.arm[side], targets[side], objects, aux)
            if name:
                text = (f"{side} passes {name}: no clear way over" if via is None
                        else f"{side} rises from beside {name}, then passes over" if via[0].ndim == 2
                        else f"{side} passes over {name}")
                self.loop.log.event(self.loop.t_s, "manipulation", text, {"clearance_m": clearance})
            if via is not None:
                vias[side] = via
        return vias

    def _obstacle_poses(self) -> dict[str, tuple[SE3, ObjectBounds]]:
        return posed(self.obstacles, self.loop.state.estimate.poses)

    def _move(self, targets: dict[Side, np.ndarray], motors: dict[Side, np.ndarray], closed: dict[Side, bool],
              min_duration_s: float, height_m: float, paths: dict[Side, np.ndarray] | None = None) -> None:
        """One synchronised move of both arms and hands; an arm with a path in ``paths`` follows it."""
        st = self.loop.state
        # The hands move on from the last feed-forward, not from the regulated command: a path starting at the
        # regulated (lower) command reads as the demonstration opening, which the regulator takes for a release.
        hands0 = {s: self._feedforward.get(s, st.hands.get(s, np.zeros(6))) for s in Side}
        start = np.concatenate([st.arm[Side.LEFT], st.arm[Side.RIGHT], hands0[Side.LEFT], hands0[Side.RIGHT]])
        end_hands = {s: motors.get(s, hands0[s]) for s in Side}
        end = np.concatenate([targets[Side.LEFT], targets[Side.RIGHT], end_hands[Side.LEFT], end_hands[Side.RIGHT]])
        segment = plan_path(arm_hand_rows(start, end, paths or {}), self.limits, min_duration_s)
        ticks = max(1, int(np.ceil(segment.duration_s / CONTROL_DT_S)))
        base = BaseCommand(0.0, 0.0, 0.0, height_m)
        for n in range(1, ticks + 1):
            v = segment.at(n * CONTROL_DT_S)
            arms = {Side.LEFT: v[:7], Side.RIGHT: v[7:14]}
            ff = {Side.LEFT: v[14:20], Side.RIGHT: v[20:26]}
            self.loop.step(arms, self._hands(ff, closed), base)

    def _hold_thumb(self, schedule: Schedule, side: Side, k: int) -> float | None:
        """The measured thumb rotation where ``side``'s hand must hold it at knot ``k``, else None.

        Held: a hand that opens at the knot (``grasp_mapping.releasing``), and an empty hand out of a grasp whose
        demonstrated rotation would turn its thumb out into an object beside it (``thumb.thumb_blocked``). Also
        moves the hand's last feed-forward rotation there, so the move into the knot starts where the thumb is,
        not at the last commanded rotation.
        """
        held = self._measured_aux(side)
        if not releasing(schedule, side, k):
            if side in self.attempt.in_hand or in_grasp(schedule, side, k) or schedule.closed_at(side, k):
                return None
            T_ee = self.kin.forward(self.loop.state.arm[side], str(side))
            if not thumb_blocked(T_ee, self._obstacle_poses(), str(side), held, float(schedule.motors(side, k)[1])):
                return None
        if side in self._feedforward:
            ff = self._feedforward[side].copy()
            ff[1] = held
            self._feedforward[side] = ff
        return held

    def _hands(self, feedforward: dict[Side, np.ndarray], closed: dict[Side, bool]) -> dict[Side, np.ndarray]:
        if not self.config.tactile:
            return feedforward
        out = {}
        obs = self.loop.obs
        self._feedforward.update({s: np.asarray(v, float) for s, v in feedforward.items()})
        for side, ff in feedforward.items():
            reading = obs.tactile.get(side, TactileReading.zero())
            regulator, measured = self.regulators[side], obs.hand_motors.get(side)
            result = regulator.step(ff, reading, closed.get(side, False), CONTROL_DT_S, measured)
            self.loop.log.grasp(obs.t_s, side, partial(regulator.summary, result, np.asarray(ff, float), measured))
            out[side] = result.motors.astype(float)
            if result.engaged:
                self.tactile_log.append((obs.t_s, side, True, result.f_star))
        return out

    # --- verification --------------------------------------------------------------------------------
    def _verify(self, schedule: Schedule, k: int, attempt: AttemptState, closed: dict[Side, bool],
                height_m: float) -> Decision:
        decision = Decision(Verdict.SUCCESS, "")
        for _ in range(1 + self.config.max_uncertain):
            estimate = self.loop.fresh_estimate(0.5)
            decision = self.verifier.verify(self._query(schedule, k, attempt, estimate))
            if decision.verdict is not Verdict.UNCERTAIN:
                return decision
            self._hold_regulated(closed, height_m, 5)
        reason = f"advanced after {self.config.max_uncertain} uncertain checks: {decision.reason}"
        return Decision(Verdict.SUCCESS, reason, advanced=True)

    def _settle_grasps(self, schedule: Schedule, k: int, closed: dict[Side, bool], height_m: float) -> None:
        """After a demonstrated closure, hold still until every touching finger presses at its target.

        Tactile on only, at most ``grasp_settle_s`` (``TactileRegulator.state.gripped``). Waiting for two contacts
        only, Hand Over's giving hand let go while the taking hand's middle and ring fingers pressed 5 N of their
        8 N target (layout 8).
        """
        closing = [s for s in schedule.sides if not closed.get(s) and schedule.hand_closed_after(s, k)]
        if not closing or not self.config.tactile:
            return
        now_closed = {**closed, **{s: True for s in closing}}
        for _ in range(int(round(self.config.grasp_settle_s / CONTROL_DT_S))):
            self._hold_regulated(now_closed, height_m, 1)
            if all(self.regulators[s].state.gripped for s in closing):
                break
        self._hold_regulated(now_closed, height_m, int(round(0.2 / CONTROL_DT_S)))

    def _hold_regulated(self, closed: dict[Side, bool], height_m: float, ticks: int) -> None:
        for _ in range(ticks):
            st = self.loop.state
            ff = {s: self._feedforward.get(s, st.hands[s]) for s in st.hands}
            self.loop.step(None, self._hands(ff, closed), BaseCommand(0, 0, 0, height_m))

    def _query(self, schedule: Schedule, k: int, attempt: AttemptState, estimate) -> VerifierQuery:  # noqa: ANN001
        obs = self.loop.obs
        T_ee = {s: self.kin.forward(arm_q(obs, s), str(s)) for s in Side}
        self.loop.log.ee(obs.t_s, T_ee)
        ages = {n: estimate.age(n, obs.t_s) for n in estimate.poses}
        tau = self.config.tactile_config.tau_n
        touching = ({s: int(np.sum(contacts(r.normal_force_n, tau))) for s, r in obs.tactile.items()}
                    if self.config.tactile else {})
        return VerifierQuery(obs.t_s, schedule.knots[k].step, k, knot_expectations(schedule, k, attempt, estimate),
                             T_ee, estimate.poses, ages, touching, standing_attitudes(schedule, k, attempt),
                             held_poses(attempt, T_ee))


__all__ = ["SkillRunner"]
