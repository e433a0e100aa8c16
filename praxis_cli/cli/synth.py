"""``praxis synth TASK --out DEMO.mcap``: render a scripted demonstration as a realsense-like MCAP."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from praxis_cli.cli.console import print_json, stderr_console


def synth(
    task: Annotated[str, typer.Argument(
        help="Task name (hand_over, pour_water, pull_drawer, open_lid, manipulate_pipette).")],
    out: Annotated[Path, typer.Option("--out", help="Output MCAP file.")],
    seed: Annotated[int, typer.Option(help="Seed of every random draw (layout, depth noise).")] = 0,
    hand_length: Annotated[float, typer.Option("--hand-length", help="Wrist to middle fingertip [m].")] = 0.185,
    skin_tone: Annotated[str, typer.Option("--skin-tone", help="light, medium, tan, brown or dark.")] = "medium",
    lighting: Annotated[str, typer.Option(help="studio, dim, warm or window.")] = "studio",
    speed: Annotated[float, typer.Option(help="Motion speed multiplier (0.25..4).")] = 1.0,
    width: Annotated[int, typer.Option(help="Image width [px] (<= 1280).")] = 640,
    height: Annotated[int, typer.Option(help="Image height [px] (<= 720).")] = 480,
    fps: Annotated[float, typer.Option(help="Frame rate [1/s] (<= 30).")] = 15.0,
    fov_scale: Annotated[float, typer.Option("--fov-scale", help="Focal length multiplier (1 = D435i).")] = 1.0,
    noise: Annotated[bool, typer.Option("--noise/--no-noise", help="D435-like depth noise.")] = False,
    layout: Annotated[str, typer.Option(help="default or random (seeded).")] = "default",
    raw: Annotated[bool, typer.Option("--raw", help="Raw Image messages instead of JPEG + compressedDepth.")] = False,
    jpeg_quality: Annotated[int, typer.Option("--jpeg-quality", help="JPEG quality 1..100.")] = 90,
    lens_blur: Annotated[
        float, typer.Option("--lens-blur", help="Colour lens blur sigma [px per 320 px of width]; 0 = sharp.")
    ] = 1.0,
    duration: Annotated[float | None, typer.Option(help="Stop after this many seconds.")] = None,
    json_out: Annotated[bool, typer.Option("--json", help="Print a JSON summary on stdout.")] = False,
) -> None:
    """Render TASK's scripted demonstration (RGB + depth + ground truth) to an MCAP recording."""
    from praxis_cli.synth.generator import synthesize
    from praxis_cli.synth.options import SynthOptions

    options = SynthOptions(seed=seed, hand_length_m=hand_length, skin_tone=skin_tone, lighting=lighting,
                           speed=speed, width=width, height=height, fps=fps, fov_scale=fov_scale, noise=noise,
                           layout=layout, raw=raw, jpeg_quality=jpeg_quality, max_duration_s=duration,
                           lens_blur=lens_blur)
    console = stderr_console()

    def progress(done: int, total: int) -> None:
        if done == total or done % 30 == 0:
            console.print(f"synth {task}: frame {done}/{total}")

    summary = synthesize(task, out, options, progress=progress)
    console.print(f"wrote {summary.path} ({summary.frames} frames, {summary.size_bytes / 1e6:.2f} MB, "
                  f"{summary.rendered_fps:.1f} rendered frames/s)")
    if json_out:
        print_json(summary.to_dict())
