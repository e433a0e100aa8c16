"""``praxis validate`` and ``praxis inspect``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape

from praxis_cli.cli.console import print_json, stderr_console
from praxis_cli.errors import ExitCode, PraxisError

SkillPaths = Annotated[list[Path], typer.Argument(help="Skill files (JSON) to check.", show_default=False)]
JsonFlag = Annotated[bool, typer.Option("--json", help="Print one JSON document on stdout.")]


def _check_one(path: Path, kin: Any, checker: Any) -> dict[str, Any]:
    from praxis_cli.schema import load_skill
    from praxis_cli.verification import check_skill

    try:
        report = check_skill(load_skill(path), str(path), kin=kin, checker=checker)
    except PraxisError as err:
        return {
            "source": str(path),
            "valid": False,
            "error": " ".join(str(err).split()),
            "exit_code": int(err.exit_code),
        }
    doc = report.to_dict()
    doc["exit_code"] = int(ExitCode.OK if report.valid else ExitCode.VERIFICATION_FAILED)
    return doc


def _overall(results: list[dict[str, Any]]) -> ExitCode:
    codes = {r["exit_code"] for r in results}
    for code in (ExitCode.INVALID_INPUT, ExitCode.VERIFICATION_FAILED):
        if code in codes:
            return code
    return ExitCode.OK


def _mm(metres: float) -> str:
    return "inf" if not math.isfinite(metres) else f"{metres * 1e3:.1f}"


_COLUMNS = ("arm", "kf", "t [s]", "step", "reach", "pos [mm]", "rot [deg]", "limits", "collision", "clear [mm]", "hand")


def _mark(ok: bool) -> str:
    return "[green]ok[/]" if ok else "[red]FAIL[/]"


def _row(kf: dict[str, Any]) -> tuple[str, ...]:
    return (
        kf["side"], str(kf["index"]), f"{kf['t_s']:.2f}", escape(kf["step"]), _mark(kf["reached"]),
        f"{kf['position_error_m'] * 1e3:.2f}", f"{math.degrees(kf['rotation_error_rad']):.2f}",
        _mark(kf["within_limits"]), _mark(kf["collision_free"]), _mm(kf["min_clearance_m"]), _mark(kf["hand_ok"]),
    )  # fmt: skip


def _print_table(doc: dict[str, Any]) -> None:
    """The human-readable report of one skill, on stderr."""
    from rich.table import Table

    console = stderr_console()
    if "error" in doc:
        console.print(f"[bold red]INVALID[/] {escape(doc['error'])}")
        return
    table = Table(title=f"{doc['source']} ({doc['task']})", title_justify="left")
    for col in _COLUMNS:
        table.add_column(escape(col), justify="right" if "[" in col or col == "kf" else "left")
    for kf in doc["keyframes"]:
        table.add_row(*_row(kf))
    console.print(table)
    bad_paths = sum(1 for p in doc["paths"] if not p["collision_free"])
    console.print(
        f"paths between keyframes: {len(doc['paths'])} checked, {bad_paths} colliding; "
        f"minimum clearance {_mm(doc['min_clearance_m'])} mm"
    )
    for line in doc["failures"]:
        console.print(f"[red]FAIL[/] {escape(line)}")
    console.print("[bold green]VALID[/]" if doc["valid"] else "[bold red]NOT VALID[/]")


def validate(skills: SkillPaths, json_output: JsonFlag = False) -> None:
    """Check skill files offline: schema, IK reach, joint limits, self-collision (keyframes and paths), hands.

    Exit 0 if every skill is valid, 3 if a file is unreadable or schema-invalid, 4 if verification failed.
    """
    from praxis_cli.kinematics.ik import ArmKinematics
    from praxis_cli.verification import skill_checker

    kin, checker = ArmKinematics(), skill_checker()
    results = [_check_one(path, kin, checker) for path in skills]
    if json_output:
        print_json({"skills": results, "exit_code": int(_overall(results))})
    else:
        for doc in results:
            _print_table(doc)
    raise typer.Exit(int(_overall(results)))


def inspect(
    skill: Annotated[Path, typer.Argument(help="Skill file to summarise.")], json_output: JsonFlag = False
) -> None:
    """Print a summary of a skill file: steps, keyframes per arm, objects."""
    from praxis_cli.schema import load_skill

    s = load_skill(skill)
    summary = {
        "source": str(skill),
        "task": s.task,
        "schema_version": s.schema_version,
        "steps": [
            {
                "name": st.name,
                "arm": st.arm,
                "keyframes": {
                    side: sum(1 for k in getattr(s.arms, side) if k.step == st.name)
                    for side in ("left", "right")
                },
            }
            for st in s.steps
        ],
        "keyframes": {"left": len(s.arms.left), "right": len(s.arms.right)},
        "objects": [{"name": o.name, "perception": o.perception.kind} for o in s.objects],
        "recording": s.provenance.recording,
        "praxis_version": s.provenance.praxis_version,
    }
    if json_output:
        print_json(summary)
        return
    console = stderr_console()
    console.print(
        f"[bold]{s.task}[/] ({s.schema_version}) from {s.provenance.recording}, praxis {s.provenance.praxis_version}"
    )
    console.print(f"keyframes: left {summary['keyframes']['left']}, right {summary['keyframes']['right']}")
    for st in summary["steps"]:
        console.print(
            f"  step {st['name']!r} ({st['arm']}): "
            f"left {st['keyframes']['left']}, right {st['keyframes']['right']} keyframes"
        )
    console.print("objects: " + ", ".join(f"{o['name']} ({o['perception']})" for o in summary["objects"]))
