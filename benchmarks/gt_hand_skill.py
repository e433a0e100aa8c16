"""Compile a sample demo with its ground-truth hands instead of MediaPipe: the skill a perfect hand tracker gives.

    python benchmarks/gt_hand_skill.py TASK OUT.skill.json

The synthetic demos (docs/SYNTH.md) carry their rendered hands' landmarks; compiled from those
(``tests/compile/gt_hands.GroundTruthEstimator``) the skill has the geometry, keyframes, retargeting,
objects and verification of the real pipeline and no hand-tracking error. Running it next to the MediaPipe
skill (``benchmarks/bench_run.py OUT.skill.json --task TASK --trials 33``) measures how much of the
simulator's failures come from the hand tracking. Prints K per arm, repairs and drops.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from praxis_cli.compile import CompileOptions, compile_demo  # noqa: E402
from praxis_cli.schema.io import save_skill  # noqa: E402
from tests.compile.gt_hands import GroundTruthEstimator  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task")
    parser.add_argument("out", type=Path)
    args = parser.parse_args()
    demo = ROOT / "sample_demos" / f"{args.task}.mcap"
    result = compile_demo(demo, CompileOptions(task=args.task), GroundTruthEstimator(demo))
    save_skill(result.skill, args.out)
    arms = result.skill.arms
    print(f"{args.out}: K left {len(arms.left)}, right {len(arms.right)}; repaired {result.report['repaired']}, "
          f"dropped {len(result.report['dropped'])}")


if __name__ == "__main__":
    main()
