"""Generator speed (rendered RGB + depth frames per second) and MediaPipe detection on every task.

Usage: python benchmarks/bench_synth.py [--width 640 --height 480 --fps 5 --tasks hand_over ...]
Prints one line per task: frames, rendered frames/s, hand-frames in view, detection and correct-side rates.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from praxis_cli.synth.generator import synthesize
from praxis_cli.synth.measure import measure_detection
from praxis_cli.synth.options import SynthOptions
from praxis_cli.tasks import TASK_NAMES


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--fps", type=float, default=5.0, help="frame rate of the benchmark renders")
    parser.add_argument("--duration", type=float, default=None, help="truncate each demo [s]")
    parser.add_argument("--skin-tone", default="medium")
    parser.add_argument("--tasks", nargs="*", default=list(TASK_NAMES))
    parser.add_argument("--lens-blur", type=float, default=None, help="PSF sigma [px] per 320 px width")
    args = parser.parse_args()
    total_frames, total_render = 0, 0.0
    print(f"{args.width}x{args.height}, {args.fps} fps, skin {args.skin_tone}")
    print(f"{'task':20s} {'frames':>6s} {'render fps':>10s} {'visible':>7s} {'detected':>8s} {'side ok':>7s} "
          f"{'in image':>8s} {'side ok':>7s} {'err px':>6s}")
    with tempfile.TemporaryDirectory() as tmp:
        for task in args.tasks:
            blur = {} if args.lens_blur is None else {"lens_blur": args.lens_blur}
            options = SynthOptions(width=args.width, height=args.height, fps=args.fps,
                                   max_duration_s=args.duration, skin_tone=args.skin_tone, **blur)
            summary = synthesize(task, Path(tmp) / f"{task}.mcap", options)
            t0 = time.perf_counter()
            rates = measure_detection(summary.path)
            mp_s = time.perf_counter() - t0
            total_frames, total_render = total_frames + summary.frames, total_render + summary.render_s
            visible_found = rates.visible_detected / rates.visible if rates.visible else float("nan")
            print(f"{task:20s} {summary.frames:6d} {summary.rendered_fps:10.2f} {rates.visible:7d} "
                  f"{visible_found:8.2f} {rates.visible_correct_rate:7.2f} {rates.in_view:8d} "
                  f"{rates.correct_rate:7.2f} {rates.mean_error_px:6.1f}"
                  f"   (mediapipe {summary.frames / mp_s:.1f} frames/s)", flush=True)
    print(f"overall rendered frames per second (RGB + depth): {total_frames / total_render:.2f}")


if __name__ == "__main__":
    main()
