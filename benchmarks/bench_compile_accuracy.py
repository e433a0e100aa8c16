"""Compile accuracy against the ground truth of synthetic demos (``praxis synth``, docs/SYNTH.md).

    python benchmarks/bench_compile_accuracy.py [DEMO.mcap ...] [--gt-hands] [--variants [--work DIR]]

Default demos: the five sample demos (sample_demos/). Each demo's task is read from its file name
(``<task>*.mcap``). Per demo and arm: wrist position [mm] and rotation [deg] error of the compiled EE
trajectory (median, p95) over all trajectory samples and at the verified, unrepaired keyframes; finger angle
error [deg] and motor command error [/1000] at the keyframes; the distance of every ground-truth
contact/release of that arm to its nearest keyframe [frames]; object pose error at the keyframes
(position [mm], rotation [deg]); reconstruction error [cm]; K selected/verified. Per demo: step-start
errors [s], repairs and drops, wall time. A demo that does not compile (exit 3) is listed with its error.
``--gt-hands`` replaces MediaPipe by the ground-truth hands (geometry only). ``--variants`` adds, for each task
of the demos given, renders with a smaller and a larger hand, dim light on dark skin, and 1.5x the motion speed
(``VARIANTS``; rendered once into ``--work``, 1-3 min each, then reused). Last, the targets of issue 4 each arm
misses (``tests/compile/accuracy.TARGETS``) and how many arms meet each.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from praxis_cli.errors import PraxisError  # noqa: E402
from praxis_cli.tasks import TASK_NAMES  # noqa: E402
from scripts.make_sample_demos import COMMON, SAMPLES  # noqa: E402
from tests.compile.accuracy import COLUMNS, TARGETS, evaluate, missed  # noqa: E402
from tests.compile.gt_hands import GroundTruthEstimator  # noqa: E402

VARIANTS: dict[str, tuple[str, ...]] = {
    "small_hand": ("--hand-length", "0.16"),
    "large_hand": ("--hand-length", "0.21"),
    "dim_dark": ("--lighting", "dim", "--skin-tone", "dark"),
    "fast": (),  # 1.5 x the sample's speed: set in variant_argv
}
"""Renders beside the samples (``--variants``): hand sizes, lighting and skin, speed (``praxis synth``)."""


def _stats(x: np.ndarray) -> str:
    x = np.asarray(x, dtype=float)
    return "    n/a     " if len(x) == 0 else f"{np.median(x):5.1f} {np.percentile(x, 95):6.1f}"


def variant_argv(task: str, variant: str, out: Path) -> list[str]:
    """The ``praxis synth`` arguments of one variant: the sample's, with the variant's changes."""
    flags = dict(zip(SAMPLES[task][::2], SAMPLES[task][1::2], strict=True))  # the samples' flag-value pairs
    speed = float(flags.pop("--speed", "1")) * (1.5 if variant == "fast" else 1.0)
    sample = [a for pair in flags.items() for a in pair]
    return ["synth", task, "--out", str(out), *COMMON, "--speed", f"{speed:g}", *sample, *VARIANTS[variant]]


def rendered_variants(tasks: list[str], work: Path) -> list[Path]:
    """Each task's variant renders under ``work`` (rendered once; an existing file is reused)."""
    from praxis_cli.cli.app import main as praxis

    work.mkdir(parents=True, exist_ok=True)
    paths = []
    for task in tasks:
        for variant in VARIANTS:
            out = work / f"{task}__{variant}.mcap"
            if not out.exists() and praxis(variant_argv(task, variant, out)) != 0:
                raise SystemExit(f"rendering {out.name} failed")
            paths.append(out)
    return paths


def _task_of(path: Path) -> str | None:
    return next((t for t in sorted(TASK_NAMES, key=len, reverse=True) if path.name.startswith(t)), None)


def _print_targets(rows: list[tuple[str, dict]]) -> None:
    """Which targets each arm misses, then how many arms meet each target."""
    print("\ntargets missed per arm (issue 4, section 9):")
    for name, errors in rows:
        print(f"  {name:34s} {', '.join(missed(errors)) or 'none'}")
    print("arms meeting each target; the statistic over every arm's samples pooled:")
    for t in TARGETS:
        met = sum(not missed(e, (t,)) for _, e in rows)
        pooled = t.value({t.column: np.concatenate([np.ravel(e[t.column]) for _, e in rows])}) if rows else np.nan
        print(f"  {t.label():28s} {met:2d} of {len(rows)}   pooled {pooled:6.1f}")


def _print_demo(path: Path, r: dict) -> None:
    for side in ("left", "right"):
        if side not in r:
            continue
        a = r[side]
        gaps = a["event_gap_frames"]
        gap = f"{max(gaps):4.0f}" if gaps else " n/a"
        cells = "  ".join(_stats(a[c]) for c in COLUMNS)
        print(f"{path.stem[:30]:30s} {side:5s} {cells}  {gap}  {a['rec_mean_cm']:5.2f}  {a['K'][0]:3d}/{a['K'][1]:<3d}")
    drops = [f"{d['side'][0]}@{d['t_s']:.2f}s: {d['reasons'][0][:70] if d['reasons'] else ''}" for d in r["dropped"]]
    rates = ", ".join(f"{s} {100 * v:.0f}%" for s, v in r["detection"].items())
    print(f"   detection {rates}; steps |start error| [s] {np.round(r['step_error_s'], 2).tolist()}; "
          f"repaired {r['repaired']}, dropped {len(r['dropped'])}; {r['frames']} frames in {r['wall_s']:.1f} s")
    for d in drops:
        print(f"     dropped {d}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("demos", nargs="*", type=Path,
                        default=[ROOT / "sample_demos" / f"{t}.mcap" for t in SAMPLES])
    parser.add_argument("--gt-hands", action="store_true", help="ground-truth hands instead of MediaPipe")
    parser.add_argument("--variants", action="store_true",
                        help="also the variant renders of each sample task (VARIANTS; rendered once into --work)")
    parser.add_argument("--work", type=Path, default=ROOT / "out" / "bench_compile_accuracy")
    args = parser.parse_args()
    if args.variants:
        args.demos += rendered_variants([t for t in SAMPLES if any(_task_of(d) == t for d in args.demos)], args.work)
    print("median p95 per column; pos [mm], rot [deg], finger [deg], motor [/1000], gap = worst "
          "contact/release-to-keyframe [frames], rec = reconstruction mean [cm]")
    head = "  ".join(f"{c:>12s}" for c in COLUMNS)
    print(f"{'demo':30s} {'arm':5s} {head}   gap    rec  K sel/ver")
    rows = []
    for path in args.demos:
        task = _task_of(path)
        try:
            r = evaluate(path, task, GroundTruthEstimator(path) if args.gt_hands else None)
        except PraxisError as err:
            print(f"{path.stem[:30]:30s} does not compile: {err}")
            continue
        _print_demo(path, r)
        rows += [(f"{path.stem} {side}", r[side]) for side in ("left", "right") if side in r]
    _print_targets(rows)


if __name__ == "__main__":
    main()
