"""The keyframe verifier: success / failure / uncertain after every manipulation keyframe.

The paper uses a VLM (Qwen) comparing the current egocentric view with the demonstration; :class:`Verifier` is
the interface such a client implements. The built-in :class:`GeometricVerifier` compares perceived object
poses with the demonstrated object-to-EE relation: an object the hand carries at this keyframe must sit
where the demonstration had it relative to the EE; an object at rest must still be where it was grounded;
and every object no hand holds, or that the demonstration carries upright, must stand as the demonstration had
it by then, the keyframe's or not. An object the hand should carry but the camera does not see is judged by the
hand: held by fewer than ``min_grip_contacts`` fingertips, it is not in the hand; held, it is where the hold
puts it.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from typing import Protocol

import numpy as np

from praxis_cli.geometry import SE3, Side

FALLEN_RAD = float(np.deg2rad(45.0))
"""An object whose z axis lies this far from the attitude the demonstration had it in has fallen over [rad]."""


class Verdict(enum.Enum):
    """The paper's psi in {1, 0, uncertain}."""

    SUCCESS = "success"
    FAILURE = "failure"
    UNCERTAIN = "uncertain"


@dataclass(frozen=True)
class Expectation:
    """What the demonstration says about one object at a keyframe of one arm.

    Attributes:
        side: The arm.
        object: The reference object.
        carried: Whether the hand holds it here.
        T_ee_object: Demonstrated object pose in the EE frame (checked when carried).
        T_robot_object: Where the object was grounded (checked when at rest).
        up_robot: (3,) the object's z axis in the demonstration at this keyframe (robot frame, z up), or None:
            a carried object's tilt is checked against it (the demonstrated cup is upright, a pouring bottle
            tilted), else against where the grasp holds it.
    """

    side: Side
    object: str
    carried: bool
    T_ee_object: SE3
    T_robot_object: SE3
    up_robot: np.ndarray | None = None


@dataclass(frozen=True)
class VerifierQuery:
    """Everything a verifier gets at one keyframe.

    Attributes:
        t_s: Time [s].
        step: Task step name.
        keyframe: Index of the keyframe (knot) in the skill's schedule.
        expectations: Per-arm expectations at this keyframe.
        T_robot_ee: Side -> current EE pose from the measured joints.
        perceived: Object name -> perceived ``T_robot_object`` now.
        ages_s: Object name -> age of that perception [s].
        contacts: Side -> fingertips of that hand in contact now (normal force over the tactile regulator's
            tau_n); empty where no tactile sensing is used.
        standing: Object -> its z axis (3,) as the demonstration had it by now (robot frame), for every object
            no hand holds and every one held upright: one lying farther than ``rest_fail_rad`` from it (as
            perceived, or where its hand's hold puts it while unseen) has fallen over, whichever arm's keyframe
            this is.
        held: Object -> where its hand's hold puts it now (robot frame), for every object in a hand.
    """

    t_s: float
    step: str
    keyframe: int
    expectations: tuple[Expectation, ...]
    T_robot_ee: Mapping[Side, SE3]
    perceived: Mapping[str, SE3]
    ages_s: Mapping[str, float]
    contacts: Mapping[Side, int] = field(default_factory=dict)
    standing: Mapping[str, np.ndarray] = field(default_factory=dict)
    held: Mapping[str, SE3] = field(default_factory=dict)


@dataclass(frozen=True)
class Decision:
    """A verdict with its reason (one line, numbers included).

    ``advanced``: a success only because the checks stayed uncertain (the runner advanced after its last look).
    """

    verdict: Verdict
    reason: str
    advanced: bool = False


class Verifier(Protocol):
    """Judges the outcome of a manipulation keyframe."""

    def verify(self, query: VerifierQuery) -> Decision:
        """The decision for this keyframe."""
        ...


@dataclass(frozen=True)
class GeometricVerifierConfig:
    """Tolerances of the built-in verifier.

    Attributes:
        carry_ok_m: A carried object within this of its demonstrated EE-relative position: success [m].
        carry_fail_m: ... beyond this: failure (in between: uncertain) [m].
        carry_ok_rad: A carried object's z axis within this of the demonstrated one (or, without it, of where
            the grasp holds it): success [rad] (a cup tipping in the hand; its spin about its own axis is not
            checked).
        carry_fail_rad: ... by more than this: failure [rad].
        rest_ok_m: An object at rest within this of its grounded position: success [m].
        rest_fail_m: ... beyond this: failure [m].
        rest_fail_rad: An object at rest whose z axis lies more than this from the demonstrated one (or, without
            it, from its grounded pose): failure, however near (Hand Over's cup lying on the tray 15-31 mm from
            where it was put passed as "at rest" in 5 of 33 layouts; a keyframe grounded after the fall had the
            lying cup as its reference) [rad].
        max_age_s: Older perception is uncertain [s].
        min_grip_contacts: A carried object not perceived recently is uncertain while its hand touches something
            with at least this many fingertips (the regulator's M), else a failure: with camera perception
            Hand Over's cup, dropped at the hand-over onto the floor, was "not perceived recently" at every later
            keyframe and the run advanced through all of them as a success (layout 2, session 21).
    """

    carry_ok_m: float = 0.05
    carry_fail_m: float = 0.10
    carry_ok_rad: float = float(np.deg2rad(15.0))
    carry_fail_rad: float = float(np.deg2rad(30.0))
    rest_ok_m: float = 0.04
    rest_fail_m: float = 0.08
    rest_fail_rad: float = FALLEN_RAD
    max_age_s: float = 0.5
    min_grip_contacts: int = 2

    def as_dict(self) -> dict[str, object]:
        """The parameters as a JSON-ready dict."""
        return asdict(self)


class GeometricVerifier:
    """Built-in verifier from perceived object poses (see the module docstring)."""

    def __init__(self, config: GeometricVerifierConfig = GeometricVerifierConfig()) -> None:
        self.config = config

    def verify(self, query: VerifierQuery) -> Decision:
        """The worst verdict over the keyframe's expectations (failure > uncertain > success)."""
        decisions = [self._check(query, e) for e in query.expectations] + self._fallen(query)
        for verdict in (Verdict.FAILURE, Verdict.UNCERTAIN):
            worst = [d for d in decisions if d.verdict is verdict]
            if worst:
                return worst[0]
        return Decision(Verdict.SUCCESS, "; ".join(d.reason for d in decisions) or "nothing to check")

    def _fallen(self, query: VerifierQuery) -> list[Decision]:
        """A failure for each object of ``query.standing`` that lies over, as perceived or as held while unseen.

        Pour Water's bottle, knocked by the right hand's exit after its last keyframe, fell over while the left
        placed the cup; only the left's keyframes followed, whose object is the cup, and the run passed with the
        bottle lying (layouts 8 and 21 of 33, oracle perception, session 22). With camera perception Hand
        Over's left turned the unseen cup 59-77 deg in the hand on the way onto the tray, whose keyframes check
        the tray, and the run passed with the cup lying (layout 7).
        """
        out = []
        for name, up in query.standing.items():
            fresh = name in query.perceived and query.ages_s.get(name, float("inf")) <= self.config.max_age_s
            T_now = query.perceived[name] if fresh else query.held.get(name)
            if T_now is None:
                continue
            tilt, limit = _axis_angle(T_now, np.asarray(up, float)), self.config.rest_fail_rad
            if tilt > limit:
                how = "" if fresh else " where its hand's hold puts it"
                out.append(Decision(Verdict.FAILURE, f"{name} fallen over{how}: {np.rad2deg(tilt):.0f} deg from how "
                                                     f"it stood (fails > {np.rad2deg(limit):.0f} deg)"))
        return out

    def _unseen(self, query: VerifierQuery, e: Expectation) -> Decision:
        """An object not perceived recently: uncertain, or a failure where its hand holds nothing or tips it.

        A carried object its hand touches with ``min_grip_contacts`` fingertips is where the hold puts it, as far
        as the hand can tell; tipped there more than ``carry_fail_rad`` from the demonstrated attitude, it fails.
        With camera perception Hand Over's left, taking the wrist's demonstrated path onto the tray (its upright
        targets out of reach), turned the cup 59-77 deg in the hand with its marker out of view, and the run
        advanced through every later keyframe "after 3 uncertain checks" with the cup lying (layout 7,
        session 22).
        """
        c = self.config
        touching = query.contacts.get(e.side)
        if not e.carried or touching is None:
            return Decision(Verdict.UNCERTAIN, f"{e.object} not perceived recently")
        if touching < c.min_grip_contacts:
            return Decision(Verdict.FAILURE, f"{e.object} not perceived recently and not in the {e.side} hand: "
                                             f"{touching} fingertips in contact (a hold needs >= "
                                             f"{c.min_grip_contacts})")
        held = query.T_robot_ee[e.side] @ e.T_ee_object
        turn = _axis_angle(held, _up(e, held))
        if turn > c.carry_fail_rad:
            return Decision(Verdict.FAILURE, f"{e.object} not perceived recently; where the {e.side} hand's hold puts "
                                             f"it, {np.rad2deg(turn):.0f} deg over (fails > "
                                             f"{np.rad2deg(c.carry_fail_rad):.0f} deg)")
        return Decision(Verdict.UNCERTAIN, f"{e.object} not perceived recently")

    def _check(self, query: VerifierQuery, e: Expectation) -> Decision:
        c = self.config
        if e.object not in query.perceived or query.ages_s.get(e.object, float("inf")) > c.max_age_s:
            return self._unseen(query, e)
        T_now = query.perceived[e.object]
        if e.carried:
            return self._check_carried(query, e, T_now)
        error, _ = T_now.distance_to(e.T_robot_object)
        tilt = _axis_angle(T_now, _up(e, e.T_robot_object))  # the grounded pose may be after a fall
        if tilt > c.rest_fail_rad:
            return Decision(Verdict.FAILURE, f"{e.object} at rest: {np.rad2deg(tilt):.0f} deg over from expected "
                                             f"(fails > {np.rad2deg(c.rest_fail_rad):.0f} deg)")
        verdict = _grade(error, c.rest_ok_m, c.rest_fail_m)
        ok_mm = 1000 * c.rest_ok_m
        return Decision(verdict, f"{e.object} at rest: {1000 * error:.0f} mm from expected (ok <= {ok_mm:.0f} mm)")

    def _check_carried(self, query: VerifierQuery, e: Expectation, T_now: SE3) -> Decision:
        """A carried object must follow the hand, upright as grasped, and must not have stayed where it rested.

        Left behind: the hand moved away from the resting pose but the object is still within ``rest_ok_m`` of
        it, nearer to it than to the hand's pose (a 6 cm lift alone would only be "uncertain" by distance).
        """
        c = self.config
        expected = query.T_robot_ee[e.side] @ e.T_ee_object
        error, _ = T_now.distance_to(expected)
        turn = _axis_angle(T_now, _up(e, expected))
        what = f"{e.object} in {e.side} hand"
        from_rest = T_now.distance_to(e.T_robot_object)[0]
        hand_moved = expected.distance_to(e.T_robot_object)[0] > c.carry_ok_m
        if hand_moved and from_rest < error and from_rest <= c.rest_ok_m:
            return Decision(Verdict.FAILURE, f"{what}: left at its resting pose, {1000 * error:.0f} mm from the hand's")
        verdict = _worst(_grade(error, c.carry_ok_m, c.carry_fail_m), _grade(turn, c.carry_ok_rad, c.carry_fail_rad))
        return Decision(verdict, f"{what}: {1000 * error:.0f} mm / {np.rad2deg(turn):.0f} deg from expected "
                                 f"(ok <= {1000 * c.carry_ok_m:.0f} mm / {np.rad2deg(c.carry_ok_rad):.0f} deg)")


def _up(e: Expectation, T_fallback: SE3) -> np.ndarray:
    """The z axis (3,) an object of ``e`` should have: the demonstrated one, else ``T_fallback``'s."""
    return T_fallback.rotation.as_matrix()[:, 2] if e.up_robot is None else np.asarray(e.up_robot, float)


def _axis_angle(a: SE3, up: np.ndarray) -> float:
    """Angle between the z axis of ``a`` and the unit vector ``up`` [rad].

    The tilt of an object about any horizontal axis, blind to its spin about its own axis (a cup or bottle
    turning in the hand).
    """
    za = a.rotation.as_matrix()[:, 2]
    return float(np.arccos(np.clip(za @ (up / np.linalg.norm(up)), -1.0, 1.0)))


def _grade(error: float, ok: float, fail: float) -> Verdict:
    return Verdict.SUCCESS if error <= ok else Verdict.FAILURE if error > fail else Verdict.UNCERTAIN


def _worst(a: Verdict, b: Verdict) -> Verdict:
    for verdict in (Verdict.FAILURE, Verdict.UNCERTAIN):
        if verdict in (a, b):
            return verdict
    return Verdict.SUCCESS


class AlwaysSucceeds:
    """A verifier that accepts every keyframe (open-loop execution)."""

    def verify(self, query: VerifierQuery) -> Decision:
        """Success."""
        del query
        return Decision(Verdict.SUCCESS, "not verified")


__all__ = [
    "AlwaysSucceeds",
    "Decision",
    "Expectation",
    "FALLEN_RAD",
    "GeometricVerifier",
    "GeometricVerifierConfig",
    "Verdict",
    "Verifier",
    "VerifierQuery",
]
