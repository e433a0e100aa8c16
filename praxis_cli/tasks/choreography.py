"""A small builder for scripted demonstrations: per-hand cursors on one clock, steps, events, joint tracks.

Motion primitives follow human timing at ``speed = 1``: reach ~1.5 s, close or open the fingers 0.5 s,
carry 1.5-2 s. ``speed`` divides every duration. Grasp poses come from ``ObjectDef.grasps`` composed with
the object's current pose, so a script built on any layout puts the wrist where the object is.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import SE3, Side
from praxis_cli.tasks.demo import DemoEvent, DemoRide, DemoScript, HandWaypoint
from praxis_cli.tasks.presets import OPEN

REACH_S = 1.5
GRASP_S = 0.5
CARRY_S = 1.8
PAUSE_S = 0.4


@dataclass
class _Hand:
    """A hand's waypoints so far (the last one is its current state)."""

    waypoints: list[HandWaypoint]

    @property
    def last(self) -> HandWaypoint:
        return self.waypoints[-1]


@dataclass
class Choreography:
    """Mutable builder of one ``DemoScript`` (used inside one ``demo_script`` call, never shared).

    Attributes:
        task: task name.
        speed: motion speed factor (> 0); 2 halves every duration.
    """

    task: str
    speed: float
    hands: dict[Side, _Hand] = field(default_factory=dict)
    events: list[DemoEvent] = field(default_factory=list)
    steps: list[tuple[float, float, str]] = field(default_factory=list)
    tracks: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    rides: list[DemoRide] = field(default_factory=list)
    _step_start: float | None = None

    def __post_init__(self) -> None:
        if not self.speed > 0.0:
            raise InvalidInputError(f"speed is {self.speed}, expected a positive factor")

    def start(self, side: Side, T_robot_wrist: SE3, fingers: tuple[float, ...] = OPEN) -> None:
        """Put a hand in the demonstration at time 0."""
        self.hands[side] = _Hand([HandWaypoint(0.0, T_robot_wrist, fingers, None)])

    def now(self, side: Side | None = None) -> float:
        """The time a hand (or, with None, the latest hand) has been scripted up to [s]."""
        if side is not None:
            return self.hands[side].last.t_s
        return max(h.last.t_s for h in self.hands.values())

    def move(
        self, side: Side, T_robot_wrist: SE3, seconds: float, fingers: tuple[float, ...] | None = None
    ) -> None:
        """Move a hand to a pose in ``seconds / speed`` [s], keeping what it holds."""
        last = self.hands[side].last
        t = last.t_s + seconds / self.speed
        angles = last.finger_angles_deg if fingers is None else fingers
        self.hands[side].waypoints.append(HandWaypoint(t, T_robot_wrist, angles, last.holding))

    def wait(self, side: Side, seconds: float) -> None:
        """Keep a hand still for ``seconds / speed`` [s]."""
        self.move(side, self.hands[side].last.T_robot_wrist, seconds)

    def wait_until(self, side: Side, t_s: float) -> None:
        """Keep a hand still until time ``t_s`` [s] (no-op if it is already later)."""
        last = self.hands[side].last
        if t_s > last.t_s:
            self.hands[side].waypoints.append(
                HandWaypoint(t_s, last.T_robot_wrist, last.finger_angles_deg, last.holding)
            )

    def sync(self) -> float:
        """Let every hand wait until the latest one; returns that time [s]."""
        t = self.now()
        for side in self.hands:
            self.wait_until(side, t)
        return t

    def grasp(self, side: Side, obj: str, fingers: tuple[float, ...], *, attach: bool = True) -> None:
        """Close the fingers in place; with ``attach`` the object is held from the end of the closure."""
        last = self.hands[side].last
        t = last.t_s + GRASP_S / self.speed
        holding = obj if attach else None
        self.hands[side].waypoints.append(HandWaypoint(t, last.T_robot_wrist, fingers, holding))
        self.events.append(DemoEvent(t, "contact", side, obj))

    def release(self, side: Side, obj: str, fingers: tuple[float, ...] = OPEN) -> None:
        """Open the fingers in place; the object is let go at the end of the opening."""
        last = self.hands[side].last
        t = last.t_s + GRASP_S / self.speed
        self.hands[side].waypoints.append(HandWaypoint(t, last.T_robot_wrist, fingers, None))
        self.events.append(DemoEvent(t, "release", side, obj))

    def drive(self, joint: str, value: float, t_start: float | None = None) -> None:
        """Add a joint-track sample: the joint reaches ``value`` at the latest hand's time."""
        track = self.tracks.setdefault(joint, [])
        if t_start is not None and (not track or track[-1][0] < t_start):
            track.append((t_start, track[-1][1] if track else 0.0))
        track.append((self.now(), value))

    def begin(self, name: str) -> None:
        """Start a step at the current (synchronised) time."""
        self._step_start = self.sync()

    def end(self, name: str) -> None:
        """End the step begun last at the current (synchronised) time."""
        assert self._step_start is not None, "end() without begin()"
        self.steps.append((self._step_start, self.sync(), name))
        self._step_start = None

    def build(self, tail_s: float = 1.0) -> DemoScript:
        """The finished script, every hand resting ``tail_s / speed`` [s] after the last step."""
        end = self.sync() + tail_s / self.speed
        for side in self.hands:
            self.wait_until(side, end)
        return DemoScript(
            task=self.task,
            duration_s=end,
            hands={s: tuple(h.waypoints) for s, h in self.hands.items()},
            joint_tracks={j: tuple(v) for j, v in self.tracks.items()},
            events=tuple(sorted(self.events, key=lambda e: e.t_s)),
            steps=tuple(self.steps),
            rides=tuple(self.rides),
        )


def hand_off(ch: Choreography, side: Side, obj: str) -> None:
    """Let go of an object without moving, over one grasp time, fingers still closed (for a handover)."""
    last = ch.hands[side].last
    t = last.t_s + GRASP_S / ch.speed
    ch.hands[side].waypoints.append(HandWaypoint(t, last.T_robot_wrist, last.finger_angles_deg, None))
    ch.events.append(DemoEvent(t, "release", side, obj))


def back_off(T_robot_wrist: SE3, distance_m: float = 0.10, lift_m: float = 0.06) -> SE3:
    """The pre-grasp pose: ``distance_m`` [m] back along the palm normal and ``lift_m`` [m] up."""
    return _moved_back(T_robot_wrist, 2, distance_m, lift_m)


def slid_back(T_robot_wrist: SE3, distance_m: float = 0.08, lift_m: float = 0.02) -> SE3:
    """The pose ``distance_m`` [m] back along the fingers (toward the wrist) and ``lift_m`` [m] up."""
    return _moved_back(T_robot_wrist, 0, distance_m, lift_m)


def _moved_back(T_robot_wrist: SE3, axis: int, distance_m: float, lift_m: float) -> SE3:
    """The same rotation, ``distance_m`` [m] against the wrist frame's ``axis`` column and ``lift_m`` [m] up."""
    direction = T_robot_wrist.rotation.as_matrix()[:, axis]
    offset = -distance_m * direction + (0.0, 0.0, lift_m)
    return SE3.from_rotation_translation(T_robot_wrist.rotation, T_robot_wrist.translation + offset)


def lifted(T: SE3, dz_m: float) -> SE3:
    """The same pose ``dz_m`` [m] higher (robot z)."""
    return SE3.from_rotation_translation(T.rotation, T.translation + (0.0, 0.0, dz_m))


def reach_and_grasp(
    ch: Choreography,
    side: Side,
    obj: str,
    T_robot_grasp: SE3,
    fingers: tuple[float, ...],
    *,
    attach: bool = True,
    approach_m: tuple[float, float] = (0.10, 0.06),
) -> None:
    """Approach (pre-grasp, then the grasp pose with a short settle) and close the fingers.

    ``approach_m``: the pre-grasp's distance back along the palm normal and its lift [m] (``back_off``).
    """
    from praxis_cli.tasks.presets import PREGRASP

    ch.move(side, back_off(T_robot_grasp, *approach_m), REACH_S, PREGRASP)
    ch.move(side, T_robot_grasp, 0.8)
    ch.wait(side, 0.2)
    ch.grasp(side, obj, fingers, attach=attach)


def retreat(ch: Choreography, side: Side, obj: str | None, rest: SE3, *, along_fingers: bool = False) -> None:
    """Open the hand (releasing ``obj`` unless None), back off, go to ``rest``.

    The hand backs off along the palm normal, or with ``along_fingers`` back toward the wrist (``slid_back``):
    the way out of a side wrap whose thumb reaches around behind the object.
    """
    if obj is None:
        ch.move(side, ch.hands[side].last.T_robot_wrist, GRASP_S, OPEN)
    else:
        ch.release(side, obj)
    T_open = ch.hands[side].last.T_robot_wrist
    ch.move(side, slid_back(T_open) if along_fingers else back_off(T_open), 0.7)
    ch.move(side, rest, REACH_S)
