"""Regenerate skills/: compile each sample demo (sample_demos/, default settings) into ``skills/<task>.skill.json``.

Usage: python scripts/make_sample_skills.py [--out DIR] [--report-root DIR] [TASK ...]
Each skill is exactly what ``praxis compile sample_demos/<task>.mcap --task <task> --out ...`` writes; the
compile report (JSON with timings, and HTML) goes to ``out/sample_skills/<task>/`` (git-ignored), never to
skills/. Compile is seeded and deterministic, so a rerun gives byte-identical skills on the same software stack.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TASKS = ("hand_over", "pour_water", "pull_drawer", "open_lid", "manipulate_pipette")


def compile_argv(task: str, out_dir: Path, report_root: Path | None) -> list[str]:
    """The ``praxis`` argument list that compiles one sample demo."""
    argv = ["compile", str(ROOT / "sample_demos" / f"{task}.mcap"), "--task", task,
            "--out", str(out_dir / f"{task}.skill.json")]
    return argv + (["--report-dir", str(report_root / task)] if report_root is not None else [])


def main(argv: list[str] | None = None) -> int:
    """Compile the samples (all, or the named tasks; each even after a failure); returns the first non-zero code."""
    from praxis_cli.cli.app import main as praxis

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "skills")
    parser.add_argument("--report-root", type=Path, default=ROOT / "out" / "sample_skills")
    parser.add_argument("tasks", nargs="*", default=list(TASKS))
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    codes = [praxis(compile_argv(task, args.out, args.report_root)) for task in args.tasks]
    return next((code for code in codes if code), 0)


if __name__ == "__main__":
    sys.exit(main())
