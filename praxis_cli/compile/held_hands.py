"""Hands hidden behind what they hold, completed from the held object's track (compile's grasp model).

A hand that wraps a cup or a bottle from behind is hidden from the head camera: on the Hand Over sample MediaPipe
finds the right hand in none of the frames where it holds the cup well (16-19 of its 21 landmarks hidden), and
on Pour Water the right hand in 7 of its 93 holding frames, 33 mm off (docs/HANDS.md). The object is seen: its
marker faces the robot. A hand that holds an object moves with it, so over a carry that no seen hand accounts
for, the hidden hand's wrist is ``T_camera_object(t) @ T_object_wrist``:

1. Carry (:func:`carry_span`): from the first sighting more than ``DEPART_M`` from the object's first pose to
   the last more than ``DEPART_M`` from its final pose, widened by ``GRASP_S`` at both ends (the hand closes
   before the object moves and opens after it settles). One carry per object: each sample task picks an
   object once and puts it down once.
2. Holders (:func:`holding`): a frame of the carry is accounted for by a side seen there (valid, confidence
   at least ``held_frames.SEEN_CONFIDENCE``) with its palm within ``NEAR_M`` of the object's bounding cylinder
   and its fingers closed (mean proximal flexion at least ``CLOSED_DEG``); gaps up to ``BRIDGE_S`` in a side's
   holding frames are closed.
3. The hidden holder of each run of frames no side accounts for, at least ``MIN_RUN_S`` long
   (:func:`hidden_holder`): a side seen holding just before and just after it; else the working side seen
   (anywhere) in the fewest of the run's frames, if in fewer than half; on a tie the side of the robot the
   object is on. Where a seen hand takes the object over, the hidden one holds on for ``HANDOFF_S``.
4. Its grasp (:func:`grasp_relation`): the median ``T_object_wrist`` of the side's own holding frames of the
   carry when there are at least ``MIN_SIGHTINGS``; else, for an object round about its z axis, a wrap from
   the hand's own side, palm upright and facing the axis, at ``WRAP_HEIGHT`` of the object's height, fingers
   along the robot's x (``tasks.grasps.side_grasp`` at roll 0: the wrap the Revo2 runs,
   ``runtime/grasp_mapping.py``); no model for other shapes (the run is left as it is).
5. Its frames: the hold carried by the object, with its reach and withdrawal (``compile/held_frames.py``).

The synthetic sample demos are made with the same preset closure and similar wraps (``tasks/``), so figures on
them flatter the completed fingers; the wrist is measured against the ground truth (docs/COMPILE.md).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from praxis_cli.compile import se3_batch
from praxis_cli.compile.held_frames import blank_track, completed_frames, seen_frames, with_completed
from praxis_cli.geometry import Side
from praxis_cli.perception.hands.track import HandTrack
from praxis_cli.perception.objects import ObjectObservations
from praxis_cli.perception.objects.tracker import mean_pose
from praxis_cli.tasks.bounds import ObjectBounds, object_bounds, outside_distance
from praxis_cli.tasks.grasps import side_grasp

DEPART_M = 0.02
"""An object this far [m] from its first (final) pose has left (not yet reached) it: ArUco on a marker half
covered by an arriving hand jitters by 1-1.5 cm (Pour Water's bottle)."""
GRASP_S = 0.3
"""The hand closes this long [s] before the object leaves its first pose and opens this long after it settles."""
NEAR_M = 0.05
"""A holding palm centre is within this distance [m] of the object's bounding cylinder."""
CLOSED_DEG = 30.0
"""A holding hand's four fingers are flexed at their proximal joints by this much on average [deg]."""
BRIDGE_S = 0.5
"""Gaps up to this long [s] in a side's holding frames are closed (a frame or two of low confidence)."""
MIN_RUN_S = 0.8
"""Shorter runs of unaccounted carry frames are left [s]: the ends of a seen hold (the hand closing before the
object leaves, opening after it settles) give runs of up to ``GRASP_S`` plus a few frames."""
HANDOFF_S = 0.3
"""A hidden hand that passes the object to a seen one holds on this long [s] after the other starts holding (is
near and closed): it lets go once the taker has closed (the Hand Over sample: 0.3 s)."""
MIN_SIGHTINGS = 5
"""Holding frames of a side that give its grasp from the sightings."""
WRAP_ROLL_DEG = 0.0
"""Roll of the prior wrap's palm about the fingers [deg] (0: upright; ``tasks.grasps.side_grasp``)."""
WRAP_HEIGHT = 0.4
"""The prior wrap's palm centre height as a fraction of the object's height (below the middle, where a cup
or a bottle is widest)."""
_PROXIMAL = [3, 5, 7, 9]  # index..pinky proximal flexion in the 11 angles (docs/CONVENTIONS.md)


@dataclass(frozen=True)
class HeldHand:
    """One completed hold, for the report.

    Attributes:
        side: The hidden hand.
        object: What it held.
        frames: (first, last) frame of the run it holds the object through.
        source: ``sightings`` (its own holding frames) or ``wrap prior``.
        T_object_wrist: (4, 4) the grasp, human wrist frame in the object frame [m].
        completed: (M,) the frames written, reach and withdrawal included.
    """

    side: Side
    object: str
    frames: tuple[int, int]
    source: str
    T_object_wrist: np.ndarray
    completed: np.ndarray


def carry_span(observations: ObjectObservations, name: str, T_robot_camera: np.ndarray,
               t_s: np.ndarray) -> tuple[int, int] | None:
    """(first, last) frame over which the object is carried (see the module doc), or None if it never moves."""
    frames = observations.frames.get(name)
    if frames is None or len(frames) < 2:
        return None
    p = (T_robot_camera @ observations.T_camera_object[name])[:, :3, 3]
    left = np.flatnonzero(np.linalg.norm(p - p[0], axis=1) > DEPART_M)
    away = np.flatnonzero(np.linalg.norm(p - p[-1], axis=1) > DEPART_M)
    if len(left) == 0 or len(away) == 0:
        return None
    dt = float(np.median(np.diff(t_s))) if len(t_s) > 1 else 1.0 / 30.0
    pad = int(round(GRASP_S / dt))
    return max(int(frames[left[0]]) - pad, 0), min(int(frames[away[-1]]) + pad, len(t_s) - 1)


def object_path(observations: ObjectObservations, name: str, frames: np.ndarray) -> np.ndarray:
    """(N, 4, 4) ``T_camera_object`` at ``frames``: interpolated between sightings, held beyond the ends."""
    seen, T = observations.frames[name], observations.T_camera_object[name]
    hi = np.clip(np.searchsorted(seen, frames), 1, len(seen) - 1)
    lo = hi - 1
    s = np.clip((frames - seen[lo]) / np.maximum(seen[hi] - seen[lo], 1), 0.0, 1.0)
    return se3_batch.interpolate(T[lo], T[hi], s)


def _palm_camera(T_camera_wrist: np.ndarray) -> np.ndarray:
    """(N, 3) palm centres [m]: 4.5 cm along the fingers, 1.2 cm out of the palm."""
    return T_camera_wrist[:, :3, :3] @ np.array([0.045, 0.0, 0.012]) + T_camera_wrist[:, :3, 3]


def holding(track: HandTrack | None, frames: np.ndarray, T_camera_object: np.ndarray, bounds: ObjectBounds,
            dt_s: float) -> np.ndarray:
    """(N,) the side is seen holding the object at each of ``frames`` (near, closed), short gaps closed."""
    seen = seen_frames(track, frames)
    if not seen.any():
        return seen
    palm = _palm_camera(np.asarray(track.T_camera_wrist)[frames])
    local = np.einsum("nji,nj->ni", T_camera_object[:, :3, :3], palm - T_camera_object[:, :3, 3])
    near = np.array([outside_distance(q[None], bounds)[0] for q in local]) <= NEAR_M
    closed = np.asarray(track.angles_deg)[frames][:, _PROXIMAL].mean(axis=1) >= CLOSED_DEG
    return close_gaps(seen & near & closed, int(round(BRIDGE_S / dt_s)))


def close_gaps(mask: np.ndarray, max_gap: int) -> np.ndarray:
    """``mask`` with runs of False up to ``max_gap`` long between two True filled."""
    out, idx = mask.copy(), np.flatnonzero(mask)
    for a, b in zip(idx[:-1], idx[1:], strict=True):
        if 1 < b - a <= max_gap + 1:
            out[a:b] = True
    return out


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True in ``mask``."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1, strict=True))


def hidden_holder(seen_in_run: Mapping[Side, int], run_length: int, working: Sequence[Side],
                  object_y_m: float, around: tuple[Side | None, Side | None] = (None, None),
                  busy: Sequence[Side] = ()) -> Side | None:
    """The side that holds through a run no seen hand accounts for, or None (see the module doc).

    Args:
        seen_in_run: side -> frames of the run in which that side is seen (anywhere).
        run_length: Frames in the run.
        working: The sides the task uses.
        object_y_m: The object's robot-frame y at the run's start [m] (positive: the robot's left).
        around: The side seen holding just before and just after the run (None: none). A side seen holding
            on both sides of the run held it through (its hand was lost behind the object).
        busy: Sides holding another object through most of the run (a hold completed before): never the
            holder. Their completed frames count as unseen, so without this a hand carrying the cup would be
            given the bottle too (Pour Water rendered with 0.16 m hands: the left, holding the cup, took the
            bottle's pour from the right, 80-190 mm off).
    """
    working = [s for s in working if s not in busy]
    if around[0] is not None and around[0] == around[1] and around[0] in working:
        return around[0]
    candidates = [s for s in working if seen_in_run.get(s, 0) < run_length / 2]
    if not candidates:
        return None
    fewest = min(seen_in_run.get(s, 0) for s in candidates)
    tied = [s for s in candidates if seen_in_run.get(s, 0) == fewest]
    if len(tied) == 1:
        return tied[0]
    return Side.LEFT if object_y_m >= 0.0 else Side.RIGHT


def wrap_prior(side: Side, T_robot_object: np.ndarray, bounds: ObjectBounds) -> np.ndarray:
    """(4, 4) ``T_object_wrist`` of the prior wrap of a round object (see the module doc)."""
    z = T_robot_object[:3, 2]
    x = np.array([1.0, 0.0, 0.0]) - z[0] * z
    x /= np.linalg.norm(x)
    aligned = np.eye(4)
    aligned[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
    aligned[:3, 3] = T_robot_object[:3, 3]
    height = bounds.z_min_m + WRAP_HEIGHT * (bounds.z_max_m - bounds.z_min_m)
    T_robot_wrist = aligned @ side_grasp(side, bounds.radius_m, height, roll_deg=WRAP_ROLL_DEG).as_matrix()
    return se3_batch.inverse(T_robot_object) @ T_robot_wrist


def grasp_relation(track: HandTrack | None, held: np.ndarray, frames: np.ndarray, T_camera_object: np.ndarray,
                   side: Side, bounds: ObjectBounds, T_robot_camera: np.ndarray,
                   at: int) -> tuple[np.ndarray, str] | None:
    """(``T_object_wrist`` (4, 4), source) of the side's grasp in this carry, or None without a model.

    Args:
        track: The side's hand track (None: never seen).
        held: (N,) the side's holding frames of the carry (:func:`holding`) at ``frames`` where the object was
            sighted (not interpolated: Pour Water's bottle is unseen through the pour).
        frames: (N,) the carry's frames.
        T_camera_object: (N, 4, 4) the object at them.
        side: The holding side.
        bounds: The object's bounding cylinder.
        T_robot_camera: (4, 4) the camera in the robot frame.
        at: Index into ``frames`` where the prior wrap is anchored (the run's start).
    """
    if track is not None and int(held.sum()) >= MIN_SIGHTINGS:
        rel = se3_batch.inverse(T_camera_object[held]) @ np.asarray(track.T_camera_wrist)[frames[held]]
        return mean_pose(rel), "sightings"
    if not bounds.round_about_z:
        return None
    return wrap_prior(side, T_robot_camera @ T_camera_object[at], bounds), "wrap prior"


def _around(held: Mapping[Side, np.ndarray], a: int, b: int) -> tuple[Side | None, Side | None]:
    """The side holding at index ``a - 1`` and at ``b + 1`` of the carry (None: none, or the carry's end)."""
    def at(i: int) -> Side | None:
        sides = [s for s in Side if 0 <= i < len(held[s]) and held[s][i]]
        return sides[0] if len(sides) == 1 else None
    return at(a - 1), at(b + 1)


def _busy(earlier: Sequence[HeldHand], run: np.ndarray) -> list[Side]:
    """The sides whose holds of other objects (``earlier``) cover more than half of ``run`` (frame indices)."""
    def covered(side: Side) -> int:
        spans = [h.frames for h in earlier if h.side is side]
        return int(sum(np.count_nonzero((run >= a) & (run <= b)) for a, b in spans))
    return [s for s in Side if covered(s) > len(run) / 2]


def _complete_object(tracks: dict[Side, HandTrack], template: HandTrack, observations: ObjectObservations,
                     name: str, bounds: ObjectBounds, working: Sequence[Side],
                     T_robot_camera: np.ndarray, earlier: Sequence[HeldHand] = ()) -> list[HeldHand]:
    """Complete the hidden holds of one object in ``tracks`` (in place); the holds completed.

    ``earlier``: the holds of other objects completed before (their hands are busy, :func:`hidden_holder`).
    """
    t_s = np.asarray(template.t_s)
    dt = float(np.median(np.diff(t_s))) if len(t_s) > 1 else 1.0 / 30.0
    span = carry_span(observations, name, T_robot_camera, t_s)
    if span is None:
        return []
    frames = np.arange(span[0], span[1] + 1)
    T_co = object_path(observations, name, frames)
    held = {s: holding(tracks.get(s), frames, T_co, bounds, dt) for s in Side}
    sighted = np.isin(frames, observations.frames[name])
    relations: dict[Side, tuple[np.ndarray, str] | None] = {}
    out = []
    for a, b in runs(~(held[Side.LEFT] | held[Side.RIGHT])):
        if (b - a + 1) * dt < MIN_RUN_S:
            continue
        run = frames[a:b + 1]
        seen = {s: int(seen_frames(tracks.get(s), run).sum()) for s in Side}
        y = float((T_robot_camera @ T_co[a])[1, 3])
        around = _around(held, a, b)
        side = hidden_holder(seen, len(run), working, y, around, _busy(earlier, run))
        if side is not None and around[1] not in (None, side):  # handed over: let go once the taker has closed
            b = min(b + int(round(HANDOFF_S / dt)), len(frames) - 1)
            run = frames[a:b + 1]
        if side is not None and side not in relations:
            relations[side] = grasp_relation(tracks.get(side), held[side] & sighted, frames, T_co, side, bounds,
                                             T_robot_camera, a)
        relation = None if side is None else relations[side]
        if relation is None:
            continue
        filled = completed_frames(run, T_co[a:b + 1], relation[0], T_robot_camera, dt,
                                  reach=around[0] != side, withdraw=around[1] != side)
        tracks[side], written = with_completed(tracks.get(side) or blank_track(template, side), *filled, run)
        out.append(HeldHand(side, name, (int(run[0]), int(run[-1])), relation[1], relation[0], written))
    return out


def complete_held_hands(hands: Mapping[Side, HandTrack], observations: ObjectObservations, task: object,
                        working: Sequence[Side], T_robot_camera: np.ndarray,
                        ) -> tuple[dict[Side, HandTrack], tuple[HeldHand, ...]]:
    """The hand tracks with the hidden holds of every movable task object completed (see the module doc).

    Args:
        hands: side -> hand track over every frame (a side never seen is absent).
        observations: The object sightings (camera frame).
        task: The task definition (objects, their geoms and ``round_about_z``).
        working: The sides the task's steps use.
        T_robot_camera: (4, 4) the camera in the robot frame.

    Returns:
        The tracks (a side may be added) and the holds completed, in object order.
    """
    tracks = dict(hands)
    if not tracks:
        return tracks, ()
    template = next(iter(tracks.values()))
    bounds = object_bounds(task)
    held: list[HeldHand] = []
    for obj in task.objects:
        if not obj.fixed and obj.name in bounds and observations.seen(obj.name) >= 2:
            held += _complete_object(tracks, template, observations, obj.name, bounds[obj.name], working,
                                     T_robot_camera, held)
    return tracks, tuple(held)


__all__ = ["HeldHand", "carry_span", "complete_held_hands", "hidden_holder", "holding", "wrap_prior"]
