"""Hand perception accuracy and speed.

    python benchmarks/bench_hands.py                  # geometry only: skeleton clip, 60 s at 30 fps, 2 hands
    python benchmarks/bench_hands.py --synth hand_over --duration 4   # render with `praxis synth`, MediaPipe
    python benchmarks/bench_hands.py --demo a.mcap b.mcap  # existing synthetic demos (/praxis/ground_truth)
    python benchmarks/bench_hands.py --demo           # the five tasks, rendered once into /tmp/praxis_bench_hands

Prints wrist position error [mm] and rotation error [deg] (median, p95), finger angle error [deg] (median)
over the frames where the hand is in view, and the frames per second of each stage.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from praxis_cli.geometry import SO3, Side  # noqa: E402
from praxis_cli.perception.hands import HandOptions, tracks_from_observations  # noqa: E402
from praxis_cli.perception.hands.estimator import observe  # noqa: E402
from praxis_cli.recording import ReadOptions, open_recording  # noqa: E402


def _rotation_error_deg(R_a, R_b):
    cos = (np.trace(np.swapaxes(R_a, -1, -2) @ R_b, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.rad2deg(np.arccos(np.clip(cos, -1.0, 1.0)))


def _report(name, track, T_true, angles_true, mask) -> str:
    m = mask & track.valid
    if not np.any(m):
        line = f"{name:6s} no frame both in view (ground truth) and valid (estimate) of {mask.sum()} in view"
        print(line)
        return line
    pos = np.linalg.norm(track.T_camera_wrist[m, :3, 3] - T_true[m, :3, 3], axis=1) * 1e3
    rot = _rotation_error_deg(track.T_camera_wrist[m, :3, :3], T_true[m, :3, :3])
    ang = np.abs(track.angles_deg[m] - angles_true[m])
    line = (
        f"{name:6s} frames {m.sum():4d}/{mask.sum():4d}  wrist pos median {np.median(pos):5.1f} p95 "
        f"{np.percentile(pos, 95):5.1f} mm  rot median {np.median(rot):5.1f} p95 "
        f"{np.percentile(rot, 95):5.1f} deg  angles median {np.median(ang):5.1f} deg"
    )
    print(line + f" (per joint {np.round(np.median(ang, axis=0), 1).tolist()})")
    return line


def geometry_only(seconds: float) -> None:
    from tests.perception.hands.clips import INTRINSICS, make_clip

    n = int(seconds * 30)
    clips = {s: make_clip(n, s, seed=1 + (s is Side.LEFT), gap=(n // 3, n // 3 + 8)) for s in Side}
    frames = [[c.observations[i] for c in clips.values() if c.observations[i] is not None] for i in range(n)]
    t_ns = np.arange(n) * 33_333_333
    tracks_from_observations(frames[:30], t_ns[:30], INTRINSICS, HandOptions())  # warm up torch
    start = time.perf_counter()
    tracks = tracks_from_observations(frames, t_ns, INTRINSICS, HandOptions())
    elapsed = time.perf_counter() - start
    print(f"geometry only (sides + fit, 2 hands): {n} frames in {elapsed:.2f} s = {n / elapsed:.0f} fps")
    for side, clip in clips.items():
        _report(side.value, tracks[side], clip.T_camera_wrist, clip.angles_deg, np.ones(n, bool))


def _ground_truth(path: Path):
    from praxis_cli.recording.source import open_source

    truth = {}
    for _, _, message in open_source(path).messages(["/praxis/ground_truth/frame"]):
        payload = json.loads(message.data)
        for hand in payload["hands"]:
            T = np.eye(4)
            T[:3, :3] = SO3.from_quat_wxyz(hand["T_camera_wrist"]["wxyz"]).as_matrix()
            T[:3, 3] = hand["T_camera_wrist"]["xyz"]
            truth[(payload["t_ns"], hand["side"])] = (T, np.array(hand["finger_angles_deg"]), hand["in_view"])
    return truth


def with_mediapipe(path: Path) -> list[str]:
    from praxis_cli.perception.hands.mediapipe_landmarker import HandLandmarker

    recording, options = open_recording(path, ReadOptions()), HandOptions()
    timers = {"decode": 0.0, "mediapipe": 0.0, "lift": 0.0}
    frames, t_ns = [], []
    clock = time.perf_counter()
    with HandLandmarker(2) as landmarker:
        for frame in recording.frames():
            now = time.perf_counter()
            timers["decode"] += now - clock
            hands = landmarker.detect(frame.color_rgb, frame.t_ns)
            mid = time.perf_counter()
            timers["mediapipe"] += mid - now
            frames.append(
                [
                    observe(
                        len(t_ns),
                        h.side,
                        h.score,
                        h.landmarks_px,
                        frame.depth_mm,
                        recording.intrinsics,
                        options,
                        h.world_landmarks_m,
                    )
                    for h in hands
                ]
            )
            t_ns.append(frame.t_ns)
            clock = time.perf_counter()
            timers["lift"] += clock - mid
    start = time.perf_counter()
    tracks = tracks_from_observations(frames, np.array(t_ns), recording.intrinsics, options)
    timers["sides+fit"] = time.perf_counter() - start
    n = len(t_ns)
    speed = (
        f"{path.name}: {n} frames; "
        + ", ".join(f"{k} {n / v:.0f} fps" for k, v in timers.items())
        + f"; end to end {n / sum(timers.values()):.1f} fps"
    )
    print(speed)
    truth = _ground_truth(path)
    lines = [speed]
    for side, track in tracks.items():
        rows = [truth.get((t, side.value)) for t in t_ns]
        mask = np.array([r is not None and r[2] for r in rows])
        T_true = np.stack([r[0] if r is not None else np.eye(4) for r in rows])
        angles = np.stack([r[1] if r is not None else np.zeros(11) for r in rows])
        lines.append(_report(f"{path.stem[:18]:18s} {side.value}", track, T_true, angles, mask))
    return lines


TASKS = ("hand_over", "pour_water", "pull_drawer", "open_lid", "manipulate_pipette")


def _rendered(task: str, duration: float, fps: float, seed: int) -> Path:
    """A cached `praxis synth` render of ``task`` (rendered on first use)."""
    out = Path(tempfile.gettempdir()) / "praxis_bench_hands" / f"{task}_s{seed}_{duration:g}s_{fps:g}fps.mcap"
    if not out.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
        command = ["praxis", "synth", task, "--out", str(out), "--seed", str(seed)]
        subprocess.run([*command, "--duration", str(duration), "--fps", str(fps)], check=True)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--demo", type=Path, nargs="*", help="demos; none given: render the five tasks")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--synth", help="task to render with `praxis synth`")
    parser.add_argument(
        "--duration", type=float, default=4.0, help="[s] of the rendered demo / geometry clip"
    )
    parser.add_argument("--fps", type=float, default=15.0)
    args = parser.parse_args()
    if args.synth:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "demo.mcap"
            subprocess.run(
                [
                    "praxis",
                    "synth",
                    args.synth,
                    "--out",
                    str(out),
                    "--duration",
                    str(args.duration),
                    "--fps",
                    str(args.fps),
                ],
                check=True,
            )
            with_mediapipe(out)
    elif args.demo is not None:
        demos = args.demo or [_rendered(t, args.duration, args.fps, args.seed) for t in TASKS]
        table = [line for demo in demos for line in with_mediapipe(demo)]
        print("\n".join(["", "summary:", *table]))
    else:
        geometry_only(60.0 if args.duration == 4.0 else args.duration)


if __name__ == "__main__":
    main()
