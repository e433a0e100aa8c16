"""Keyframe targets at a knot: re-grounded on the perceived objects and solved by IK.

Each keyframe is re-grounded on its anchoring object's estimate (T̂_a = T̂_o ΔT, ``regrounding.py``), or on
the target of the other hand where that hand carries the object (hand-overs, pouring); a hand holding the
object puts *the object* where the demonstration had it (object-centric replay); wraps are mapped for the
Revo2 (``grasp_mapping.py``); a round object's estimate loses its spin, and its grasp may turn about its axis
when the demonstrated spin is out of reach. Which pose of the object to use is ``object_poses.py``'s. IK is
warm-started from the arm's previous keyframe.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKResult
from praxis_cli.runtime.attempt import AttemptState, Release
from praxis_cli.runtime.branches import BranchResult, ClearArmIK
from praxis_cli.runtime.clearance import ObjectBounds, posed
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.forearm import forearm_lift
from praxis_cli.runtime.grasp_mapping import grasp_relation, mapped_target, opening_start
from praxis_cli.runtime.held_targets import (
    carry_destination,
    held_fallbacks,
    put_down_key,
    record_put_down,
    through_held_object,
    tipping_waypoint,
    tips,
    toward_destination,
)
from praxis_cli.runtime.loop import ControlLoop
from praxis_cli.runtime.object_poses import ReferencePoses
from praxis_cli.runtime.retreat import AWAY_M, away_from, release_relative, released_from, retreats
from praxis_cli.runtime.schedule import Schedule, held_over, interpolate_targets, neighbours
from praxis_cli.schema import Keyframe

SPIN_TRIES_DEG = (15, -15, 30, -30, 45, -45, 60, -60, 90, -90)
"""Turns about a round object's axis tried for a keyframe out of reach at the demonstrated spin [deg]."""
CLEAR_SEARCH_LIMIT = 8
"""Targets that converge only into the body passed over, at most, for a later one clear of it."""


class _Option(NamedTuple):
    """An EE target for a keyframe, what it gives up (``note``, "" for the first choice) and its spin [rad]."""

    T_robot_ee: SE3
    note: str
    spin: float | None


class _Chosen(NamedTuple):
    """The option a keyframe's target was taken from and its IK result."""

    option: _Option
    result: BranchResult


class KeyframeTargets:
    """Re-grounded, IK-solved keyframe targets for one skill run (see the module docstring)."""

    def __init__(self, loop: ControlLoop, config: RunConfig, kin: ArmKinematics,
                 obstacles: Mapping[str, ObjectBounds]) -> None:
        self.loop, self.config, self.kin, self.obstacles = loop, config, kin, obstacles
        self.ik = ClearArmIK(kin, config.ik)
        self.poses = ReferencePoses(loop, config, kin, obstacles)

    def targets(self, schedule: Schedule, k: int, attempt: AttemptState,
                start: dict[Side, np.ndarray]) -> tuple[dict[Side, np.ndarray] | None, str]:
        """Side -> arm target (7,) [rad] at knot ``k``, or None and the reason (unreachable, stale).

        An arm without keyframes stays at ``start``; between its keyframes it is interpolated
        (``schedule.interpolate_targets``). Arms holding an object are solved first, so the other hand can be
        re-grounded on their targets.
        """
        out: dict[Side, np.ndarray] = {}
        attempt.knot_ee = {}
        for side in sorted(Side, key=lambda s: s not in attempt.in_hand):
            kfs = schedule.keyframes[side]
            if not kfs:
                out[side] = start[side]
                continue
            here = schedule.knots[k].keyframes.get(side)
            needed = [here] if here is not None else neighbours(schedule, side, k)
            for i in needed:
                if i is None:
                    continue
                why = self.solve(schedule, side, i, attempt, store=here is not None)
                if why:
                    return None, why
            out[side] = interpolate_targets(schedule, side, {**attempt.solved[side], **attempt.waits[side]},
                                            start[side], k)
            attempt.knot_ee[side] = self.kin.forward(out[side], str(side))
        return out, ""

    def solve(self, schedule: Schedule, side: Side, i: int, attempt: AttemptState, store: bool) -> str:
        """Re-ground keyframe i of ``side`` and solve its IK; returns a failure reason or ""."""
        if not store and i in attempt.solved[side]:
            return ""
        kf, anchor = schedule.keyframes[side][i], schedule.anchors[side][i]
        start = opening_start(schedule.keyframes[side], i)
        if start is not None and start in attempt.solved[side]:
            attempt.solved[side][i] = attempt.solved[side][start]  # the hand opens where it began to
            return ""
        waited = {j: q for j, q in attempt.waits[side].items() if held_over(schedule, side, j)}
        warm = _previous(attempt.solved[side], i, waited)
        q0 = warm if warm is not None else self.loop.state.arm[side]
        if anchor.object is None or anchor.T_object_ee is None:
            options = [_Option(kf.T_robot_ee.to_se3(), "", None)]
        else:
            T_object = self.poses.reference(side, anchor.object, anchor.anchor_index, i, attempt, store, schedule)
            if T_object is None:
                return (f"stale perception: {anchor.object} not seen for {self.config.safety.stale_perception_s} s "
                        f"({side} keyframe {i}, {kf.step})")
            options = self._options(schedule, side, i, attempt, T_object)
        chosen, tried = self._choose(options, side, q0)
        released = released_from(attempt, side, kf, anchor)
        if (chosen is None or not chosen.result.clear) and released is not None:
            chosen, tried = self._retreat(chosen, tried, kf, released, side, q0)
        upright = self._upright_near(chosen, options, tried, attempt.hold(side), side, i, kf.step)
        if upright is None and warm is not None and self._tipping_waypoint(chosen, options, schedule, side, i, attempt):
            attempt.solved[side][i] = np.array(warm)
            return ""
        if chosen is not None and upright is None:
            chosen = self._forearm_clear(chosen, side, i, kf.step, q0, attempt)
            self._log_choice(chosen, side, i, kf.step, (side, anchor.object or ""), attempt)
            held = attempt.hold(side)
            record_put_down(attempt.put_down_shifts, put_down_key(side, held, anchor), options[0].T_robot_ee,
                            chosen.option.T_robot_ee, held)
        result = (upright if upright is not None else chosen.result.ik if chosen is not None
                  else self._near_reach(tried, side, i, kf.step))
        if result is None:
            first = tried[0]
            return (f"{side} keyframe {i} ({kf.step}) unreachable: IK did not converge, "
                    f"{1000 * first.position_error_m:.0f} mm / {np.rad2deg(first.rotation_error_rad):.0f} deg off")
        attempt.solved[side][i] = np.array(result.q)
        return ""

    def _forearm_clear(self, chosen: _Chosen, side: Side, i: int, step: str, q0: np.ndarray,
                       attempt: AttemptState) -> _Chosen:
        """``chosen`` raised where the carrying arm's forearm cuts into another object (``forearm.forearm_lift``)."""
        held = attempt.hold(side)
        if held is None:
            return chosen
        others = posed(self.obstacles, self.loop.state.estimate.poses, without=held[0])
        lift = forearm_lift(self.kin, side, chosen.option.T_robot_ee, np.asarray(chosen.result.ik.q), others,
                            lambda T: self.ik.solve(T, side, q0))
        if lift is None:
            return chosen
        self.loop.log.event(self.loop.t_s, "manipulation",
                            f"{side} keyframe {i} ({step}) raised {100 * lift.lift_m:.0f} cm: the wrist was "
                            f"{-1000 * lift.before_m:.0f} mm into the {lift.obstacle}")
        return _Chosen(chosen.option._replace(T_robot_ee=lift.T_robot_ee), lift.result)

    def _upright_near(self, chosen: _Chosen | None, options: list[_Option], tried: list[IKResult],
                      held: tuple[str, SE3] | None, side: Side, i: int, step: str) -> IKResult | None:
        """Where ``chosen`` tips the held object, the nearest upright target tried before it, else None.

        Tips: ``held_targets.tips``; nearest: within the reach slack (``_near_reach``). The wrist's demonstrated
        path, the one target that converged, turned Hand Over's cup 87 deg in the hand (layout 16); the cup
        turned 45 deg about its axis was 8 mm out of reach.
        """
        if chosen is None or held is None or not tips(options[0].T_robot_ee, chosen.option.T_robot_ee, held[1]):
            return None
        j = next((j for j, o in enumerate(options) if o is chosen.option), None)
        if j is None:  # a retreat, tried after the options
            return None
        upright = [r for o, r in zip(options[:j], tried[:j], strict=True)
                   if not tips(options[0].T_robot_ee, o.T_robot_ee, held[1])]
        return self._near_reach(upright, side, i, step)

    def _tipping_waypoint(self, chosen: _Chosen | None, options: list[_Option], schedule: Schedule, side: Side,
                          i: int, attempt: AttemptState) -> bool:
        """Whether keyframe i is skipped as a carry waypoint that only tips (``held_targets.tipping_waypoint``).

        The arm then stays at its previous keyframe for this one and goes on to the next (logged).
        """
        held = attempt.hold(side)
        if chosen is None or held is None or not tipping_waypoint(
                schedule.anchors[side], schedule.keyframes[side], i, held, options[0].T_robot_ee,
                chosen.option.T_robot_ee):
            return False
        self.loop.log.event(self.loop.t_s, "manipulation",
                            f"{side} keyframe {i} ({schedule.keyframes[side][i].step}) skipped: its one reachable "
                            f"target tips the {held[0]}, the arm stays at the keyframe before")
        return True

    def _retreat(self, chosen: _Chosen | None, tried: list[IKResult], kf: Keyframe, released: Release, side: Side,
                 q0: np.ndarray) -> tuple[_Chosen | None, list[IKResult]]:
        """The level retreat from what the hand let go of where no other target is clear of the body.

        ``retreat.retreats``' second, sideways; without a clear one, ``chosen`` stands. Last, so that it takes
        over only where the arm would otherwise go into the torso or nowhere: tried right after the first
        retreat, it came before the held cup turned about its axis, which had served, and Hand Over lost its
        place at layouts that had completed.
        """
        options = [_Option(retreats(kf, released)[1], "a retreat sideways from the " + released.object, None)]
        alternative, more = self._choose(options, side, q0)
        if alternative is not None and alternative.result.clear:
            return alternative, tried + more
        return chosen, tried + more

    def _near_reach(self, tried: list[IKResult], side: Side, i: int, step: str) -> IKResult | None:
        """The closest of the unconverged solutions if it lies within the configured reach slack, else None.

        The arm goes as near as it can: a keyframe 4-16 mm out of reach (a layout at the edge of the G1's
        workspace) had failed its step outright.
        """
        c = self.config
        ok = [r for r in tried if r.position_error_m <= c.reach_slack_m
              and r.rotation_error_rad <= np.deg2rad(c.reach_slack_deg)]
        if not ok:
            return None
        best = min(ok, key=lambda r: r.position_error_m + 0.1 * r.rotation_error_rad)
        self.loop.log.event(self.loop.t_s, "manipulation",
                            f"{side} keyframe {i} ({step}) reached within {1000 * best.position_error_m:.0f} mm / "
                            f"{np.rad2deg(best.rotation_error_rad):.1f} deg")
        return best

    def _spins(self, key: tuple[Side, str], attempt: AttemptState) -> list[float]:
        """Turns [rad] about a round object's axis to re-ground a keyframe with: the chosen one, then others.

        A round object (``ObjectBounds.round_about_z``) can be taken at any spin; a hand not holding it tries
        ``SPIN_TRIES_DEG`` in turn when its demonstrated spin is out of reach.
        """
        current = attempt.spins.get(key, 0.0)
        bounds = self.obstacles.get(key[1])
        if bounds is None or not bounds.round_about_z or key[0] in attempt.in_hand:
            return [current]
        return [current, *(current + np.deg2rad(d) for d in SPIN_TRIES_DEG)]

    def _candidates(self, schedule: Schedule, side: Side, i: int, attempt: AttemptState,
                    T_object: SE3) -> list[tuple[SE3, str]]:
        """EE targets for keyframe i re-grounded on ``T_object``, in order of preference, each with a note.

        The note is "" for the first choice, else what the fallback gives up (logged when it is taken).
        """
        kf, anchor = schedule.keyframes[side][i], schedule.anchors[side][i]
        bounds = self.obstacles.get(anchor.object or "")
        T_wrist = mapped_target(T_object @ grasp_relation(schedule, side, i), schedule.keyframes[side], i,
                                self.config.wrap_shift_m, self.config.wrap_clearance_m,
                                None if bounds is None else (T_object, bounds))
        held = attempt.hold(side)
        T_centric = self._headed(schedule, side, i, held, through_held_object(kf, anchor, T_object, held, T_wrist))
        shift = attempt.put_down_shifts.get(put_down_key(side, held, anchor))
        if shift is not None:  # where an earlier keyframe of this put-down moved the object
            T_centric = SE3.from_translation(shift) @ T_centric
        candidates = [(T_centric, "")]
        released = released_from(attempt, side, kf, anchor)
        if released is not None:
            candidates[:0] = [(release_relative(kf, released), ""),
                              (retreats(kf, released)[0], "a retreat straight away from the " + released.object)]
        if held is not None and T_centric is not T_wrist:
            held_bounds = self.obstacles.get(held[0])
            round_held = held_bounds is not None and held_bounds.round_about_z
            put_down = anchor.object not in (None, held[0]) and shift is None
            toward = self._toward_arm(side, (T_centric @ held[1]).translation) if put_down else None
            candidates += held_fallbacks(T_centric, held, T_wrist, round_held, toward)
        candidates.append((T_wrist, "" if T_centric is T_wrist else "the wrist's demonstrated path"))
        if away_from(anchor, held is None):
            candidates.append((kf.T_robot_ee.to_se3(), "the demonstrated waiting pose"))
        return _distinct(candidates)

    def _toward_arm(self, side: Side, p_robot: np.ndarray) -> np.ndarray | None:
        """The horizontal unit vector from ``p_robot`` (3,) [m] to ``side``'s EE now, or None where it is above it."""
        d = self.kin.forward(self.loop.state.arm[side], str(side)).translation - p_robot
        d[2] = 0.0
        n = float(np.linalg.norm(d))
        return d / n if n > 1e-3 else None

    def _headed(self, schedule: Schedule, side: Side, i: int, held: tuple[str, SE3] | None, T_centric: SE3) -> SE3:
        """A carry waypoint's target moved over toward the carry's destination (``held_targets``)."""
        headed = carry_destination(schedule.anchors[side], schedule.keyframes[side], i) if held else None
        T_destination = self.loop.state.estimate.poses.get(headed[0]) if headed else None
        if headed is None or T_destination is None:
            return T_centric
        return toward_destination(T_centric, held, schedule.keyframes[side][i], T_destination, *headed)

    def _options(self, schedule: Schedule, side: Side, i: int, attempt: AttemptState,
                 T_object: SE3) -> list[_Option]:
        """Every EE target for keyframe i, in order of preference: per spin about a round object, its candidates."""
        out = []
        for spin in self._spins((side, schedule.anchors[side][i].object or ""), attempt):
            T_spun = T_object @ SE3.from_rpy_xyz((0.0, 0.0, spin), (0.0, 0.0, 0.0))
            out += [_Option(T, note, spin) for T, note in self._candidates(schedule, side, i, attempt, T_spun)]
        return out

    def _choose(self, options: list[_Option], side: Side, q0: np.ndarray) -> tuple[_Chosen | None, list[IKResult]]:
        """The first option whose IK converges clear of the body, else the first that converges (or None).

        Options that converge only into the body (``branches.ClearArmIK``) are passed over for a later clear one,
        for at most ``CLEAR_SEARCH_LIMIT`` of them: commanded into the torso, the G1's right arm stopped 5-6 cm short
        of a Hand Over meeting point (its shoulder-yaw link 3.5 cm deep by the coal model), where the held cup
        turned about its axis gives other wrist poses. Returns the choice and every IK result tried.
        """
        tried: list[IKResult] = []
        fallback: _Chosen | None = None
        passed = 0
        for option in options:
            result = self.ik.solve(option.T_robot_ee, side, q0)
            tried.append(result.ik)
            if not result.ik.success:
                continue
            if result.clear:
                return _Chosen(option, result), tried
            fallback = fallback or _Chosen(option, result)
            passed += 1
            if passed >= CLEAR_SEARCH_LIMIT:
                break
        return fallback, tried

    def _log_choice(self, chosen: _Chosen, side: Side, i: int, step: str, key: tuple[Side, str],
                    attempt: AttemptState) -> None:
        """Log what the chosen option gave up, its other IK branch or its contact, and a changed spin."""
        log = functools.partial(self.loop.log.event, self.loop.t_s, "manipulation")
        if chosen.option.note:
            log(f"{side} keyframe {i} ({step}): first choice out of reach, took {chosen.option.note}")
        if chosen.result.other_branch:
            log(f"{side} arm: another IK branch, the first one collided with the body")
        elif not chosen.result.clear:
            log(f"{side} keyframe {i} ({step}): no IK solution clear of the body")
        spin = chosen.option.spin
        if spin is not None and spin != attempt.spins.get(key, 0.0):
            attempt.spins[key] = spin
            log(f"{side} grasps {key[1]} turned {np.rad2deg(spin):.0f} deg about its axis (keyframe {i} reachable)")

    def unspun(self, name: str, T_robot_object: SE3, kf: Keyframe) -> SE3:
        """A round object's estimate turned to the spin it had at keyframe ``kf`` (``ReferencePoses.unspun``)."""
        return self.poses.unspun(name, T_robot_object, kf)


def _distinct(candidates: list[tuple[SE3, str]]) -> list[tuple[SE3, str]]:
    """``candidates`` without repeats of the same object (the held-object target is often the wrist target)."""
    out: list[tuple[SE3, str]] = []
    for T, note in candidates:
        if all(T is not other for other, _ in out):
            out.append((T, note))
    return out


def _previous(solved: dict[int, np.ndarray], i: int, waited: dict[int, np.ndarray] | None = None) -> np.ndarray | None:
    """The solution of the keyframe before ``i`` (its wait, where the arm was held there), or None."""
    earlier = [j for j in solved if j < i]
    if not earlier:
        return None
    j = max(earlier)
    return (waited or {}).get(j, solved[j])


__all__ = ["AWAY_M", "SPIN_TRIES_DEG", "KeyframeTargets"]
