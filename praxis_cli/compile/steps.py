"""Segment the keyframes of both arms into the task template's steps.

The steps tile the recording in the template's order; boundaries lie at keyframe times (a keyframe on a
boundary opens the next step). Dynamic programming picks the boundaries that maximise a sum over steps of:

- events: +2 for each event the step's verb implies, by an arm the step names (``pick``/``lift``/``pull``
  a contact, ``place``/``push`` a release, ``hand over`` a contact and a release, ``press`` a closure
  increase and ``release`` a closure decrease, each wholly inside the step); +1 for any other contact or
  release of a named arm inside, -1 for one of an arm the step does not name;
- anchors, where a step of these verbs begins or ends (within ``anchor_tol_s``), each counted once per
  step end, the best one: a named arm starting to move (start, 1) or coming to rest (end, 1); a pick
  ends after the lift, the first keyframe of its arm ``lift_s`` after the contact (1.5; not when a
  press follows: then the pick carries the object to where it is pressed); a place begins with the
  approach, the last keyframe of its arm ``lift_s`` before the hand starts to open (1); a press begins
  where its joint starts to close (1) and ends at the first keyframe ``lift_s`` after it closed (1.5); a
  button release begins where the joint starts to open (1) and ends when the arm next starts to move
  (1.5); a pour begins where a rotation starts (1) and ends with the last rotation
  while its arm holds the object (1.5).

So a pick step ends at its hand's lift after the grasp closure, a transport step at the next arm's
motion onset, a place step after its release when the hand has withdrawn.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from praxis_cli.compile.signals import threshold_crossings

ARM_SIDES = {"L": ("left",), "R": ("right",), "both": ("left", "right")}
_VERBS = ("hand over", "pick", "lift", "pull", "place", "push", "press", "release", "pour")
_EXPECT = {"pick": ("contact",), "lift": ("contact",), "pull": ("contact",), "place": ("release",),
           "push": ("release",), "hand over": ("contact", "release"), "press": ("closing",),
           "release": ("opening",), "pour": ()}


@dataclass(frozen=True)
class StepKeyframe:
    """What segmentation needs of one keyframe: its arm, time [s] and kind."""

    side: str
    t_s: float
    kind: str


@dataclass(frozen=True)
class SegmentOptions:
    """Thresholds of step segmentation.

    Attributes:
        motion_threshold: Smoothed twist magnitude separating rest from motion [m/s].
        rotation_threshold: Smoothed angular speed separating a rotation from none [rad/s].
        anchor_tol_s: Largest distance of a boundary from an anchor that still counts [s].
        lift_s: Shortest lift after a grasp, and approach before a release [s].
        min_step_s: Shortest step [s] (when the recording is long enough for all of them).
    """

    motion_threshold: float = 0.03
    rotation_threshold: float = 0.3
    anchor_tol_s: float = 0.15
    lift_s: float = 0.3
    min_step_s: float = 0.5


@dataclass(frozen=True)
class ArmActivity:
    """One arm's motion and hand signals for segmentation.

    Attributes:
        t_s: (N,) sample times [s].
        magnitude: (N,) smoothed twist magnitude [m/s].
        angular: (N,) smoothed angular speed [rad/s] (None: no rotation anchors).
        stretches: (t_start, t_end, change) of each closure change [s, s, 0..1].
    """

    t_s: np.ndarray
    magnitude: np.ndarray
    angular: np.ndarray | None = None
    stretches: tuple[tuple[float, float, float], ...] = field(default_factory=tuple)

    def onsets_and_stops(self, threshold: float) -> tuple[np.ndarray, np.ndarray]:
        """Times [s] where the arm starts to move and where it comes to rest."""
        rising, falling = threshold_crossings(self.magnitude, threshold)
        return self.t_s[rising], self.t_s[np.maximum(falling - 1, 0)]

    def rotations(self, threshold: float) -> list[tuple[float, float]]:
        """(start, end) [s] of each stretch of rotation faster than ``threshold`` [rad/s]."""
        if self.angular is None or len(self.t_s) == 0:
            return []
        rising, falling = threshold_crossings(self.angular, threshold)
        starts = [0, *rising] if self.angular[0] >= threshold else list(rising)
        ends = [*falling, len(self.t_s)] if self.angular[-1] >= threshold else list(falling)
        return [(float(self.t_s[a]), float(self.t_s[b - 1])) for a, b in zip(starts, ends, strict=False)]


def verb(name: str) -> str | None:
    """The verb of a step name that segmentation knows (``pick``, ``hand over``, ...), or None."""
    lower = name.lower()
    return next((v for v in _VERBS if lower.startswith(v)), None)


@dataclass(frozen=True)
class _Anchors:
    """Where one step may begin or end: (time [s], weight) pairs."""

    start: tuple[tuple[float, float], ...]
    end: tuple[tuple[float, float], ...]


def _kf_times(keyframes: Sequence[StepKeyframe], side: str, kinds: tuple[str, ...] | None = None) -> np.ndarray:
    return np.sort([k.t_s for k in keyframes if k.side == side and (kinds is None or k.kind in kinds)])


def _lift_ends(times: np.ndarray, contacts: np.ndarray, lift_s: float) -> list[float]:
    return [float(times[times >= c + lift_s][0]) for c in contacts if np.any(times >= c + lift_s)]


def _approach_starts(times: np.ndarray, releases: np.ndarray, act: ArmActivity, lift_s: float) -> list[float]:
    out = []
    for r in releases:
        opening = [a for a, b, c in act.stretches if c < 0 and abs(b - r) <= 0.2]
        t_open = min(opening) if opening else r
        before = times[times <= t_open - lift_s]
        if len(before):
            out.append(float(before[-1]))
    return out


def _pour_anchors(act: ArmActivity, contacts: np.ndarray, releases: np.ndarray,
                  options: SegmentOptions) -> tuple[list[float], list[float]]:
    """Rotation starts, and the last rotation end, while the arm holds something (contact to release)."""
    starts, ends = [], []
    for c in contacts:
        later = releases[releases > c]
        r = later[0] if len(later) else np.inf
        held = [(a, b) for a, b in act.rotations(options.rotation_threshold) if c < b and a < r]
        starts += [a for a, _ in held]
        ends += [b for _, b in held][-1:]
    return starts, ends


def step_anchors(steps: Sequence[tuple[str, str]], k: int, keyframes: Sequence[StepKeyframe],
                 activity: Mapping[str, ArmActivity], options: SegmentOptions) -> _Anchors:
    """The anchors of step ``k`` (see the module docstring)."""
    name, arm = steps[k]
    v = verb(name)
    following = verb(steps[k + 1][0]) if k + 1 < len(steps) else None
    start: list[tuple[float, float]] = []
    end: list[tuple[float, float]] = []
    for side in ARM_SIDES[arm]:
        act = activity.get(side)
        if act is None:
            continue
        onsets, stops = act.onsets_and_stops(options.motion_threshold)
        start += [(float(t), 1.0) for t in onsets]
        end += [(float(t), 1.0) for t in stops]
        times = _kf_times(keyframes, side)
        contacts, releases = _kf_times(keyframes, side, ("contact",)), _kf_times(keyframes, side, ("release",))
        if v in ("pick", "lift", "pull") and following not in ("press", "release"):
            end += [(t, 1.5) for t in _lift_ends(times, contacts, options.lift_s)]
        if v in ("place", "push"):
            start += [(t, 1.0) for t in _approach_starts(times, releases, act, options.lift_s)]
        if v == "press":
            start += [(a, 1.0) for a, _, c in act.stretches if c > 0]
            end += [(t, 1.5) for t in _lift_ends(times, np.array([b for _, b, c in act.stretches if c > 0]),
                                                  options.lift_s)]
        if v == "release":
            start += [(a, 1.0) for a, _, c in act.stretches if c < 0]
            end += [(float(onsets[onsets >= b][0]), 1.5) for _, b, c in act.stretches
                    if c < 0 and np.any(onsets >= b)]
        if v == "pour":
            starts, ends = _pour_anchors(act, contacts, releases, options)
            start += [(t, 1.0) for t in starts]
            end += [(t, 1.5) for t in ends]
    return _Anchors(tuple(start), tuple(end))


def _anchor_bonus(t: float, anchors: tuple[tuple[float, float], ...], tol: float) -> float:
    return max((w for a, w in anchors if abs(a - t) <= tol), default=0.0)


@dataclass(frozen=True)
class _Tables:
    """Prefix tables over the boundary grid."""

    grid: np.ndarray
    counts: Mapping[tuple[str, str], np.ndarray]  # (side, contact|release) -> (m,) events before grid[j]
    activity: Mapping[str, ArmActivity]


def _tables(grid: np.ndarray, keyframes: Sequence[StepKeyframe], activity: Mapping[str, ArmActivity]) -> _Tables:
    counts = {}
    for side in ("left", "right"):
        for kind in ("contact", "release"):
            times = _kf_times(keyframes, side, (kind,))
            counts[(side, kind)] = np.searchsorted(times, grid - 1e-9, side="left")
    return _Tables(grid, counts, activity)


def _has_stretch(act: ArmActivity | None, a: float, b: float, closing: bool) -> bool:
    if act is None:
        return False
    return any(a - 1e-6 <= t0 and t1 <= b + 1e-6 and (c > 0) == closing for t0, t1, c in act.stretches)


def _segment_score(step: tuple[str, str], anchors: _Anchors, i: int, j: int, tables: _Tables,
                   options: SegmentOptions) -> float:
    """Score of the step over grid[i] .. grid[j] (see the module docstring)."""
    name, arm = step
    named = ARM_SIDES[arm]
    a, b = float(tables.grid[i]), float(tables.grid[j])
    inside = {key: int(c[j] - c[i]) for key, c in tables.counts.items()}
    score = float(sum(c if side in named else -c for (side, _), c in inside.items()))
    for kind in _EXPECT.get(verb(name) or "", ()):
        if kind in ("contact", "release"):
            found = any(inside[(side, kind)] > 0 for side in named)
        else:
            found = any(_has_stretch(tables.activity.get(side), a, b, kind == "closing") for side in named)
        score += 2.0 if found else 0.0
    score += _anchor_bonus(a, anchors.start, options.anchor_tol_s)
    return score + _anchor_bonus(b, anchors.end, options.anchor_tol_s)


def segment_steps(steps: Sequence[tuple[str, str]], keyframes: Sequence[StepKeyframe],
                  activity: Mapping[str, ArmActivity], t_end_s: float,
                  options: SegmentOptions = SegmentOptions()) -> tuple[float, ...]:
    """Start times [s] of each step after the first (len(steps) - 1), chosen by dynamic programming.

    Args:
        steps: (name, arm) of each template step, in order; arm is ``L``, ``R`` or ``both``.
        keyframes: Every keyframe of both arms.
        activity: side -> the arm's motion and hand signals.
        t_end_s: End of the recording [s].
        options: Thresholds.
    """
    n = len(steps)
    cands = sorted({round(k.t_s, 9) for k in keyframes if 0.0 < k.t_s < t_end_s})
    if n == 1:
        return ()
    if len(cands) < n - 1:
        return tuple(float(v) for v in np.linspace(0.0, t_end_s, n + 1)[1:-1])
    grid = np.array([0.0, *cands, t_end_s + 1e-6])
    tables = _tables(grid, keyframes, activity)
    anchors = [step_anchors(steps, k, keyframes, activity, options) for k in range(n)]
    return _best_boundaries(steps, anchors, tables, options)


def _best_boundaries(steps: Sequence[tuple[str, str]], anchors: Sequence[_Anchors], tables: _Tables,
                     options: SegmentOptions) -> tuple[float, ...]:
    n, m = len(steps), len(tables.grid)
    min_len = options.min_step_s if tables.grid[-1] >= n * options.min_step_s else 0.0
    best = np.full((n + 1, m), -np.inf)
    back = np.zeros((n + 1, m), dtype=int)
    best[0, 0] = 0.0
    for s in range(1, n + 1):
        for j in range(s, m) if s < n else [m - 1]:
            for i in range(s - 1, j):
                if best[s - 1, i] == -np.inf or tables.grid[j] - tables.grid[i] < min_len:
                    continue
                v = best[s - 1, i] + _segment_score(steps[s - 1], anchors[s - 1], i, j, tables, options)
                if v > best[s, j] + 1e-9:
                    best[s, j], back[s, j] = v, i
    bounds, j = [], m - 1
    for s in range(n, 1, -1):
        j = back[s, j]
        bounds.append(float(tables.grid[j]))
    return tuple(reversed(bounds))


def step_of(t_s: float, step_names: Sequence[str], starts: Sequence[float]) -> str:
    """The step a time [s] falls in, given the start times of steps 2..n."""
    return step_names[int(np.searchsorted(np.asarray(starts), t_s + 1e-9, side="right"))]
