"""``praxis compile DEMO.mcap --task TASK --out SKILL.json``."""

from __future__ import annotations

import contextlib
import math
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

from praxis_cli.cli.console import print_json, stderr_console

_Path = Annotated[Path | None, typer.Option(show_default=False)]


@contextlib.contextmanager
def _progress(enabled: bool):
    """A rich progress bar on stderr (only on a terminal); yields the (done, total) callback or None."""
    if not enabled:
        yield None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn("reading frames"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                  TimeRemainingColumn(), console=stderr_console(), transient=True) as bar:
        job = bar.add_task("frames", total=None)
        yield lambda done, total: bar.update(job, completed=done, total=total)


def _summary(result: Any, out: Path) -> dict[str, Any]:
    report = result.report
    return {
        "skill": str(out), "task": report["task"], "frames": report["frames"],
        "detection_rates": report["detection_rates"],
        "keyframes": {side: arm["K_verified"] for side, arm in report["arms"].items()},
        "reconstruction": {side: arm["reconstruction"] for side, arm in report["arms"].items()},
        "repaired": report["repaired"], "dropped": len(report["dropped"]),
        "step_starts_s": report["step_starts_s"],
    }


def compile_cmd(
    demo: Annotated[Path, typer.Argument(help="Demonstration recording (MCAP).", show_default=False)],
    task: Annotated[str, typer.Option("--task", help="Task name, e.g. hand_over.", show_default=False)],
    out: Annotated[Path, typer.Option("--out", help="Skill file to write (JSON).", show_default=False)],
    report_dir: _Path = None,
    extrinsic: Annotated[Path | None, typer.Option("--extrinsic", help="Camera mount JSON (docs/RECORDINGS.md).")] = (
        None
    ),
    intrinsics: Annotated[Path | None, typer.Option("--intrinsics", help="Colour intrinsics JSON.")] = None,
    hand_model: Annotated[Path | None, typer.Option("--hand-model", help="MediaPipe hand model file.")] = None,
    hand_track_topic: Annotated[str | None, typer.Option("--hand-track-topic", help="Recorded hand track.")] = None,
    object_track_topic: Annotated[
        str | None, typer.Option("--object-track-topic", help="Recorded object track (instead of ArUco).")
    ] = None,
    strict: Annotated[bool, typer.Option("--strict", help="Any dropped keyframe is an error (exit 4).")] = False,
    no_held_hands: Annotated[bool, typer.Option(
        "--no-held-hands", help="Do not complete hands hidden behind what they hold from the object's track.")] = False,
    seed: Annotated[int, typer.Option("--seed", help="Seed of every random choice.")] = 0,
    json_output: Annotated[bool, typer.Option("--json", help="Print a JSON summary on stdout.")] = False,
) -> None:
    """Compile one egocentric RGB-D demonstration into a verified keyframe skill.

    Exit 0 on success, 3 for bad input (no hands, a marker never seen, no depth at the wrist,
    inconsistent handedness, unreadable recording, a missing, empty or malformed track topic or one naming
    an unknown object), 4 when --strict and a keyframe was dropped.
    """
    from praxis_cli.compile import CompileOptions, compile_demo, write_outputs

    options = CompileOptions(task=task, extrinsic_file=extrinsic, intrinsics_file=intrinsics, hand_model=hand_model,
                             hand_track_topic=hand_track_topic, object_track_topic=object_track_topic,
                             strict=strict, held_hands=not no_held_hands, seed=seed)
    with _progress(sys.stderr.isatty()) as progress:
        result = compile_demo(demo, options, progress=progress)
    write_outputs(result, out, report_dir)
    summary = _summary(result, out)
    if json_output:
        print_json(summary)
        return
    console = stderr_console()
    for side, k in summary["keyframes"].items():
        rec = summary["reconstruction"][side]
        console.print(f"{side} arm: K = {k}, reconstruction mean {100 * rec['position_mean_m']:.2f} cm / "
                      f"{math.degrees(rec['rotation_mean_rad']):.2f} deg")
    console.print(f"repaired {summary['repaired']}, dropped {summary['dropped']}; wrote {out}")
