"""`praxis validate` wall time on a 40-keyframe bimanual skill, interpreter start included (target <= 1 s).

Usage: python benchmarks/bench_validate.py [--runs 5]
The skill is built from forward kinematics of a collision-free random walk (tests/skill_builder.py).
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from praxis_cli.schema import save_skill  # noqa: E402
from tests.skill_builder import build_skill  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    praxis = shutil.which("praxis") or sys.exit("praxis is not on PATH (activate the venv)")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "skill.json"
        save_skill(build_skill(n_per_arm=20, seed=0), path)
        times = []
        for _ in range(args.runs):
            t0 = time.perf_counter()
            code = subprocess.run([praxis, "validate", str(path)], capture_output=True).returncode
            times.append(time.perf_counter() - t0)
            assert code == 0, f"validate exited {code}"
    print(f"praxis validate, 40 keyframes (20 per arm), {args.runs} runs: "
          f"median {statistics.median(times):.3f} s, max {max(times):.3f} s (target <= 1 s)")


if __name__ == "__main__":
    main()
