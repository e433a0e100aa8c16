"""The orchestrator: one object owns the 50 Hz loop and runs navigation, calibration and manipulation.

``Executor(backend, perception, planner, verifier, config).run(skills) -> RunResult``. Stages are small
functions of the shared :class:`~praxis_cli.runtime.loop.ControlLoop`; their controllers live in their own
modules (navigation, calibration, trajectory, tactile, verifier, safety).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.perception.objects.base import ObjectEstimate, ObjectPoseEstimator
from praxis_cli.runtime.attempt import fallen_objects
from praxis_cli.runtime.calibration import (
    CalibrationConfig,
    CalibrationPhase,
    PostureCalibrator,
    calibration_feature,
    heading_error,
    heading_rate,
    within_capture,
)
from praxis_cli.runtime.clearance import ObjectBounds
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.interface import CONTROL_DT_S, Backend, BaseCommand
from praxis_cli.runtime.log import NullRunLog, RunLog
from praxis_cli.runtime.loop import ControlLoop, TimedBackend
from praxis_cli.runtime.manipulation import SkillRunner
from praxis_cli.runtime.navigation import NavigationView, NavKind, Planner, parse_action, velocity_plan
from praxis_cli.runtime.reach import reach_drop
from praxis_cli.runtime.regrounding import mirror_skill
from praxis_cli.runtime.result import RunResult, StepResult
from praxis_cli.runtime.safety import CommandLimiter
from praxis_cli.runtime.schedule import build_schedule
from praxis_cli.runtime.standoff import fixture_slabs, forward_reference
from praxis_cli.runtime.trajectory import JointLimits, plan_segment
from praxis_cli.runtime.verifier import Verifier
from praxis_cli.schema import Skill
from praxis_cli.tasks import ObjectDef


def task_objects(skills: Sequence[Skill]) -> tuple[str, ...]:
    """Names of the objects the skills perceive (calibration and navigation targets), in file order."""
    names: list[str] = []
    for skill in skills:
        names += [o.name for o in skill.objects if o.name not in names]
    return tuple(names)


def demo_object_poses(skill: Skill) -> dict[str, SE3]:
    """Robot-frame pose of every object at its first appearance in the demonstration."""
    first: dict[str, SE3] = {}
    for kf in sorted([*skill.arms.left, *skill.arms.right], key=lambda kf: kf.t_s):
        for name, pose in kf.object_poses.items():
            if name not in first:
                first[name] = pose.to_se3()
    return first


def _lying_text(fallen: dict[str, float]) -> str:
    return ", ".join(f"the {name} lies {math.degrees(a):.0f} deg over" for name, a in fallen.items())


def demo_object_positions(skill: Skill) -> dict[str, np.ndarray]:
    """Robot-frame position (3,) [m] of every object at its first appearance in the demonstration."""
    return {name: np.asarray(T.translation, float) for name, T in demo_object_poses(skill).items()}


def demo_object_height(skill: Skill) -> float | None:
    """z_ref: mean robot-frame height of the objects at their first appearance in the demonstration [m]."""
    first = demo_object_positions(skill)
    return float(np.mean([p[2] for p in first.values()])) if first else None


class Executor:
    """Runs skills on a backend (see the module docstring).

    Args:
        backend: A connected backend.
        perception: Object-pose estimator for calibration and manipulation.
        planner: Navigation planner.
        verifier: Keyframe verifier.
        config: Run configuration.
        log: Run log (None: nothing recorded).
        navigation_perception: Estimator the planner sees targets through (None: ``perception``).
        obstacles: Object name -> bounding cylinder (``clearance.object_bounds(task)``) that empty hands keep
            clear of on their transit moves (None: no check).
        fixture: The table the task stands at; calibration keeps the body clear of it (``standoff.py``) once it
            is perceived (None: no standoff).
    """

    def __init__(self, backend: Backend, perception: ObjectPoseEstimator, planner: Planner, verifier: Verifier,
                 config: RunConfig = RunConfig(), log: RunLog | None = None,  # noqa: B008 - frozen
                 navigation_perception: ObjectPoseEstimator | None = None,
                 obstacles: Mapping[str, ObjectBounds] | None = None, fixture: ObjectDef | None = None) -> None:
        self.timed = TimedBackend(backend)
        self.config, self.planner, self.verifier = config, planner, verifier
        self.log = log or NullRunLog()
        self.loop = ControlLoop(self.timed, perception, CommandLimiter(config.safety), self.log)
        self.navigation_perception = navigation_perception or perception
        self.kin = ArmKinematics()
        self.obstacles = dict(obstacles or {})
        self.fixture = fixture
        self.events: list[tuple[float, str, str]] = []
        self.retries = 0
        self.ends_unverified = False
        self._last_camera_s = -math.inf

    def _event(self, stage: str, text: str, data: dict | None = None) -> None:
        t = self.loop.t_s
        self.events.append((t, stage, text))
        self.log.event(t, stage, text, data)

    def run(self, skills: Sequence[Skill]) -> RunResult:
        """Navigation, calibration, then every skill's steps, then the rest posture."""
        wall0 = time.perf_counter()
        skills = [mirror_skill(s) for s in skills] if self.config.mirror else list(skills)
        self.log.config(self.config.as_dict())
        obs0 = self.loop.start()
        self._move_arms(READY_ARM_Q, "ready", "arms to the carry posture")
        objects = task_objects(skills)
        rows: list[StepResult] = []
        aborted = ""
        rows.append(self._navigate(objects))
        if rows[-1].success:
            rows.append(self._calibrate(objects, skills))
        else:
            rows.append(StepResult("calibration", 2, False, reached=False))
        for skill in skills:
            if not all(r.success for r in rows) or aborted:
                rows += [StepResult(s.name, 3, False, reached=False) for s in skill.steps]
                continue
            skill_rows, aborted = self._manipulate(skill)
            rows += skill_rows
        self._rest()
        if skills and rows and all(r.success for r in rows):
            rows[-1] = self._left_standing(skills, rows[-1])
        return RunResult(
            task=skills[0].task if skills else "", steps=tuple(rows), retries=self.retries,
            sim_time_s=self.loop.t_s - obs0.t_s, wall_time_s=time.perf_counter() - wall0,
            compute_ms=self.loop.compute_ms(), aborted=aborted, events=tuple(self.events),
            ends_unverified=self.ends_unverified,
        )

    # --- stage 1 -------------------------------------------------------------------------------------
    def _positions(self, estimate: ObjectEstimate, objects: Sequence[str]) -> dict[str, np.ndarray]:
        return {n: np.asarray(estimate.poses[n].translation) for n in objects if n in estimate.poses}

    def _navigate(self, objects: Sequence[str]) -> StepResult:
        t0 = self.loop.t_s
        if not self.config.navigate:
            return StepResult("navigation", 1, True, duration_s=0.0, detail="skipped (started at the region)")
        self.planner.reset(self.config.instruction)
        settle = int(round(self.config.nav_settle_s / CONTROL_DT_S))
        n = 0
        for n in range(self.config.max_nav_actions):  # noqa: B007 - n is reported
            estimate = self._nav_estimate()
            seen = self._positions(estimate, objects)
            target = np.mean(list(seen.values()), axis=0) if seen else None
            text = self.planner.next_action(NavigationView(self.loop.t_s, target, self.loop.obs.base.T_world_pelvis))
            action = parse_action(text)
            self._event("navigation", text, {"kind": action.kind.value, "amount": action.amount})
            if action.kind is NavKind.STOP:
                break
            plan = velocity_plan(action, self.config.velocity)
            command = BaseCommand(plan.vx, plan.vy, plan.yaw_rate, self.loop.state.height_m)
            for _ in range(int(round(plan.duration_s / CONTROL_DT_S))):
                self.loop.step(base=command)
            self.loop.hold(settle)
        else:
            return StepResult("navigation", 1, False, duration_s=self.loop.t_s - t0,
                              detail=f"no stop after {self.config.max_nav_actions} actions")
        positions = self._positions(self.loop.fresh_estimate(), objects)
        ok = within_capture(positions, self.config.calibration)
        detail = f"stopped after {n} actions; objects {'inside' if ok else 'outside'} the capture region"
        return StepResult("navigation", 1, ok, duration_s=self.loop.t_s - t0, detail=detail)

    def _nav_estimate(self) -> ObjectEstimate:
        if self.navigation_perception is self.loop.perception:
            return self.loop.fresh_estimate()
        self.loop.hold(1)
        return self.navigation_perception.estimate(self.loop.t_s)

    # --- stage 2 -------------------------------------------------------------------------------------
    def _calibrate(self, objects: Sequence[str], skills: Sequence[Skill]) -> StepResult:
        t0 = self.loop.t_s
        if not self.config.calibrate:
            return StepResult("calibration", 2, True, detail="skipped (--no-calibration)")
        self._align_heading()
        cfg = self._calibration_config(skills, objects)
        calibrator = PostureCalibrator(cfg, self.loop.obs.base.height_m)
        period = cfg.period_ticks(CONTROL_DT_S)
        command = BaseCommand(0.0, 0.0, 0.0, self.loop.state.height_m)
        phase = calibrator.phase
        for tick in range(int(round(cfg.timeout_s / CONTROL_DT_S))):
            if tick % period == 0:
                estimate = self.loop.state.estimate
                ages = [estimate.age(n, self.loop.t_s) for n in objects]
                if max(ages, default=math.inf) > self.config.safety.stale_perception_s:
                    self.loop.step(base=BaseCommand(0.0, 0.0, 0.0, self.loop.state.height_m))
                    return StepResult("calibration", 2, False, duration_s=self.loop.t_s - t0,
                                      detail="stopped: stale perception")
                out = calibrator.update(calibration_feature(self._positions(estimate, objects)), period * CONTROL_DT_S)
                command = BaseCommand(out.vx, out.vy, 0.0, out.height_m)
                if out.phase is not phase:
                    phase = out.phase
                    self._event("calibration", f"phase {phase.value}", {"error_m": list(out.error)})
                if phase is CalibrationPhase.READY:
                    self.loop.hold(int(round(0.3 / CONTROL_DT_S)))
                    return StepResult("calibration", 2, True, duration_s=self.loop.t_s - t0,
                                      detail=f"ready, error x {out.error[0]:+.3f} y {out.error[1]:+.3f} m")
            self.loop.step(base=command)
        return StepResult("calibration", 2, False, duration_s=self.loop.t_s - t0, detail=f"timeout {cfg.timeout_s} s")

    def _align_heading(self) -> None:
        """Turn in place until the robot faces the perceived fixture squarely (``calibration.heading_error``).

        Skipped without a perceived fixture or inside the deadband; stops on stale perception or after the
        calibration timeout (the (x, y) law then runs from wherever the turn got to).
        """
        cfg = self.config.calibration
        error = self._heading_error() if cfg.align_heading else None
        if error is None or heading_rate(error, cfg) == 0.0:
            return
        self._event("calibration", f"heading {math.degrees(error):+.1f} deg across the {self.fixture.name}: turning "
                    "to face it", {"heading_error_rad": error})
        period = cfg.period_ticks(CONTROL_DT_S)
        rate, inside_s = 0.0, 0.0
        for tick in range(int(round(cfg.timeout_s / CONTROL_DT_S))):
            if tick % period == 0:
                error = self._heading_error()
                if error is None:
                    break
                rate = heading_rate(error, cfg)
                inside_s = inside_s + period * CONTROL_DT_S if rate == 0.0 else 0.0
                if inside_s >= cfg.settle_s:
                    break
            self.loop.step(base=BaseCommand(0.0, 0.0, rate, self.loop.state.height_m))
        self.loop.step(base=BaseCommand(0.0, 0.0, 0.0, self.loop.state.height_m))
        after = "no longer perceived" if error is None else f"{math.degrees(error):+.1f} deg"
        self._event("calibration", f"heading {after} after turning", {"heading_error_rad": error})

    def _heading_error(self) -> float | None:
        """The fixture's heading error [rad] in the latest estimate; None when it is not perceived or stale."""
        estimate, name = self.loop.state.estimate, self.fixture.name if self.fixture is not None else ""
        if name not in estimate.poses or estimate.age(name, self.loop.t_s) > self.config.safety.stale_perception_s:
            return None
        return heading_error(estimate.poses[name])

    def _calibration_config(self, skills: Sequence[Skill], objects: Sequence[str]) -> CalibrationConfig:
        """The calibration parameters: z_ref and x_ref for this run.

        z_ref is the demonstration's, lowered until the keyframes reach; x_ref is moved back where the body would
        come too near the table at that height (``standoff.py``).
        """
        cfg = self.config.calibration
        if cfg.z_ref_m is not None or not skills:
            return cfg
        z_ref = demo_object_height(skills[0])
        if z_ref is None:
            return cfg
        x_ref = self._standoff(objects, z_ref)
        drop = 0.0
        if self.config.reach_height:
            feature = calibration_feature(demo_object_positions(skills[0]))
            choice = reach_drop(skills[0], self.kin, self.config.ik,
                                lambda d: (x_ref(d) - feature.x, cfg.y_ref_m - feature.y),
                                margin_m=self.config.reach_margin_m, wrap_shift_m=self.config.wrap_shift_m,
                                wrap_clearance_m=self.config.wrap_clearance_m, objects=self.obstacles)
            drop = choice.drop_m
            self._event("calibration", f"pelvis {100 * drop:.0f} cm below the demonstrated height: {choice.reached}/"
                        f"{choice.total} anchored keyframes reachable ({choice.reached_at_zero} without)",
                        {"drop_m": drop, "reached": choice.reached, "total": choice.total})
        if x_ref(drop) > cfg.x_ref_m and self.fixture is not None:  # only a perceived fixture moves x_ref
            self._event("calibration", f"x_ref {x_ref(drop):.3f} m instead of {cfg.x_ref_m:.3f}: the body keeps "
                        f"its standoff from the {self.fixture.name}", {"x_ref_m": x_ref(drop)})
        return replace(cfg, z_ref_m=z_ref + drop, x_ref_m=x_ref(drop))

    def _standoff(self, objects: Sequence[str], z_ref: float) -> Callable[[float], float]:
        """x_ref [m] as a function of the drop [m]: the paper's, or farther where the body would meet the fixture."""
        cfg, estimate = self.config.calibration, self.loop.state.estimate
        positions = self._positions(estimate, objects)
        if self.fixture is None or self.fixture.name not in estimate.poses or not positions:
            return lambda _drop: cfg.x_ref_m
        now = calibration_feature(positions)
        slabs = fixture_slabs(self.fixture, estimate.poses[self.fixture.name])
        return lambda drop: forward_reference(cfg.x_ref_m, now.x, slabs, z_ref + drop - now.z)

    # --- stage 3 -------------------------------------------------------------------------------------
    def _manipulate(self, skill: Skill) -> tuple[list[StepResult], str]:
        schedule = build_schedule(skill)
        runner = SkillRunner(self.loop, self.verifier, self.config, self.kin, self.obstacles)
        height = self.loop.state.height_m
        t0 = self.loop.t_s
        outcome = best = runner.run(schedule, height)
        while outcome.failed_knot is not None and not outcome.abort and self.retries < self.config.max_retries:
            first = runner.restart_knot(schedule, outcome.failed_knot, self.config.retry_from)
            runner.release(schedule, first, height)
            self.loop.perception.reset()
            self.loop.fresh_estimate()
            if first == 0 and self._fallen(skill):
                break
            self.retries += 1
            self._event("manipulation", f"retry {self.retries} from keyframe {first} ({schedule.knots[first].step}): "
                        f"{outcome.reason}", {"first_knot": first})
            outcome = runner.run(schedule, height, first)
            best = outcome if outcome.completed_knots >= best.completed_knots else best
        self.tactile_engaged = len(runner.tactile_log)
        steps = schedule.steps()
        # Step-wise success is how far the skill got in its best attempt: a retry that fails earlier (the cup
        # knocked over by the failed attempt) does not undo the steps an earlier attempt accomplished.
        outcome = best
        self.ends_unverified = outcome.failed_knot is None and outcome.ends_unverified
        failed_step = schedule.knots[outcome.failed_knot].step if outcome.failed_knot is not None else None
        rows, reached = [], True
        duration = self.loop.t_s - t0
        for step in [s.name for s in skill.steps]:
            if step == failed_step:
                rows.append(StepResult(step, 3, False, True, duration, outcome.reason))
                reached = False
            elif step not in steps:
                rows.append(StepResult(step, 3, False, reached, 0.0, "no keyframes"))
            else:
                rows.append(StepResult(step, 3, reached, reached, duration if reached else 0.0))
        return rows, outcome.reason if outcome.abort else ""

    def _fallen(self, skill: Skill) -> bool:
        """Whether an object the skill starts from has fallen over (``attempt.fallen_objects``; logged)."""
        fallen = self._lying(demo_object_poses(skill))
        if fallen:
            self._lying_event("manipulation", f"no restart: {_lying_text(fallen)}; the skill has no step that stands "
                              "it up", fallen)
        return bool(fallen)

    def _lying_event(self, stage: str, text: str, fallen: dict[str, float]) -> None:
        self._event(stage, text, {"fallen_deg": {n: math.degrees(a) for n, a in fallen.items()}})

    def _lying(self, reference: dict[str, SE3]) -> dict[str, float]:
        """Name -> tilt [rad] of the objects lying over against ``reference`` (``attempt.fallen_objects``).

        Confirmed on the next fresh estimate, so that one mistaken marker pose does not decide.
        """
        fallen = fallen_objects(reference, dict(self.loop.state.estimate.poses))
        if fallen:
            again = fallen_objects(reference, dict(self.loop.fresh_estimate().poses))
            fallen = {name: again[name] for name in fallen if name in again}
        return fallen

    def _left_standing(self, skills: Sequence[Skill], last: StepResult) -> StepResult:
        """``last`` (the run's final step), failed if an object lies over once the arms are back at rest.

        The keyframes' checks end with the last keyframe; the withdrawal and the rest posture come after.
        Pour Water layout 19 (session 23): the right hand, withdrawing over the bottle it had put down, caught it
        between its fingers, and the rest posture lifted it: every step passed, the bottle ended 58 deg over.
        The reference is each object's attitude where the demonstration first saw it (the tasks put their objects
        down as they stood); its pose at the last keyframe would not do: that keyframe may still carry it (the
        scripted Pour Water's last bottle pose is tilted for the pour, 90 deg from the bottle set down).
        """
        self.loop.fresh_estimate()
        fallen = self._lying({n: T for skill in skills for n, T in demo_object_poses(skill).items()})
        if not fallen:
            return last
        detail = f"after the run: {_lying_text(fallen)}"
        self._lying_event("rest", detail, fallen)
        return replace(last, success=False, detail=detail)

    def _rest(self) -> None:
        """Back to the carry posture with open hands, within the limits."""
        self._move_arms(READY_ARM_Q, "rest", "returning to the carry posture")

    def _move_arms(self, posture: dict[Side, np.ndarray], stage: str, text: str) -> None:
        """Both arms to ``posture`` and the hands open, at half the speed limits."""
        st = self.loop.state
        start = np.concatenate([st.arm[Side.LEFT], st.arm[Side.RIGHT]])
        end = np.concatenate([posture[Side.LEFT], posture[Side.RIGHT]])
        sc = self.config.safety
        limits = JointLimits(np.full(14, 0.5 * sc.arm_velocity_radps), np.full(14, 0.5 * sc.arm_acceleration_radps2))
        segment = plan_segment(start, end, limits, self.config.rest_s)
        hands0 = {s: st.hands.get(s, np.zeros(6)).copy() for s in Side}
        ticks = int(np.ceil(segment.duration_s / CONTROL_DT_S))
        self._event(stage, text)
        for n in range(1, ticks + 1):
            v = segment.at(n * CONTROL_DT_S)
            s = min(1.0, n / ticks)
            hands = {side: (1.0 - s) * hands0[side] for side in Side}
            self.loop.step({Side.LEFT: v[:7], Side.RIGHT: v[7:]}, hands)


READY_ARM_Q = {
    Side.LEFT: np.array([0.0, 0.25, 0.0, -0.8, 0.0, -0.5, 0.0]),
    Side.RIGHT: np.array([0.0, -0.25, 0.0, -0.8, 0.0, -0.5, 0.0]),
}
"""Carry posture [rad] while walking and calibrating: forearms raised 45 deg and the hands pitched 30 deg up,
no part of the hand lower than 0.29 m above the pelvis nor farther forward than 0.19 m, out of the head
camera's view. Calibration lowers the pelvis up to 12 cm next to objects up to 20 cm tall on a table 5 cm
below the standing pelvis: with the hands level (wrist pitch 0) the palm reached 0.3 m forward and came down
onto Pour Water's bottle, knocking it over before manipulation began."""


__all__ = ["READY_ARM_Q", "Executor", "demo_object_height", "demo_object_poses", "demo_object_positions",
           "task_objects"]
