"""The I/O edge of compile: one pass over the recording for hands and objects, and the input checks.

The hand estimator (``praxis_cli.perception.hands.estimate_hands`` by default, or any object with an
``estimate(recording, options)`` method) receives a view of the recording whose ``frames()`` also feeds
each frame to the ArUco tracker and keeps a coarse depth-validity mask, so images are decoded once.
With a recorded object track (``options.object_track_topic``) ArUco does not run; when the hand estimator
does not read the frames either (a recorded hand track with camera-frame points), no image is decoded.
"""

from __future__ import annotations

import dataclasses
import queue
import threading
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from praxis_cli.compile.options import CompileOptions
from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import Side
from praxis_cli.perception.objects import MarkerSpec, ObjectObservations, ObjectTracker

DEPTH_CELL_PX = 8
ProgressFn = Callable[[int, int], None]


@dataclass(frozen=True)
class Perception:
    """What the recording gave: hand tracks, object observations, depth coverage, camera.

    Attributes:
        hands: side -> hand track (``HandTrack`` of the interface; a side never seen is absent).
        objects: Object observations (ArUco or the recorded object track; camera frame).
        depth_valid: (F, H/8, W/8) bool, depth present at the centre of each 8x8 cell of each frame; None
            when no frame was decoded (recorded hand and object tracks: depth was not used).
        frame_count: Frames in the recording.
        T_robot_camera: (4, 4) colour optical frame in the robot frame.
        intrinsics: The recording's colour intrinsics (``praxis_cli.recording.Intrinsics``).
        camera_frame_id: Optical frame id.
    """

    hands: Mapping[Side, Any]
    objects: ObjectObservations
    depth_valid: np.ndarray | None
    frame_count: int
    T_robot_camera: np.ndarray
    intrinsics: Any
    camera_frame_id: str


class FrameTap:
    """A recording whose ``frames()`` also runs per-frame callbacks (once per frame index).

    The frames are decoded on a worker thread, up to ``PREFETCH_FRAMES`` ahead of the consumer (the hand
    detector), and ``ahead`` (ArUco) runs there too, in frame order; ``on_frame`` runs on the consumer's thread.
    """

    def __init__(self, recording: Any, on_frame: Callable[[Any], None],
                 ahead: Callable[[Any], None] | None = None) -> None:
        self._recording, self._on_frame, self._ahead = recording, on_frame, ahead
        self.count, self._ahead_count = 0, 0

    def __getattr__(self, name: str) -> Any:
        return getattr(self._recording, name)

    def frames(self) -> Iterator[Any]:
        """The recording's frames, each shown to the callbacks the first time it passes."""
        for frame in prefetched(self._prepared(), PREFETCH_FRAMES):
            if frame.index == self.count:
                self._on_frame(frame)
                self.count += 1
            yield frame

    def _prepared(self) -> Iterator[Any]:
        for frame in self._recording.frames():
            if self._ahead is not None and frame.index == self._ahead_count:
                self._ahead(frame)
                self._ahead_count += 1
            yield frame


def marker_specs(task: Any) -> list[MarkerSpec]:
    """The markers of a task's objects (not the fixture) as perception values."""
    return [MarkerSpec(obj.name, m.dictionary, m.marker_id, m.size_m, m.T_object_marker.as_matrix())
            for obj in task.objects for m in obj.markers]


def working_sides(task: Any) -> tuple[Side, ...]:
    """The sides the task template's steps use (``L``, ``R``, ``both``), in Side order."""
    used = {a for step in task.steps for a in (("L", "R") if step.arm == "both" else (step.arm,))}
    return tuple(s for s, a in ((Side.LEFT, "L"), (Side.RIGHT, "R")) if a in used)


def _hand_options(options: CompileOptions) -> Any:
    from praxis_cli.perception import hands
    from praxis_cli.tasks import get_task

    fields = {f.name for f in dataclasses.fields(hands.HandOptions)}
    wanted = {"model_path": options.hand_model, "hand_model": options.hand_model,
              "track_topic": options.hand_track_topic, "hand_track_topic": options.hand_track_topic,
              "seed": options.seed, "working_sides": working_sides(get_task(options.task))}
    return hands.HandOptions(**{k: v for k, v in wanted.items() if k in fields and v is not None})


def _default_estimator() -> Any:
    from praxis_cli.perception import hands

    if not hasattr(hands, "estimate_hands"):
        raise InvalidInputError("hand estimation is not available: praxis_cli.perception.hands has no estimate_hands")

    class _Default:
        def estimate(self, recording: Any, options: Any) -> Any:
            return hands.estimate_hands(recording, options)

    return _Default()


def perceive(recording: Any, task: Any, options: CompileOptions, estimator: Any = None,
             progress: ProgressFn | None = None) -> Perception:
    """Run hand estimation and object tracking (ArUco, or the recorded object track) in one decoding pass.

    Raises:
        InvalidInputError: From the estimator, or an empty or malformed object track.
        UnknownNameError: The object-track topic is missing, or names an object the task does not have.
    """
    intr = recording.intrinsics
    recorded = _recorded_objects(recording, task, options)
    tracker = None if recorded is not None else ObjectTracker(marker_specs(task), intr.K, intr.distortion)
    masks: list[np.ndarray] = []
    total = max(int(getattr(recording, "color_count", 0)), 1)

    def on_frame(frame: Any) -> None:
        c = DEPTH_CELL_PX // 2
        masks.append(frame.depth_mm[c::DEPTH_CELL_PX, c::DEPTH_CELL_PX] > 0)
        if progress is not None:
            progress(frame.index + 1, total)

    def aruco(frame: Any) -> None:
        tracker.observe(frame.index, frame.color_rgb, frame.depth_mm)

    tap = FrameTap(recording, on_frame, aruco if tracker is not None else None)
    estimator = estimator or _default_estimator()
    hands = dict(estimator.estimate(tap, _maybe_options(options)))
    for _ in tap.frames() if tap.count == 0 and tracker is not None else ():
        pass
    depth_valid = (np.stack(masks) if masks else np.zeros((0, 1, 1), dtype=bool)) if tap.count else None
    objects = recorded if tracker is None else tracker.result()
    return Perception(hands, objects, depth_valid, tap.count or _track_frames(hands, recording),
                      recording.T_robot_camera.as_matrix(), intr, intr.frame_id)


PREFETCH_FRAMES = 4
"""Frames decoded (and marker-tracked) ahead of the hand detector: JPEG and depth decoding and OpenCV's ArUco let
go of the GIL, so on 2 cores their 0.9-1.3 s and 1.3-1.9 s of a 250-frame sample demo overlap MediaPipe's 4-5 s."""


class _Failure:
    def __init__(self, error: BaseException) -> None:
        self.error = error


def prefetched(items: Iterable[Any], depth: int) -> Iterator[Any]:
    """``items`` in order, produced on a worker thread at most ``depth`` ahead; its errors re-raised here.

    Leaving early (``break``, an error in the consumer) stops the worker before this generator closes.
    """
    out: queue.Queue = queue.Queue(maxsize=depth)
    stop, end = threading.Event(), object()

    def put(item: Any) -> bool:
        while not stop.is_set():
            try:
                out.put(item, timeout=0.05)
                return True
            except queue.Full:
                continue
        return False

    def produce() -> None:
        try:
            for item in items:
                if not put(item):
                    return
            put(end)
        except BaseException as err:  # noqa: BLE001 - handed to the consumer, which re-raises it
            put(_Failure(err))

    worker = threading.Thread(target=produce, name="praxis-decode", daemon=True)
    worker.start()
    try:
        while (item := out.get()) is not end:
            if isinstance(item, _Failure):
                raise item.error
            yield item
    finally:
        stop.set()
        worker.join()


def _recorded_objects(recording: Any, task: Any, options: CompileOptions) -> ObjectObservations | None:
    """The recorded object track's observations, or None without ``options.object_track_topic``."""
    if options.object_track_topic is None:
        return None
    from praxis_cli.perception.objects import read_object_observations

    return read_object_observations(recording.path, options.object_track_topic, [o.name for o in task.objects])


def _track_frames(hands: Mapping[Side, Any], recording: Any) -> int:
    """Frames of the clip when none was decoded: the hand tracks' length (one per colour frame)."""
    lengths = [len(track.t_s) for track in hands.values()]
    return max(lengths) if lengths else int(getattr(recording, "color_count", 0))


def _maybe_options(options: CompileOptions) -> Any:
    try:
        return _hand_options(options)
    except (ImportError, AttributeError):
        return None
