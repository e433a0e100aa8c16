"""Reading throughput and memory of ``praxis_cli.recording`` on 640x480 compressed RGB-D recordings.

    python benchmarks/bench_read.py                 # fps: decoded color+depth frames per second, one core
    python benchmarks/bench_read.py --memory        # peak RSS growth streaming a 10-minute recording

The recording is synthetic but shaped like a D435i one: JPEG q90 color (textured scene + sensor noise) on
``image_raw/compressed`` and ``16UC1; compressedDepth png`` depth (planes and boxes, noise growing with
depth squared, 3 % holes) at 15 fps. A few distinct frames are encoded once and repeated, so writing a
10-minute file takes seconds; reading still decodes every message.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

from praxis_cli.geometry import SE3
from praxis_cli.recording import Intrinsics, RecordingWriter, open_recording
from praxis_cli.recording.images import COMPRESSED_DEPTH_HEADER, encode_color, encode_depth_png

W, H, FPS = 640, 480, 15
PERIOD_NS = 1_000_000_000 // FPS
T0_NS = 1_700_000_000_000_000_000


def _scene(rng: np.random.Generator, shift: int) -> tuple[np.ndarray, np.ndarray]:
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float64)
    depth_m = 0.6 + 0.9 * yy / H  # a table plane receding from the camera
    for cx, cy, size, z in ((200 + shift, 260, 90, 0.55), (430 - shift, 300, 70, 0.7), (320, 180, 50, 0.8)):
        box = (np.abs(xx - cx) < size) & (np.abs(yy - cy) < size * 0.7)
        depth_m = np.where(box, z, depth_m)
    depth_m = depth_m + rng.normal(0.0, 1.0, (H, W)) * 0.002 * depth_m**2
    depth_mm = np.rint(depth_m * 1000.0).astype(np.uint16)
    depth_mm[rng.random((H, W)) < 0.03] = 0
    base = np.stack([120 + 80 * np.sin(xx / 37.0 + shift), 110 + 60 * np.cos(yy / 23.0), 90 + 0.2 * xx], -1)
    texture = cv2.GaussianBlur(rng.normal(0, 25, (H, W, 3)), (0, 0), 1.5)
    color = np.clip(base + texture + rng.normal(0, 3, (H, W, 3)), 0, 255).astype(np.uint8)
    return color, depth_mm


def write_synthetic(path: Path, n_frames: int, distinct: int = 8) -> None:
    """Write ``n_frames`` 640x480 frames (``distinct`` different ones, repeated) as realsense would."""
    rng = np.random.default_rng(0)
    scenes = [_scene(rng, 9 * k) for k in range(distinct)]
    payloads = [
        (encode_color(c, "jpeg", 90), COMPRESSED_DEPTH_HEADER + encode_depth_png(d)) for c, d in scenes
    ]
    intrinsics = Intrinsics(W, H, 607.0, 606.5, 320.4, 241.2)
    with RecordingWriter(path) as writer:
        writer.write_static(
            intrinsics, [("pelvis", "camera_link", SE3.from_translation([0.06, 0.0, 0.45]))], T0_NS
        )
        encoder = writer._ready()  # fast path: repeat pre-encoded payloads through the writer's own encoder
        for i in range(n_frames):
            t = T0_NS + i * PERIOD_NS
            jpeg, depth = payloads[i % distinct]
            color_msg = encoder.compressed_image(
                t, "camera_color_optical_frame", jpeg, "rgb8; jpeg compressed bgr8"
            )
            depth_msg = encoder.compressed_image(
                t, "camera_color_optical_frame", depth, "16UC1; compressedDepth png"
            )
            writer._add(writer.topics.color_compressed, "sensor_msgs/msg/CompressedImage", t, color_msg)
            writer._add(writer.topics.depth_compressed, "sensor_msgs/msg/CompressedImage", t, depth_msg)


def _rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 1e6


def read_all(path: Path) -> dict[str, float]:
    """Stream every frame once; return fps and memory figures."""
    cv2.setNumThreads(1)
    recording = open_recording(path)
    baseline_mb = _rss_mb()
    t0 = time.perf_counter()
    count = 0
    for frame in recording.frames():
        count += frame.depth_mm.shape[0] > 0
    elapsed = time.perf_counter() - t0
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3
    return {
        "frames": count,
        "seconds": round(elapsed, 2),
        "fps": round(count / elapsed, 1),
        "baseline_rss_mb": round(baseline_mb, 1),
        "peak_rss_mb": round(peak_mb, 1),
        "peak_growth_mb": round(peak_mb - baseline_mb, 1),
        "unpaired": recording.report.unpaired_color,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--frames", type=int, default=450, help="frames for the fps run (default 30 s at 15 fps)"
    )
    parser.add_argument("--memory", action="store_true", help="stream a 10-minute recording (9000 frames)")
    parser.add_argument("--read-only", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.read_only:
        print(json.dumps(read_all(args.read_only)))
        return
    n = FPS * 600 if args.memory else args.frames
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.mcap"
        t0 = time.perf_counter()
        write_synthetic(path, n)
        print(
            f"wrote {n} frames ({path.stat().st_size / 1e6:.0f} MB) in {time.perf_counter() - t0:.1f} s",
            file=sys.stderr,
        )
        # A fresh interpreter reads, so the writer's memory does not count in the peak.
        env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENCV_FOR_THREADS_NUM": "1"}
        out = subprocess.run(
            [sys.executable, __file__, "--read-only", str(path)],
            env=env,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    result = json.loads(out)
    print(
        f"640x480 jpeg + compressedDepth, one core: {result['fps']} fps decoded color+depth "
        f"({result['frames']} frames in {result['seconds']} s; target >= 200 fps)"
    )
    print(
        f"RSS baseline {result['baseline_rss_mb']} MB, peak {result['peak_rss_mb']} MB, "
        f"growth {result['peak_growth_mb']} MB (limit 300 MB for 10 minutes)"
    )


if __name__ == "__main__":
    main()
