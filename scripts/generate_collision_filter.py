"""Regenerate the committed self-collision filter and the shipped URDF/MJCF that embed it.

Usage: python scripts/generate_collision_filter.py [--samples N] [--seed S] [--check]

Writes praxis_cli/robots/data/collision_filter.json, g1_revo2.urdf and g1_revo2.xml (the MJCF lists the
filter's pairs as contact excludes). With --check, writes nothing and exits 1 if any file would change.
"""

from __future__ import annotations

import argparse
import sys

from praxis_cli.kinematics.filter_generation import DEFAULT_SAMPLES, DEFAULT_SEED, generate_collision_filter
from praxis_cli.robots.collision_filter import default_filter_path, write_atomic
from praxis_cli.robots.files import data_dir, model_files_text


def main(argv: list[str] | None = None) -> int:
    """Regenerate (or with --check, compare) the filter and model files; returns the exit code."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=DEFAULT_SAMPLES)
    parser.add_argument("--seed", type=int, default=DEFAULT_SEED)
    parser.add_argument("--check", action="store_true", help="only report whether the files are up to date")
    args = parser.parse_args(argv)
    filt = generate_collision_filter(args.samples, args.seed)
    texts = {default_filter_path(): filt.to_json()}
    texts.update({data_dir() / name: text for name, text in model_files_text(collision_filter=filt).items()})
    stale = [p for p, t in texts.items() if not p.exists() or p.read_text() != t]
    if args.check:
        for p in stale:
            print(f"out of date: {p}", file=sys.stderr)
        return 1 if stale else 0
    for path, text in texts.items():
        write_atomic(path, text)
    counts = {r: filt.reasons.count(r) for r in sorted(set(filt.reasons))}
    print(f"wrote {len(filt.pairs)} excluded pairs {counts} (samples={filt.samples}, seed={filt.seed})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
