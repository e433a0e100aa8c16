"""``praxis probe RECORDING``: the topics of a recording and what ``praxis compile`` would use from it."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from praxis_cli.cli.console import print_json, stderr_console

RecordingArg = Annotated[Path, typer.Argument(help="MCAP recording (or a rosbag2 folder holding one).")]
TopicOpt = Annotated[str | None, typer.Option(help="Use this topic instead of the one found by schema.")]
FileOpt = Annotated[Path | None, typer.Option(help="JSON calibration file (docs/RECORDINGS.md).")]


def probe(
    recording: RecordingArg,
    color_topic: TopicOpt = None,
    depth_topic: TopicOpt = None,
    camera_info_topic: TopicOpt = None,
    robot_frame: Annotated[str, typer.Option(help="Root frame of the camera extrinsic.")] = "pelvis",
    intrinsics: FileOpt = None,
    extrinsic: FileOpt = None,
    json_output: Annotated[bool, typer.Option("--json", help="Print one JSON document on stdout.")] = False,
) -> None:
    """List topics, types, rates, resolutions and the time range, and what compile would use or is missing."""
    from praxis_cli.recording.probe import probe as probe_recording
    from praxis_cli.recording.reader import ReadOptions

    options = ReadOptions(
        color_topic=color_topic,
        depth_topic=depth_topic,
        camera_info_topic=camera_info_topic,
        robot_frame=robot_frame,
        intrinsics_file=intrinsics,
        extrinsic_file=extrinsic,
    )
    result = probe_recording(recording, options)
    if json_output:
        print_json(result.to_dict())
    else:
        _show(result.to_dict())
    if not result.ready:
        from praxis_cli.errors import RecordingError

        raise RecordingError(f"compile could not use {recording}: {result.missing[0]}")


def _show(doc: dict[str, Any]) -> None:
    from rich.table import Table

    console = stderr_console()
    table = Table(title=f"{doc['path']} (profile {doc['profile'] or 'none'!r}, {doc['duration_s']} s)")
    for column in ("topic", "schema", "count", "rate [Hz]", "image", "role"):
        table.add_column(column, justify="right" if column in ("count", "rate [Hz]") else "left")
    for row in doc["topics"]:
        table.add_row(
            row["topic"], row["schema"], str(row["count"]), f"{row['rate_hz']:.2f}", row["image"], row["role"]
        )
    console.print(table)
    console.print(f"time range: {doc['start_ns']} .. {doc['end_ns']} ns")
    for note in doc["notes"]:
        console.print(f"note: {note}")
    uses = doc["uses"]
    console.print("compile would use: " + ", ".join(f"{k} {v or 'MISSING'}" for k, v in uses.items()))
    for line in doc["missing"]:
        console.print(f"missing: {line}")
