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
from praxis_cli.perception.hands.estimator import observations_from_detections, with_detector_offsets  # noqa: E402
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
    tracks_from_observations(frames[:30], t_ns[:30], INTRINSICS, HandOptions())  # warm up (imports)
    start, cpu = time.perf_counter(), time.process_time()
    tracks = tracks_from_observations(frames, t_ns, INTRINSICS, HandOptions())
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    print(
        f"geometry only (sides + fit, 2 hands): {n} frames in {elapsed:.2f} s = {n / elapsed:.0f} fps "
        f"(CPU time {cpu:.2f} s = {n / cpu:.0f} fps; the two differ on a shared machine)"
    )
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

    recording, options = open_recording(path, ReadOptions()), with_detector_offsets(HandOptions(), mediapipe=True)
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
            frames.append(observations_from_detections(hands, len(t_ns), frame.depth_mm, recording.intrinsics, options))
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


PALM = (0, 1, 5, 9, 13, 17)  # landmarks rigid in the wrist frame: wrist, thumb CMC, the four MCPs


def _truth_hands(path: Path) -> dict[int, list[dict]]:
    from praxis_cli.recording.source import open_source

    out: dict[int, list[dict]] = {}
    for _, _, message in open_source(path).messages(["/praxis/ground_truth/frame"]):
        payload = json.loads(message.data)
        out[payload["t_ns"]] = [h for h in payload["hands"] if h["in_view"]]
    return out


def _offset_rows(path: Path):
    """Per palm landmark, the linearised rows (A (2, 3), residual (2,)) of MediaPipe's keypoint against the
    true joint + R_camera_hand @ offset, over every detection matched to a true hand."""
    from praxis_cli.perception.hands.mediapipe_landmarker import HandLandmarker

    recording, truth = open_recording(path, ReadOptions()), _truth_hands(path)
    k = recording.intrinsics
    rows = {n: [] for n in PALM}
    with HandLandmarker(2) as landmarker:
        for frame in recording.frames():
            for hand in landmarker.detect(frame.color_rgb, frame.t_ns):
                true = [
                    h
                    for h in truth.get(frame.t_ns, [])
                    if np.mean(np.linalg.norm(hand.landmarks_px - np.array(h["landmarks_px"]), axis=1)) < 40.0
                ]
                if len(true) != 1:
                    continue
                R = SO3.from_quat_wxyz(true[0]["T_camera_wrist"]["wxyz"]).as_matrix()
                mirror = np.diag([1.0, -1.0 if true[0]["side"] == "left" else 1.0, 1.0])
                for n in PALM:
                    x, y, z = true[0]["landmarks_camera_m"][n]
                    jac = np.array([[k.fx / z, 0.0, -k.fx * x / z**2], [0.0, k.fy / z, -k.fy * y / z**2]])
                    projected = np.array([k.fx * x / z + k.cx, k.fy * y / z + k.cy])
                    rows[n].append((jac @ R @ mirror, hand.landmarks_px[n] - projected))
    return rows


def calibrate(paths: list[Path]) -> None:
    """Print the per-landmark detector offsets (right-hand wrist frame [m]) fitted on ``paths`` (Huber)."""
    rows = {n: [] for n in PALM}
    for path in paths:
        for n, r in _offset_rows(path).items():
            rows[n] += r
    offsets = {}
    for n in PALM:
        A, e = np.concatenate([a for a, _ in rows[n]]), np.concatenate([b for _, b in rows[n]])
        x, weight = np.zeros(3), np.ones(len(e))
        for _ in range(10):  # Huber at 6 px (a negligible ridge keeps it well posed)
            sw = np.sqrt(weight)[:, None]
            x = np.linalg.solve((A * sw).T @ (A * sw) + 1e-3 * np.eye(3), (A * sw).T @ (e * sw[:, 0]))
            residual = np.abs(A @ x - e)
            weight = np.where(residual < 6.0, 1.0, 6.0 / residual)
        offsets[n] = np.round(x, 4).tolist()
        print(
            f"landmark {n:2d}: {len(e) // 2:4d} detections, offset [mm] {np.round(x * 1e3, 1)}, "
            f"residual median {np.median(residual):.1f} px (without {np.median(np.abs(e)):.1f})"
        )
    print("DETECTOR_OFFSET_M rows (n: x, y, z [m]):", offsets)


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
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--demo", type=Path, nargs="*", help="demos; none given: render the five tasks")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--calibrate", type=Path, nargs="+", help="fit MediaPipe's keypoint offsets on demos")
    parser.add_argument("--synth", help="task to render with `praxis synth`")
    parser.add_argument("--duration", type=float, default=4.0, help="[s] of the rendered demo / geometry clip")
    parser.add_argument("--fps", type=float, default=15.0)
    args = parser.parse_args()
    if args.calibrate:
        calibrate(args.calibrate)
    elif args.synth:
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
