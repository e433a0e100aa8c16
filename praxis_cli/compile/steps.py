"""Segment the keyframes of both arms into the task template's steps.

The steps tile the recording in the template's order; boundaries lie at keyframe times (a keyframe on a
boundary opens the next step). Boundaries are chosen by dynamic programming to maximise a score that sums,
per step:
- the motion energy (integral of the smoothed twist magnitude, as a fraction of that arm's total) of the
  arm(s) the step names, minus that of an arm it does not name;
- +1 for each contact or release of an arm the step names, -1 for one of an arm it does not name;
- +1 when a step named ``pick``/``lift``/``pull`` holds a contact of its arm, ``place``/``push`` a release,
  ``hand over`` a contact and a release, ``press``/``release`` a closure change (a button, not an object);
- +0.25 when the step starts at an interaction keyframe (contact, release, closure change).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

ARM_SIDES = {"L": ("left",), "R": ("right",), "both": ("left", "right")}
_INTERACTION = ("contact", "release", "closure_change")
_EXPECT = {"pick": ("contact",), "lift": ("contact",), "pull": ("contact",), "place": ("release",),
           "push": ("release",), "hand over": ("contact", "release"), "press": ("closure_change",),
           "release": ("closure_change",)}


@dataclass(frozen=True)
class StepKeyframe:
    """What segmentation needs of one keyframe: its arm, time [s] and kind."""

    side: str
    t_s: float
    kind: str


@dataclass(frozen=True)
class ArmActivity:
    """One arm's smoothed twist magnitude (N,) [m/s] at times (N,) [s]."""

    t_s: np.ndarray
    magnitude: np.ndarray

    def cumulative(self, times: np.ndarray) -> np.ndarray:
        """Fraction (M,) of the arm's total motion energy before each of ``times``."""
        if len(self.t_s) < 2:
            return np.zeros(len(times))
        energy = np.concatenate([[0.0], np.cumsum(0.5 * (self.magnitude[1:] + self.magnitude[:-1]) * np.diff(self.t_s))])
        total = energy[-1] if energy[-1] > 0 else 1.0
        return np.interp(times, self.t_s, energy) / total


def _expected(name: str) -> tuple[str, ...]:
    lower = name.lower()
    for verb in ("hand over", "pick", "lift", "pull", "place", "push", "press", "release"):
        if lower.startswith(verb):
            return _EXPECT[verb]
    return ()


@dataclass(frozen=True)
class _Tables:
    """Prefix tables over the boundary grid: motion-energy fractions and keyframe counts."""

    energy: Mapping[str, np.ndarray]  # side -> (m,) fraction of energy before grid[j]
    counts: Mapping[tuple[str, str], np.ndarray]  # (side, kind) -> (m,) keyframes before grid[j]
    opens_interaction: np.ndarray  # (m,) bool: an interaction keyframe lies at grid[j]


def _tables(grid: np.ndarray, keyframes: Sequence[StepKeyframe], activity: Mapping[str, ArmActivity]) -> _Tables:
    energy = {side: act.cumulative(grid) for side, act in activity.items()}
    counts = {}
    for side in ("left", "right"):
        for kind in ("contact", "release", "closure_change"):
            times = np.sort([k.t_s for k in keyframes if k.side == side and k.kind == kind])
            counts[(side, kind)] = np.searchsorted(times, grid - 1e-9, side="left")
    at = {round(k.t_s, 9) for k in keyframes if k.kind in _INTERACTION}
    return _Tables(energy, counts, np.array([round(float(g), 9) in at for g in grid]))


def _segment_score(step_name: str, arm: str, i: int, j: int, tables: _Tables) -> float:
    """Score of the step over grid[i] .. grid[j] (see the module docstring)."""
    named = ARM_SIDES[arm]
    score = 0.0
    for side, fraction in tables.energy.items():
        e = float(fraction[j] - fraction[i])
        score += e if side in named else -e
    inside = {key: int(c[j] - c[i]) for key, c in tables.counts.items()}
    for (side, kind), c in inside.items():
        if kind in ("contact", "release"):
            score += c if side in named else -c
    for kind in _expected(step_name):
        if any(inside[(side, kind)] > 0 for side in named):
            score += 1.0
    return score + (0.25 if tables.opens_interaction[i] else 0.0)


def segment_steps(steps: Sequence[tuple[str, str]], keyframes: Sequence[StepKeyframe],
                  activity: Mapping[str, ArmActivity], t_end_s: float) -> tuple[float, ...]:
    """Start times [s] of each step after the first (len(steps) - 1), chosen by dynamic programming.

    Args:
        steps: (name, arm) of each template step, in order; arm is ``L``, ``R`` or ``both``.
        keyframes: Every keyframe of both arms.
        activity: side -> the arm's motion signal.
        t_end_s: End of the recording [s].
    """
    n = len(steps)
    cands = sorted({round(k.t_s, 9) for k in keyframes if 0.0 < k.t_s < t_end_s})
    if n == 1:
        return ()
    if len(cands) < n - 1:
        return tuple(float(v) for v in np.linspace(0.0, t_end_s, n + 1)[1:-1])
    grid = np.array([0.0, *cands, t_end_s + 1e-6])
    tables = _tables(grid, keyframes, activity)
    m = len(grid)
    best = np.full((n + 1, m), -np.inf)
    back = np.zeros((n + 1, m), dtype=int)
    best[0, 0] = 0.0
    for s, (name, arm) in enumerate(steps, start=1):
        last = s == n
        for j in range(s, m) if not last else [m - 1]:
            for i in range(s - 1, j):
                if best[s - 1, i] == -np.inf:
                    continue
                v = best[s - 1, i] + _segment_score(name, arm, i, j, tables)
                if v > best[s, j]:
                    best[s, j], back[s, j] = v, i
    bounds, j = [], m - 1
    for s in range(n, 1, -1):
        j = back[s, j]
        bounds.append(float(grid[j]))
    return tuple(reversed(bounds))


def step_of(t_s: float, step_names: Sequence[str], starts: Sequence[float]) -> str:
    """The step a time [s] falls in, given the start times of steps 2..n."""
    return step_names[int(np.searchsorted(np.asarray(starts), t_s + 1e-9, side="right"))]
