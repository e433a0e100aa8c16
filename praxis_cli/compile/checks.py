"""Input checks of compile: each failure is one ``InvalidInputError`` line naming the numbers (exit 3)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from praxis_cli.compile.options import CompileOptions
from praxis_cli.compile.perceive import DEPTH_CELL_PX, Perception
from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import Side


def detection_rates(hands: Mapping[Side, Any], frame_count: int) -> dict[str, float]:
    """Fraction of frames with a 2D detection, per side (0 for a side never seen)."""
    n = max(frame_count, 1)
    return {s.value: (float(np.count_nonzero(hands[s].detected)) / n if s in hands else 0.0) for s in Side}


def usable_sides(perception: Perception, options: CompileOptions,
                 completed: Mapping[Side, np.ndarray] | None = None) -> list[Side]:
    """Sides detected in at least ``min_detection_rate`` of the frames, frames completed from a held object included.

    ``completed``: side -> the frames ``compile/held_hands.py`` filled.

    Raises:
        InvalidInputError: if no side is.
    """
    rates = detection_rates(perception.hands, perception.frame_count)
    usable = dict(rates)
    for side, frames in (completed or {}).items():
        if side in perception.hands:
            seen = np.array(perception.hands[side].detected, dtype=bool)
            seen[np.asarray(frames, dtype=int)] = True
            usable[side.value] = float(np.count_nonzero(seen)) / max(perception.frame_count, 1)
    sides = [s for s in Side if usable[s.value] >= options.min_detection_rate and s in perception.hands]
    if not sides:
        raise InvalidInputError(
            f"no hands found: detection rate left {100 * rates['left']:.1f}%, right {100 * rates['right']:.1f}% "
            f"over {perception.frame_count} frames, expected at least {100 * options.min_detection_rate:.0f}% "
            "for one hand")
    return sorted(sides, key=lambda s: s.value)


def check_wrist_depth(perception: Perception, sides: list[Side], options: CompileOptions) -> dict[str, float]:
    """Fraction of detected frames with no depth at the wrist pixel, per side.

    Empty (not checked) when no frame was decoded: recorded hand and object tracks, depth not used.

    Raises:
        InvalidInputError: if a side exceeds ``max_depth_missing``.
    """
    intr, out = perception.intrinsics, {}
    if perception.depth_valid is None:
        return out
    for side in sides:
        track = perception.hands[side]
        idx = np.nonzero(track.detected)[0]
        idx = idx[track.frame_index[idx] < len(perception.depth_valid)]
        p = track.T_camera_wrist[idx, :3, 3]
        z = np.where(p[:, 2] > 1e-6, p[:, 2], np.nan)
        u = np.nan_to_num(intr.fx * p[:, 0] / z + intr.cx, nan=-1.0)
        v = np.nan_to_num(intr.fy * p[:, 1] / z + intr.cy, nan=-1.0)
        mask = perception.depth_valid
        cu = np.clip((u // DEPTH_CELL_PX).astype(int), 0, mask.shape[2] - 1)
        cv = np.clip((v // DEPTH_CELL_PX).astype(int), 0, mask.shape[1] - 1)
        inside = (u >= 0) & (v >= 0) & (u < intr.width) & (v < intr.height)
        has = inside & mask[track.frame_index[idx], cv, cu]
        missing = 1.0 - float(np.count_nonzero(has)) / max(len(idx), 1)
        out[side.value] = missing
        if missing > options.max_depth_missing:
            raise InvalidInputError(
                f"depth missing at the {side.value} wrist in {100 * missing:.1f}% of {len(idx)} detected frames, "
                f"expected at most {100 * options.max_depth_missing:.0f}% (is depth aligned to colour?)")
    return out


def check_handedness(T_robot_ee: Mapping[str, np.ndarray], options: CompileOptions) -> None:
    """Left hand to the left of the right hand (robot y), and no sudden side swaps within a track.

    Raises:
        InvalidInputError: if the left wrist's median y is more than 5 cm right of the right wrist's, or
            a track jumps more than ``jump_m`` between consecutive frames too often.
    """
    y = {side: float(np.median(T[:, 1, 3])) for side, T in T_robot_ee.items() if len(T)}
    if "left" in y and "right" in y and y["left"] < y["right"] - 0.05:
        raise InvalidInputError(
            f"handedness inconsistent: the left hand's median y is {y['left']:.3f} m and the right's "
            f"{y['right']:.3f} m in the robot frame, expected the left hand on the left (larger y)")
    for side, T in T_robot_ee.items():
        if len(T) < 2:
            continue
        jumps = np.linalg.norm(np.diff(T[:, :3, 3], axis=0), axis=1) > options.jump_m
        rate = float(np.count_nonzero(jumps)) / (len(T) - 1)
        if rate > options.max_track_jumps:
            raise InvalidInputError(
                f"handedness inconsistent: the {side} wrist jumps more than {options.jump_m:.2f} m between "
                f"frames in {100 * rate:.1f}% of {len(T) - 1} steps, expected at most "
                f"{100 * options.max_track_jumps:.0f}% (left and right swapped?)")


def check_markers(task: Any, perception: Perception) -> None:
    """Every task object was seen at least once (its markers, or in the recorded object track).

    Raises:
        InvalidInputError: naming the first object never seen, its marker ids (or the track topic) and the
            frames searched.
    """
    source = perception.objects.source
    for obj in task.objects:
        if perception.objects.seen(obj.name) == 0 and source.startswith("object-track"):
            raise InvalidInputError(
                f"object {obj.name!r} never seen: in none of the {len(perception.objects.detections)} messages "
                f"of the {source}, expected in at least one")
        if perception.objects.seen(obj.name) == 0:
            ids = ", ".join(f"{m.dictionary} id {m.marker_id} ({m.size_m * 100:.1f} cm)" for m in obj.markers)
            raise InvalidInputError(
                f"marker of object {obj.name!r} never seen: {ids} not detected in any of "
                f"{perception.frame_count} frames, expected in at least one")
