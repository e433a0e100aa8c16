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
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping
from concurrent.futures import ThreadPoolExecutor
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
    """A recording whose ``frames()`` also runs a per-frame callback (once per frame index)."""

    def __init__(self, recording: Any, on_frame: Callable[[Any], None]) -> None:
        self._recording, self._on_frame, self.count = recording, on_frame, 0

    def __getattr__(self, name: str) -> Any:
        return getattr(self._recording, name)

    def frames(self) -> Iterator[Any]:
        """The recording's frames (decoded ahead on a worker thread), each shown to the callback once."""
        for frame in prefetched(self._recording.frames(), PREFETCH_FRAMES):
            if frame.index == self.count:
                self._on_frame(frame)
                self.count += 1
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
    with _Background(tracker.observe if tracker is not None else None) as aruco:

        def on_frame(frame: Any) -> None:
            aruco.submit(frame.index, frame.color_rgb, frame.depth_mm)
            c = DEPTH_CELL_PX // 2
            masks.append(frame.depth_mm[c::DEPTH_CELL_PX, c::DEPTH_CELL_PX] > 0)
            if progress is not None:
                progress(frame.index + 1, total)

        tap = FrameTap(recording, on_frame)
        estimator = estimator or _default_estimator()
        hands = dict(estimator.estimate(tap, _maybe_options(options)))
        for _ in tap.frames() if tap.count == 0 and tracker is not None else ():
            pass
    depth_valid = (np.stack(masks) if masks else np.zeros((0, 1, 1), dtype=bool)) if tap.count else None
    objects = recorded if tracker is None else tracker.result()
    return Perception(hands, objects, depth_valid, tap.count or _track_frames(hands, recording),
                      recording.T_robot_camera.as_matrix(), intr, intr.frame_id)


PREFETCH_FRAMES = 4
"""Frames decoded ahead of the hand detector (JPEG and depth decoding let go of the GIL: 0.9 s of a 250-frame
sample demo overlaps MediaPipe)."""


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


class _Background:
    """Runs ``work(*args)`` for each :meth:`submit` on one worker thread, in order, at most ``MAX_QUEUED`` behind.

    ArUco on a frame (OpenCV, which lets go of the GIL) overlaps MediaPipe on the next: the two detectors took
    5-6 and 16-18 ms a frame one after the other on a 2-core machine. One worker keeps the tracker's frames in
    order (deterministic); the bound keeps memory flat when the hands come from a recorded track (no detector
    to wait on). Leaving the block waits for the work and raises the first error it met.
    """

    MAX_QUEUED = 4

    def __init__(self, work: Callable[..., None] | None) -> None:
        self._work, self._pool, self._queued = work, None, deque()

    def __enter__(self) -> _Background:
        if self._work is not None:
            self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="praxis-aruco")
        return self

    def submit(self, *args: Any) -> None:
        if self._pool is None:
            return
        while len(self._queued) >= self.MAX_QUEUED:
            self._queued.popleft().result()
        self._queued.append(self._pool.submit(self._work, *args))

    def __exit__(self, exc_type: object, *exc: object) -> None:
        if self._pool is None:
            return
        try:
            while self._queued and exc_type is None:  # after an error, what is still queued is dropped
                self._queued.popleft().result()
        finally:
            self._pool.shutdown(wait=True, cancel_futures=True)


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
