"""Compile speed: recording frames per second end to end, geometry only, per-stage times and peak RSS.

    python benchmarks/bench_compile_speed.py [TASK ...] [--long-s 60] [--no-long] [--no-e2e] [--work DIR]

1. End to end with MediaPipe on each sample demo (sample_demos/<task>.mcap): frames / wall seconds of
   ``compile_demo`` + ``write_outputs``, and where the time goes (decode, MediaPipe, lift, sides + fit,
   ArUco, keyframes, steps, objects at keyframes, verification, writing).
2. Geometry only: the same demo copied (every message byte for byte, ``tests/compile/gt_tracks.py``) with a
   recorded hand track (from the ground-truth landmarks with their camera-frame points) and a recorded
   object track (the ground-truth ``T_camera_object``), compiled with ``hand_track_topic`` and
   ``object_track_topic``: no colour image is decoded (one depth image, the reader's alignment check).
3. Peak RSS of a long recording (the sample demos' frames concatenated to ``--long-s`` seconds, with both
   tracks), one child process per mode (``ru_maxrss``), and its frames per second.
Stage times come from wrapping the stage functions with timers (no change to the library); a warm-up
compile first loads the libraries, so no figure includes the interpreter or import start-up. Decoding and ArUco
run on a worker thread beside the hand detector (``compile/perceive.py``), so the stage times add up to more
than the wall time and "other" is then not shown.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import resource
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from praxis_cli.compile import CompileOptions, compile_demo, write_outputs  # noqa: E402
from praxis_cli.perception.hands import write_hand_track  # noqa: E402
from praxis_cli.perception.objects import write_object_track  # noqa: E402
from praxis_cli.recording import ReadOptions, RecordingWriter, open_recording  # noqa: E402
from tests.compile.gt_hands import read_ground_truth  # noqa: E402
from tests.compile.gt_tracks import OBJECT_TOPIC, copy_with_tracks, tracked_hands, tracked_objects  # noqa: E402

TASKS = ("hand_over", "pour_water", "pull_drawer", "open_lid", "manipulate_pipette")
TRACK_TOPIC = "/praxis/hand_track"
# (module, attribute path, stage); stages are disjoint (none of these calls another).
STAGES = (
    ("praxis_cli.recording.reader", "Recording.frames", "decode"),
    ("praxis_cli.perception.hands.mediapipe_landmarker", "HandLandmarker.detect", "mediapipe"),
    ("praxis_cli.perception.hands.estimator", "lift_landmarks", "lift"),
    ("praxis_cli.perception.hands.estimator", "read_hand_track", "hand track read"),
    ("praxis_cli.perception.objects", "read_object_observations", "object track read"),
    ("praxis_cli.perception.hands.estimator", "assign_sides", "sides + fit"),
    ("praxis_cli.perception.hands.estimator", "fit_hand", "sides + fit"),
    ("praxis_cli.perception.objects.tracker", "ObjectTracker.observe", "aruco"),
    ("praxis_cli.compile.assemble", "arm_keyframes", "keyframes"),
    ("praxis_cli.compile.assemble", "step_starts", "steps"),
    ("praxis_cli.compile.objects", "object_points", "objects at keyframes"),
    ("praxis_cli.compile.assemble", "draft_keyframes", "objects at keyframes"),
    ("praxis_cli.compile.pipeline", "verify_and_repair", "verification"),
)


def _timed(fn, stage: str, acc: dict[str, float]):
    """``fn`` with its time (or, for a generator, the time inside each ``next``) added to ``acc[stage]``."""
    def call(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            out = fn(*args, **kwargs)
        finally:
            acc[stage] += time.perf_counter() - t0
        return _timed_iter(out, stage, acc) if hasattr(out, "__next__") else out
    return call


def _timed_iter(it, stage: str, acc: dict[str, float]):
    while True:
        t0 = time.perf_counter()
        try:
            item = next(it)
        except StopIteration:
            acc[stage] += time.perf_counter() - t0
            return
        acc[stage] += time.perf_counter() - t0
        yield item


@contextlib.contextmanager
def stage_timers():
    """Patch every stage function with a timer; yields the {stage: seconds} totals."""
    acc: dict[str, float] = defaultdict(float)
    undo = []
    for module_name, attr, stage in STAGES:
        owner = importlib.import_module(module_name)
        *path, name = attr.split(".")
        for part in path:
            owner = getattr(owner, part)
        if hasattr(owner, name):
            original = getattr(owner, name)
            setattr(owner, name, _timed(original, stage, acc))
            undo.append((owner, name, original))
    try:
        yield acc
    finally:
        for owner, name, original in reversed(undo):
            setattr(owner, name, original)


def compile_timed(path: Path, task: str, out_dir: Path, track_topic: str | None = None,
                  object_topic: str | None = None) -> dict:
    """One compile + write with stage times; returns frames, wall and stages [s]."""
    options = CompileOptions(task=task, hand_track_topic=track_topic, object_track_topic=object_topic)
    with stage_timers() as acc:
        t0 = time.perf_counter()
        result = compile_demo(path, options)
        t1 = time.perf_counter()
        write_outputs(result, out_dir / f"{task}.skill.json", out_dir / f"{task}_report")
        t2 = time.perf_counter()
    stages = {**acc, "writing": t2 - t1}
    wall = t2 - t0
    stages["other"] = wall - sum(stages.values())
    return {"frames": result.report["frames"], "wall_s": wall, "stages": stages}


def write_with_track(sources: list[Path], out: Path, duration_s: float | None = None) -> int:
    """Copy the frames of ``sources`` (repeated up to ``duration_s``, time-shifted) with ground-truth tracks.

    Returns the number of frames written.
    """
    first = open_recording(sources[0], ReadOptions())
    from praxis_cli.recording.topics import CAMERA_LINK, ROBOT_ROOT_FRAME, T_optical_camera_link

    T_robot_camera_link = first.T_robot_camera.as_matrix() @ T_optical_camera_link()
    n, t0, period = 0, None, None
    with RecordingWriter(out, jpeg_quality=65) as writer:
        writer.write_static(first.intrinsics, [(ROBOT_ROOT_FRAME, CAMERA_LINK, T_robot_camera_link)], 1)
        while True:
            for src in sources:
                truth = read_ground_truth(src)["frames"]
                for frame, gt in zip(open_recording(src, ReadOptions()).frames(), truth, strict=True):
                    t0 = frame.t_ns if t0 is None else t0
                    period = period or 66_666_667
                    t_ns = t0 + n * period
                    writer.write_rgbd(t_ns, frame.color_rgb, frame.depth_mm)
                    write_hand_track(writer, t_ns, tracked_hands(gt), TRACK_TOPIC)
                    write_object_track(writer, t_ns, tracked_objects(gt), OBJECT_TOPIC)
                    n += 1
                    if duration_s is not None and n * period * 1e-9 >= duration_s:
                        return n
            if duration_s is None:
                return n


_CHILD = """import json, resource, sys, time
sys.path.insert(0, sys.argv[1])
from praxis_cli.cli.app import main
t = time.perf_counter()
rc = main(sys.argv[2:])
rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"rc": rc, "wall_s": time.perf_counter() - t, "rss_mb": rss_mb}))
"""


def _child_rss(path: Path, task: str, out_dir: Path, track: bool) -> dict:
    """Compile in a fresh process; its wall time and peak RSS (``ru_maxrss``, KiB on Linux)."""
    argv = ["compile", str(path), "--task", task, "--out", str(out_dir / f"long_{track}.skill.json")]
    argv += ["--hand-track-topic", TRACK_TOPIC, "--object-track-topic", OBJECT_TOPIC] if track else []
    proc = subprocess.run([sys.executable, "-c", _CHILD, str(ROOT), *argv], capture_output=True, text=True, check=False)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _print_run(label: str, run: dict) -> None:
    fps = run["frames"] / run["wall_s"]
    stages = sorted(run["stages"].items(), key=lambda kv: -kv[1])
    text = ", ".join(f"{k} {v:.2f}" for k, v in stages if v >= 0.005)
    print(f"{label:34s} {run['frames']:5d} frames {run['wall_s']:7.2f} s {fps:8.1f} fps | {text}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tasks", nargs="*", default=list(TASKS))
    parser.add_argument("--long-s", type=float, default=60.0)
    parser.add_argument("--no-long", action="store_true")
    parser.add_argument("--no-e2e", action="store_true", help="skip the MediaPipe runs (geometry only)")
    parser.add_argument("--work", type=Path, default=ROOT / "out" / "bench_compile_speed")
    args = parser.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    demos = {t: ROOT / "sample_demos" / f"{t}.mcap" for t in args.tasks}
    totals: dict[str, list[float]] = {"e2e": [0, 0], "geom": [0, 0]}
    for task, path in demos.items():
        copy_with_tracks(path, args.work / f"{task}_tracks.mcap")
    warm = next(iter(demos))
    compile_timed(args.work / f"{warm}_tracks.mcap", warm, args.work, TRACK_TOPIC, OBJECT_TOPIC)  # imports
    for task, path in demos.items():
        for mode, track in (("e2e", None), ("geom", TRACK_TOPIC))[1 if args.no_e2e else 0:]:
            src = args.work / f"{task}_tracks.mcap" if track else path
            try:
                run = compile_timed(src, task, args.work, track, OBJECT_TOPIC if track else None)
            except Exception as err:  # noqa: BLE001 - a benchmark reports and goes on
                print(f"{task} {mode}: {type(err).__name__}: {err}")
                continue
            _print_run(f"{task} {'MediaPipe' if mode == 'e2e' else 'recorded tracks'}", run)
            totals[mode][0] += run["frames"]
            totals[mode][1] += run["wall_s"]
    for mode, (frames, wall) in totals.items():
        if wall:
            print(f"overall {mode}: {frames} frames in {wall:.1f} s = {frames / wall:.1f} fps")
    if not args.no_long:
        long_path = args.work / f"long_{int(args.long_s)}s.mcap"
        n = write_with_track([demos[t] for t in args.tasks if t != "open_lid"][:1] or [demos[args.tasks[0]]],
                             long_path, args.long_s)
        task = next(t for t in args.tasks if t != "open_lid")
        for track in (False, True):
            r = _child_rss(long_path, task, args.work, track)
            print(f"{args.long_s:.0f} s recording ({n} frames, {task}) {'recorded tracks' if track else 'MediaPipe'}: "
                  f"rc {r['rc']}, {r['wall_s']:.1f} s = {n / r['wall_s']:.1f} fps, peak RSS {r['rss_mb']:.0f} MB")
    print(f"(this process peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB)")


if __name__ == "__main__":
    main()
