"""The keyframe verifier: success / failure / uncertain after every manipulation keyframe.

The paper uses a VLM (Qwen) comparing the current egocentric view with the demonstration; :class:`Verifier` is
the interface such a client implements. The built-in :class:`GeometricVerifier` compares perceived object
poses with the demonstrated object-to-EE relation: an object the hand carries at this keyframe must sit
where the demonstration had it relative to the EE; an object at rest must still be where it was grounded.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Protocol

from praxis_cli.geometry import SE3, Side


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
    """

    side: Side
    object: str
    carried: bool
    T_ee_object: SE3
    T_robot_object: SE3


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
    """

    t_s: float
    step: str
    keyframe: int
    expectations: tuple[Expectation, ...]
    T_robot_ee: Mapping[Side, SE3]
    perceived: Mapping[str, SE3]
    ages_s: Mapping[str, float]


@dataclass(frozen=True)
class Decision:
    """A verdict with its reason (one line, numbers included)."""

    verdict: Verdict
    reason: str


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
        rest_ok_m: An object at rest within this of its grounded position: success [m].
        rest_fail_m: ... beyond this: failure [m].
        max_age_s: Older perception is uncertain [s].
    """

    carry_ok_m: float = 0.05
    carry_fail_m: float = 0.10
    rest_ok_m: float = 0.04
    rest_fail_m: float = 0.08
    max_age_s: float = 0.5

    def as_dict(self) -> dict[str, object]:
        """The parameters as a JSON-ready dict."""
        return asdict(self)


class GeometricVerifier:
    """Built-in verifier from perceived object poses (see the module docstring)."""

    def __init__(self, config: GeometricVerifierConfig = GeometricVerifierConfig()) -> None:
        self.config = config

    def verify(self, query: VerifierQuery) -> Decision:
        """The worst verdict over the keyframe's expectations (failure > uncertain > success)."""
        decisions = [self._check(query, e) for e in query.expectations]
        for verdict in (Verdict.FAILURE, Verdict.UNCERTAIN):
            worst = [d for d in decisions if d.verdict is verdict]
            if worst:
                return worst[0]
        return Decision(Verdict.SUCCESS, "; ".join(d.reason for d in decisions) or "nothing to check")

    def _check(self, query: VerifierQuery, e: Expectation) -> Decision:
        c = self.config
        if e.object not in query.perceived or query.ages_s.get(e.object, float("inf")) > c.max_age_s:
            return Decision(Verdict.UNCERTAIN, f"{e.object} not perceived recently")
        T_now = query.perceived[e.object]
        if e.carried:
            expected = query.T_robot_ee[e.side] @ e.T_ee_object
            ok, fail, what = c.carry_ok_m, c.carry_fail_m, f"{e.object} in {e.side} hand"
        else:
            expected = e.T_robot_object
            ok, fail, what = c.rest_ok_m, c.rest_fail_m, f"{e.object} at rest"
        error, _ = T_now.distance_to(expected)
        verdict = Verdict.SUCCESS if error <= ok else Verdict.FAILURE if error > fail else Verdict.UNCERTAIN
        return Decision(verdict, f"{what}: {1000 * error:.0f} mm from expected (ok <= {1000 * ok:.0f} mm)")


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
    "GeometricVerifier",
    "GeometricVerifierConfig",
    "Verdict",
    "Verifier",
    "VerifierQuery",
]
