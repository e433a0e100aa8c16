"""Stage 3: executing one skill's schedule with re-grounding, IK, limits, tactile regulation and verification.

At every knot the keyframes are re-grounded on the current object estimate (T̂_a = T̂_o ΔT), IK is solved
warm-started from the arm's previous target, and both arms (and hands) move to the knot in one
velocity/acceleration-limited joint-space segment while the lower body holds its height. After the feed-forward
closure of a grasp the tactile regulator adjusts the hand commands. At the knot the verifier decides: success
advances, uncertain observes again, failure ends the attempt (the executor re-perceives and restarts).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.interface import CONTROL_DT_S, BaseCommand, TactileReading
from praxis_cli.runtime.loop import ControlLoop, arm_q
from praxis_cli.runtime.regrounding import relative_pose
from praxis_cli.runtime.safety import stale
from praxis_cli.runtime.schedule import Schedule, interpolate_targets
from praxis_cli.runtime.tactile import TactileRegulator
from praxis_cli.runtime.trajectory import JointLimits, plan_segment
from praxis_cli.runtime.verifier import Decision, Expectation, Verdict, Verifier, VerifierQuery


@dataclass(frozen=True)
class AttemptOutcome:
    """How one pass over a schedule ended.

    Attributes:
        completed_knots: Knots reached and accepted.
        failed_knot: Index of the knot that failed, or None when every knot passed.
        reason: Why it failed (or "").
        abort: True when the failure must stop the run (stale perception), not trigger a retry.
    """

    completed_knots: int
    failed_knot: int | None
    reason: str = ""
    abort: bool = False


@dataclass
class _Attempt:
    grounded: dict[tuple[Side, int], SE3] = field(default_factory=dict)
    solved: dict[Side, dict[int, np.ndarray]] = field(default_factory=lambda: {s: {} for s in Side})


class SkillRunner:
    """Runs a schedule on the control loop (see the module docstring)."""

    def __init__(self, loop: ControlLoop, verifier: Verifier, config: RunConfig, kin: ArmKinematics) -> None:
        self.loop, self.verifier, self.config, self.kin = loop, verifier, config, kin
        self.regulators = {s: TactileRegulator(config.tactile_config) for s in Side}
        sc = config.safety
        n = 14 + 12
        vel = np.concatenate([np.full(14, sc.arm_velocity_radps), np.full(12, sc.hand_velocity_ups)])
        acc = np.concatenate([np.full(14, sc.arm_acceleration_radps2), np.full(12, sc.hand_acceleration_ups2)])
        self.limits = JointLimits(vel[:n] * 0.9, acc[:n] * 0.9)
        self.tactile_log: list[tuple[float, Side, bool, float]] = []

    def run(self, schedule: Schedule, height_m: float) -> AttemptOutcome:
        """One attempt from the first knot; the arms blend in from where they are."""
        attempt = _Attempt()
        start = {s: self.loop.state.arm[s].copy() for s in Side}
        for reg in self.regulators.values():
            reg.reset()
        prev_t = schedule.knots[0].t_s if schedule.knots else 0.0
        for k, knot in enumerate(schedule.knots):
            targets, why = self._targets(schedule, k, attempt, start)
            if targets is None:
                return AttemptOutcome(k, k, why, abort=why.startswith("stale"))
            motors = {s: schedule.motors(s, k) for s in schedule.sides}
            closed = {s: k > 0 and schedule.hand_closed_after(s, k - 1) for s in schedule.sides}
            self._move(targets, motors, closed, (knot.t_s - prev_t) / self.config.speed, height_m)
            prev_t = knot.t_s
            decision = self._verify(schedule, k, attempt, closed, height_m)
            self.loop.log.event(self.loop.t_s, "manipulation", f"keyframe {k} ({knot.step}): {decision.verdict.value}",
                                {"reason": decision.reason})
            if decision.verdict is Verdict.FAILURE:
                return AttemptOutcome(k, k, decision.reason)
        return AttemptOutcome(len(schedule.knots), None)

    # --- targets -------------------------------------------------------------------------------------
    def _targets(self, schedule: Schedule, k: int, attempt: _Attempt, start: dict[Side, np.ndarray]):  # noqa: ANN202
        out: dict[Side, np.ndarray] = {}
        for side in Side:
            kfs = schedule.keyframes[side]
            if not kfs:
                out[side] = start[side]
                continue
            here = schedule.knots[k].keyframes.get(side)
            needed = [here] if here is not None else _neighbours(schedule, side, k)
            for i in needed:
                if i is None:
                    continue
                why = self._solve(schedule, side, i, attempt, store=here is not None)
                if why:
                    return None, why
            out[side] = interpolate_targets(schedule, side, attempt.solved[side], start[side], k)
        return out, ""

    def _solve(self, schedule: Schedule, side: Side, i: int, attempt: _Attempt, store: bool) -> str:
        """Re-ground keyframe i of ``side`` and solve its IK; returns a failure reason or ""."""
        if not store and i in attempt.solved[side]:
            return ""
        kf, anchor = schedule.keyframes[side][i], schedule.anchors[side][i]
        T_target = kf.T_robot_ee.to_se3()
        if anchor.object is not None and anchor.T_object_ee is not None:
            T_object = self._object_pose(side, anchor.object, anchor.anchor_index, i, attempt, store)
            if T_object is None:
                return f"stale perception: {anchor.object} not seen for {self.config.safety.stale_perception_s} s"
            T_target = T_object @ anchor.T_object_ee
        warm = _previous(attempt.solved[side], i)
        result = self.kin.solve_ik(T_target, str(side), warm if warm is not None else self.loop.state.arm[side],
                                   self.config.ik)
        if not result.success and result.position_error_m > self.config.ik_accept_m:
            return f"{side} keyframe {i} unreachable: IK error {1000 * result.position_error_m:.0f} mm"
        attempt.solved[side][i] = np.array(result.q)
        return ""

    def _object_pose(self, side: Side, name: str, anchor_index: int, i: int, attempt: _Attempt,
                     store: bool) -> SE3 | None:
        if anchor_index != i and (side, anchor_index) in attempt.grounded:
            return attempt.grounded[(side, anchor_index)]
        estimate = self.loop.state.estimate
        limit = self.config.safety.stale_perception_s
        if stale([estimate.age(name, self.loop.t_s)], limit):
            estimate = self.loop.fresh_estimate(limit)
            if stale([estimate.age(name, self.loop.t_s)], limit):
                return None
        T = estimate.poses[name]
        if store and anchor_index == i:
            attempt.grounded[(side, i)] = T
        return T

    # --- motion --------------------------------------------------------------------------------------
    def _move(self, targets: dict[Side, np.ndarray], motors: dict[Side, np.ndarray], closed: dict[Side, bool],
              min_duration_s: float, height_m: float) -> None:
        st = self.loop.state
        hands0 = {s: st.hands.get(s, np.zeros(6)) for s in Side}
        start = np.concatenate([st.arm[Side.LEFT], st.arm[Side.RIGHT], hands0[Side.LEFT], hands0[Side.RIGHT]])
        end_hands = {s: motors.get(s, hands0[s]) for s in Side}
        end = np.concatenate([targets[Side.LEFT], targets[Side.RIGHT], end_hands[Side.LEFT], end_hands[Side.RIGHT]])
        segment = plan_segment(start, end, self.limits, min_duration_s)
        ticks = max(1, int(np.ceil(segment.duration_s / CONTROL_DT_S)))
        base = BaseCommand(0.0, 0.0, 0.0, height_m)
        for n in range(1, ticks + 1):
            v = segment.at(n * CONTROL_DT_S)
            arms = {Side.LEFT: v[:7], Side.RIGHT: v[7:14]}
            ff = {Side.LEFT: v[14:20], Side.RIGHT: v[20:26]}
            self.loop.step(arms, self._hands(ff, closed), base)

    def _hands(self, feedforward: dict[Side, np.ndarray], closed: dict[Side, bool]) -> dict[Side, np.ndarray]:
        if not self.config.tactile:
            return feedforward
        out = {}
        obs = self.loop.obs
        for side, ff in feedforward.items():
            reading = obs.tactile.get(side, TactileReading.zero())
            result = self.regulators[side].step(ff, reading, closed.get(side, False), CONTROL_DT_S)
            out[side] = result.motors.astype(float)
            if result.engaged:
                self.tactile_log.append((obs.t_s, side, True, result.f_star))
        return out

    # --- verification --------------------------------------------------------------------------------
    def _verify(self, schedule: Schedule, k: int, attempt: _Attempt, closed: dict[Side, bool],
                height_m: float) -> Decision:
        decision = Decision(Verdict.SUCCESS, "")
        for _ in range(1 + self.config.max_uncertain):
            estimate = self.loop.fresh_estimate(0.5)
            decision = self.verifier.verify(self._query(schedule, k, attempt, estimate))
            if decision.verdict is not Verdict.UNCERTAIN:
                return decision
            self._hold_regulated(closed, height_m, 5)
        return Decision(Verdict.SUCCESS, f"advanced after {self.config.max_uncertain} uncertain checks: {decision.reason}")

    def _hold_regulated(self, closed: dict[Side, bool], height_m: float, ticks: int) -> None:
        for _ in range(ticks):
            st = self.loop.state
            self.loop.step(None, self._hands({s: st.hands[s] for s in st.hands}, closed), BaseCommand(0, 0, 0, height_m))

    def _query(self, schedule: Schedule, k: int, attempt: _Attempt, estimate) -> VerifierQuery:  # noqa: ANN001
        obs = self.loop.obs
        T_ee = {s: self.kin.forward(arm_q(obs, s), str(s)) for s in Side}
        self.loop.log.ee(obs.t_s, T_ee)
        expectations = []
        for side, i in schedule.knots[k].keyframes.items():
            kf, anchor = schedule.keyframes[side][i], schedule.anchors[side][i]
            if anchor.object is None or kf.T_object_ee is None:
                continue
            T_demo_object = kf.object_poses.get(anchor.object)
            T_ee_object = (relative_pose(T_demo_object.to_se3(), kf.T_robot_ee.to_se3()).inverse()
                           if T_demo_object is not None else kf.T_object_ee.to_se3().inverse())
            rest = attempt.grounded.get((side, anchor.anchor_index), estimate.poses.get(anchor.object))
            moving = anchor.anchor_index != i
            if rest is None or (moving and not anchor.held):
                continue  # carried by the other hand: nothing this arm can check
            expectations.append(Expectation(side, anchor.object, moving, T_ee_object, rest))
        ages = {n: estimate.age(n, obs.t_s) for n in estimate.poses}
        return VerifierQuery(obs.t_s, schedule.knots[k].step, k, tuple(expectations), T_ee, estimate.poses, ages)


def _neighbours(schedule: Schedule, side: Side, k: int) -> list[int | None]:
    """Indices of ``side``'s keyframes just before and just after knot ``k`` (None when absent)."""
    t = schedule.knots[k].t_s
    times = [kf.t_s for kf in schedule.keyframes[side]]
    before = [i for i, tk in enumerate(times) if tk <= t]
    after = [i for i, tk in enumerate(times) if tk > t]
    return [before[-1] if before else None, after[0] if after else None]


def _previous(solved: dict[int, np.ndarray], i: int) -> np.ndarray | None:
    earlier = [j for j in solved if j < i]
    return solved[max(earlier)] if earlier else None


__all__ = ["AttemptOutcome", "SkillRunner"]
