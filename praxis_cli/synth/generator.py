"""``synthesize``: one scripted task demonstration rendered and written as a realsense-like ROS 2 MCAP."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from praxis_cli.synth import camera as cam
from praxis_cli.synth import ground_truth as gt
from praxis_cli.synth.depth import d435_noise, depth_to_mm
from praxis_cli.synth.frames import START_NS, frame_count, sample_frame
from praxis_cli.synth.hand_skeleton import HandModel
from praxis_cli.synth.options import SynthOptions
from praxis_cli.synth.renderer import DemoRenderer, add_demo_elements, hand_sides

log = logging.getLogger(__name__)
Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class SynthSummary:
    """What :func:`synthesize` wrote.

    Attributes:
        path: The MCAP file.
        task: Task name.
        frames: Frames rendered.
        duration_s: Recording length [s].
        render_s: Wall time spent rendering RGB + depth [s].
        total_s: Wall time of the whole call [s].
        size_bytes: File size [bytes].
    """

    path: Path
    task: str
    frames: int
    duration_s: float
    render_s: float
    total_s: float
    size_bytes: int

    @property
    def rendered_fps(self) -> float:
        """Rendered frames (RGB + depth) per second of rendering wall time [1/s]."""
        return self.frames / self.render_s if self.render_s > 0 else float("nan")

    def to_dict(self) -> dict:
        """JSON-ready form (``praxis synth --json``)."""
        return {"path": str(self.path), "task": self.task, "frames": self.frames, "duration_s": self.duration_s,
                "render_s": round(self.render_s, 3), "total_s": round(self.total_s, 3),
                "rendered_fps": round(self.rendered_fps, 2), "size_bytes": self.size_bytes}


def prepare(task_name: str, options: SynthOptions):
    """The task definition, layout and demo script of a synthetic demonstration.

    Raises:
        UnknownNameError: ``task_name`` is not a task.
    """
    from praxis_cli import tasks

    task = tasks.get_task(task_name)
    layout_rng, _ = rngs(options.seed)
    layout = task.default_layout() if options.layout == "default" else tasks.random_layout(task, layout_rng)
    return task, layout, tasks.demo_script(task, layout, speed=options.speed)


def rngs(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """Independent (layout, depth noise) generators derived from one seed."""
    layout_seq, noise_seq = np.random.SeedSequence(seed).spawn(2)
    return np.random.default_rng(layout_seq), np.random.default_rng(noise_seq)


def synthesize(task_name: str, out_path: str | Path, options: SynthOptions | None = None,
               progress: Progress | None = None) -> SynthSummary:
    """Render one scripted demonstration of a task and write it as a ROS 2 MCAP.

    Args:
        task_name: One of ``praxis_cli.tasks.TASK_NAMES``.
        out_path: Output ``.mcap`` path (written atomically).
        options: Rendering options (defaults: 640x480 at 15 fps, default layout, seed 0).
        progress: Called with (frames done, frames total) after each frame.

    Returns:
        What was written.

    Raises:
        UnknownNameError: Unknown task.
        InvalidInputError: Bad options.
    """
    from praxis_cli import tasks
    from praxis_cli.recording.writer import RecordingWriter

    started = time.perf_counter()
    options = options or SynthOptions()
    task, layout, script = prepare(task_name, options)
    _, noise_rng = rngs(options.seed)
    model = HandModel(options.hand_length_m)
    intrinsics = cam.head_intrinsics(options.width, options.height, fov_scale=options.fov_scale)
    spec = tasks.build_scene(task, layout)
    hands = add_demo_elements(spec, hand_sides(script), model, intrinsics, skin_tone=options.skin_tone,
                              lighting=options.lighting)
    n_frames = frame_count(script.duration_s, options.fps, options.max_duration_s)
    fmt = "raw" if options.raw else None
    writer = RecordingWriter(out_path, color_format=fmt or "jpeg", depth_format=fmt or "compressedDepth",
                             jpeg_quality=options.jpeg_quality)
    render_s = 0.0
    with writer, DemoRenderer(spec, hands, model, intrinsics) as renderer:
        _write_static(writer, intrinsics)
        pending = _timed_messages(task, script)
        for k in range(n_frames):
            state = sample_frame(script, layout, k, options.fps)
            pending = _flush(writer, pending, state.t_ns)
            t0 = time.perf_counter()
            rgb, depth_m = renderer.render(state)
            render_s += time.perf_counter() - t0
            rgb = cam.lens_blur(rgb, options.lens_blur)
            depth_m = d435_noise(depth_m, noise_rng) if options.noise else depth_m
            writer.write_rgbd(state.t_ns, rgb, depth_to_mm(depth_m))
            message = gt.frame_message(state, model, cam.T_robot_camera(), intrinsics, renderer.owner_image())
            writer.write_json(gt.FRAME_TOPIC, state.t_ns, message, "praxis.synth.GroundTruthFrame", gt.FRAME_SCHEMA)
            if progress is not None:
                progress(k + 1, n_frames)
        _flush(writer, pending, None)
    path = Path(out_path)
    return SynthSummary(path, task.name, n_frames, (n_frames - 1) / options.fps, render_s,
                        time.perf_counter() - started, path.stat().st_size)


def _write_static(writer, intrinsics) -> None:
    from praxis_cli.recording.topics import CAMERA_LINK, ROBOT_ROOT_FRAME, T_optical_camera_link

    T_robot_camera_link = cam.T_robot_camera() @ T_optical_camera_link()
    writer.write_static(intrinsics, [(ROBOT_ROOT_FRAME, CAMERA_LINK, T_robot_camera_link)], START_NS)


def _timed_messages(task, script) -> list[tuple[int, str, dict, str, dict]]:
    """(t_ns, topic, payload, schema name, schema) of every step and event, in time order."""
    arms = {s.name: s.arm for s in task.steps}
    out = []
    for k, step in enumerate(script.steps):
        msg = gt.step_message(k, step, arms.get(step[2], "both"), START_NS)
        out.append((msg["t_start_ns"], gt.STEPS_TOPIC, msg, "praxis.synth.GroundTruthStep", gt.STEP_SCHEMA))
    for event in script.events:
        msg = gt.event_message(event, START_NS)
        out.append((msg["t_ns"], gt.EVENTS_TOPIC, msg, "praxis.synth.GroundTruthEvent", gt.EVENT_SCHEMA))
    return sorted(out, key=lambda m: (m[0], m[1], m[2].get("index", 0)))


def _flush(writer, pending: list, until_ns: int | None) -> list:
    """Write the pending messages stamped before ``until_ns`` (all when None); return the rest."""
    due = [m for m in pending if until_ns is None or m[0] <= until_ns]
    for t_ns, topic, payload, schema_name, schema in due:
        writer.write_json(topic, t_ns, payload, schema_name, schema)
    return pending[len(due):]
