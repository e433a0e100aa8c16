"""Compile accuracy against the ground truth of synthetic demos (``praxis synth``, docs/SYNTH.md).

    python benchmarks/bench_compile_accuracy.py DEMO.mcap [DEMO.mcap ...] [--task-from-name] [--gt-hands]

Each demo's task is read from its file name (``<task>*.mcap``). Prints, per demo: wrist position [mm] and
rotation [deg] error of the compiled EE trajectory (median, p95) over all valid frames and at the verified
keyframes, finger angle error [deg], motor command error [/1000], the distance of every ground-truth
contact/release to the nearest keyframe of that arm [frames], step-start error [s], reconstruction error,
K, repairs and drops. ``--gt-hands`` replaces MediaPipe by the ground-truth hands (geometry only).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from praxis_cli.compile import CompileOptions, compile_demo  # noqa: E402
from praxis_cli.compile.retarget import motor_commands, retarget_angles  # noqa: E402
from praxis_cli.tasks import TASK_NAMES  # noqa: E402
from tests.compile.gt_hands import GroundTruthEstimator, read_ground_truth, tracks_from_ground_truth  # noqa: E402


def _rot_deg(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    c = (np.trace(np.swapaxes(Ra, -1, -2) @ Rb, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def _stats(x: np.ndarray) -> str:
    x = np.asarray(x, dtype=float)
    return "n/a" if len(x) == 0 else f"{np.median(x):7.1f} {np.percentile(x, 95):7.1f}"


def evaluate(path: Path, task: str, gt_hands: bool) -> dict:
    """Compile one demo and compare with its ground truth."""
    t0 = time.perf_counter()
    result = compile_demo(path, CompileOptions(task=task), GroundTruthEstimator(path) if gt_hands else None)
    wall = time.perf_counter() - t0
    gt = read_ground_truth(path)
    truth = tracks_from_ground_truth(gt, require_in_view=False)
    T_rc = result.skill.camera.T_robot_camera.to_se3().as_matrix()
    rep = result.report
    out = {"wall_s": wall, "frames": rep["frames"]}
    for side, arm in rep["arms"].items():
        g = next(t for s, t in truth.items() if s.value == side)
        t_s = np.asarray(arm["t_s"])
        frames = np.searchsorted(g.t_s, t_s - 1e-6)
        T_true = T_rc @ g.T_camera_wrist[frames]
        xyz = np.asarray(arm["wrist_xyz"])
        pos = 1e3 * np.linalg.norm(xyz - T_true[:, :3, 3], axis=1)
        kfs = getattr(result.skill.arms, side)
        kf_frames = np.array([k.frame_index for k in kfs], dtype=int)
        T_kf = np.stack([k.T_robot_ee.to_se3().as_matrix() for k in kfs]) if kfs else np.zeros((0, 4, 4))
        T_kf_true = T_rc @ g.T_camera_wrist[kf_frames]
        unrepaired = np.array([not k.verification.repaired for k in kfs], dtype=bool)
        a_true = retarget_angles(g.angles_deg[kf_frames])
        a_kf = np.array([k.hand_angles_deg for k in kfs]).reshape(-1, 11)
        m_kf = np.array([k.motor_commands for k in kfs]).reshape(-1, 6)
        events = [e for e in gt["events"] if e["side"] == side]
        fps = (len(g.t_s) - 1) / max(g.t_s[-1], 1e-9)
        gaps = [float(np.min(np.abs(kf_frames - e["t_s"] * fps))) if len(kf_frames) else np.inf for e in events]
        kf_err = 1e3 * np.linalg.norm(T_kf[:, :3, 3] - T_kf_true[:, :3, 3], axis=1)
        out[side] = {"pos_all": pos, "pos_kf": kf_err[unrepaired],
                     "rot_kf": _rot_deg(T_kf[:, :3, :3], T_kf_true[:, :3, :3])[unrepaired],
                     "finger": np.abs(a_kf - a_true).ravel(), "motor": np.abs(m_kf - motor_commands(a_true)).ravel(),
                     "event_gap_frames": gaps, "rec_mean_cm": 100 * arm["reconstruction"]["position_mean_m"],
                     "K": (arm["K_selected"], arm["K_verified"])}
    truth_starts = [s["t_start_s"] for s in gt["steps"]][1:]
    out["step_error_s"] = np.abs(np.array(rep["step_starts_s"]) - truth_starts) if truth_starts else []
    out["repaired"], out["dropped"] = rep["repaired"], len(rep["dropped"])
    out["timings"] = rep["timings_s"]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("demos", nargs="+", type=Path)
    parser.add_argument("--gt-hands", action="store_true", help="ground-truth hands instead of MediaPipe")
    args = parser.parse_args()
    print("demo / arm            pos_all med p95 [mm]  pos_kf med p95  rot_kf med p95 [deg]  finger med p95 [deg]  "
          "motor med p95  worst event gap [frames]  rec mean [cm]  K sel/ver")
    for path in args.demos:
        task = next((t for t in sorted(TASK_NAMES, key=len, reverse=True) if path.name.startswith(t)), None)
        r = evaluate(path, task, args.gt_hands)
        for side in ("left", "right"):
            if side in r:
                a = r[side]
                gap = max(a["event_gap_frames"], default=float("nan"))
                print(f"{path.stem[:14]:14s} {side:5s}  {_stats(a['pos_all'])}      {_stats(a['pos_kf'])}  "
                      f"{_stats(a['rot_kf'])}         {_stats(a['finger'])}       {_stats(a['motor'])}   {gap:6.1f}"
                      f"                 {a['rec_mean_cm']:5.2f}          {a['K'][0]}/{a['K'][1]}")
        print(f"   steps |start error| [s]: {np.round(r['step_error_s'], 2).tolist()}; repaired {r['repaired']}, "
              f"dropped {r['dropped']}; {r['frames']} frames in {r['wall_s']:.1f} s; stages {r['timings']}")


if __name__ == "__main__":
    main()
