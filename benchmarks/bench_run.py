"""Step-wise success over randomised layouts, Avg. Len., real-time factor and per-tick compute of `praxis run`.

Usage: python benchmarks/bench_run.py SKILL.json --task hand_over [--trials 3] [--backend sim]
       [--start-distance 3] [--approach straight] [--perception oracle] [--set FIELD=VALUE ...] [--details]
       [--only I,J,...]
       python benchmarks/bench_run.py scripted --task hand_over ...

``scripted`` runs the task's own scripted demonstration at its default layout as the skill (its wrist
waypoints as EE keyframes, ``tests/runtime/fakes.task_skill``), which measures the runtime apart from compile.
The step table is the verifier's; after each trial the simulator's ground truth is checked for a task object
fallen over (``attempt.fallen_objects``), and full successes that end so are counted as false; the full
successes whose last keyframe passed only because its checks stayed uncertain are counted too
(``RunResult.ends_unverified``).
"""

from __future__ import annotations

import argparse
import itertools
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from praxis_cli import backends
from praxis_cli.runtime.attempt import fallen_objects
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.executor import demo_object_poses
from praxis_cli.runtime.interface import BackendOptions
from praxis_cli.runtime.result import average_length, format_table
from praxis_cli.runtime.session import SessionOptions, run_skills, start_pose
from praxis_cli.schema import load_skill
from praxis_cli.tasks import get_task, layout_sequence

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.runtime.fakes import task_skill  # noqa: E402


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("skill")
    p.add_argument("--task", required=True)
    p.add_argument("--trials", type=int, default=3)
    p.add_argument("--backend", default="sim")
    p.add_argument("--start-distance", type=float, default=3.0)
    p.add_argument("--approach", default="straight")
    p.add_argument("--perception", default="oracle")
    p.add_argument("--details", action="store_true", help="print each trial's first failed step and its reason")
    p.add_argument("--only", default="", metavar="I,J,...",
                   help="run only these trials (the layouts are still drawn in order, so trial i is the same layout)")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a numeric or boolean RunConfig field, e.g. --set wrap_clearance_m=0.01; a dotted "
                        "name reaches a nested one, e.g. --set calibration.align_heading=false")
    a = p.parse_args()
    base = RunConfig(navigate=a.start_distance > 0)
    for item in a.set:
        base = _override(base, *item.split("=", 1))
    task = get_task(a.task)
    skill = task_skill(a.task) if a.skill == "scripted" else load_skill(a.skill)
    results, only, false_success = [], _trials(p, a.only, a.trials), 0
    first_seen = demo_object_poses(skill)
    for trial, layout in enumerate(itertools.islice(layout_sequence(task), a.trials)):
        if trial not in only:
            continue
        options = BackendOptions(seed=trial, start=start_pose(a.start_distance, a.approach, trial),
                                 camera=a.perception == "camera")
        backend = backends.make_backend(a.backend, task, layout, options)
        with backend:
            results.append(run_skills(backend, task, [skill], base,
                                      SessionOptions(perception=a.perception)))
            fallen = fallen_objects(first_seen, backend.object_poses())
        lying = ", ".join(f"the {n} lies {np.degrees(t):.0f} deg over" for n, t in fallen.items())
        false_success += bool(results[-1].success and fallen)
        if a.details:
            failed = next((st for st in results[-1].steps if not st.success), None)
            unverified = ", its last keyframe advanced unverified" if results[-1].ends_unverified else ""
            outcome = "all steps" + unverified if failed is None else f"{failed.name}: {failed.detail}"
            print(f"trial {trial}: {outcome}" + (f" (simulator at the end: {lying})" if fallen else ""))
    print(format_table(results))
    print(f"ground truth: {false_success} of the full successes end with an object fallen over (> 45 deg)")
    unverified = sum(r.success and r.ends_unverified for r in results)
    print(f"verifier: {unverified} of the full successes end on a keyframe advanced after uncertain checks")
    sim, wall = sum(r.sim_time_s for r in results), sum(r.wall_time_s for r in results)
    print(f"Avg. Len. {average_length(results):.2f}; real-time factor {sim / wall:.2f}x")
    med = np.median([r.compute_ms[0] for r in results])
    p99 = np.max([r.compute_ms[1] for r in results])
    print(f"runtime compute per 50 Hz tick (excl. physics/rendering): median {med:.3f} ms, p99 {p99:.3f} ms")


def _trials(parser: argparse.ArgumentParser, only: str, trials: int) -> set[int]:
    """The trial numbers of ``--only`` (all ``trials`` when empty); a parser error for anything else."""
    if not only:
        return set(range(trials))
    items = [i.strip() for i in only.split(",")]
    if not all(i.isdigit() and int(i) < trials for i in items):
        parser.error(f"--only is {only!r}, expected trial numbers 0..{trials - 1} separated by commas")
    return {int(i) for i in items}


def _override(config: object, name: str, value: str) -> object:
    """``config`` with the (dotted) numeric or boolean field ``name`` set to ``value``, cast to the field's type."""
    head, _, rest = name.partition(".")
    current = getattr(config, head)
    if rest:
        new = _override(current, rest, value)
    elif isinstance(current, bool):
        if value.lower() not in ("true", "false", "1", "0"):
            raise SystemExit(f"--set {name}={value}: expected true, false, 1 or 0")
        new = value.lower() in ("true", "1")
    else:
        new = type(current)(value)
    return replace(config, **{head: new})  # type: ignore[type-var]


if __name__ == "__main__":
    main()
