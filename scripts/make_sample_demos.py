"""Regenerate sample_demos/ bit for bit: one synthetic recording per task (see sample_demos/README.md).

Usage: python scripts/make_sample_demos.py [--out DIR] [TASK ...]
Each file is exactly what ``praxis synth`` writes for the arguments in SAMPLES (640x480, 15 fps, seed 0);
rendering is deterministic, so a rerun gives byte-identical files on the same software stack.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# task -> extra `praxis synth` arguments. Speeds keep every file under 8 MB (<= ~255 frames, ~31 KB each).
SAMPLES: dict[str, tuple[str, ...]] = {
    "hand_over": (),
    "pour_water": ("--speed", "1.75"),
    "pull_drawer": ("--speed", "1.2"),
    "open_lid": ("--speed", "1.35"),
    "manipulate_pipette": ("--speed", "1.35"),
}
COMMON = ("--seed", "0", "--width", "640", "--height", "480", "--fps", "15", "--jpeg-quality", "65")


def sample_argv(task: str, out_dir: Path) -> list[str]:
    """The ``praxis`` argument list that writes one sample."""
    return ["synth", task, "--out", str(out_dir / f"{task}.mcap"), *COMMON, *SAMPLES[task]]


def main(argv: list[str] | None = None) -> int:
    """Write the samples (all, or the named tasks); returns the first non-zero ``praxis`` exit code."""
    from praxis_cli.cli.app import main as praxis

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "sample_demos")
    parser.add_argument("tasks", nargs="*", default=list(SAMPLES))
    args = parser.parse_args(argv)
    for task in args.tasks:
        code = praxis(sample_argv(task, args.out))
        if code:
            return code
    return 0


if __name__ == "__main__":
    sys.exit(main())
