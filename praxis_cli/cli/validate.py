"""``praxis validate`` and ``praxis inspect`` (placeholder until the skill schema lands)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def validate(skills: Annotated[list[Path], typer.Argument(help="Skill files to check.")]) -> None:
    """Check skill files offline: schema, IK reach, joint limits, self-collision, hand constraints."""
    raise typer.Exit(1)


def inspect(skill: Annotated[Path, typer.Argument(help="Skill file to summarise.")]) -> None:
    """Print a summary of a skill file: steps, keyframes per arm, objects."""
    raise typer.Exit(1)
