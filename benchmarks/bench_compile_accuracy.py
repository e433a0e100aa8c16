"""Compile accuracy against the ground truth of synthetic demos (``praxis synth``, docs/SYNTH.md).

    python benchmarks/bench_compile_accuracy.py [DEMO.mcap ...] [--gt-hands]

Default demos: the five sample demos (sample_demos/). Each demo's task is read from its file name
(``<task>*.mcap``). Per demo and arm: wrist position [mm] and rotation [deg] error of the compiled EE
trajectory (median, p95) over all trajectory samples and at the verified, unrepaired keyframes; finger angle
error [deg] and motor command error [/1000] at the keyframes; the distance of every ground-truth
contact/release of that arm to its nearest keyframe [frames]; object pose error at the keyframes
(position [mm], rotation [deg]); reconstruction error [cm]; K selected/verified. Per demo: step-start
errors [s], repairs and drops, wall time. A demo that does not compile (exit 3) is listed with its error.
``--gt-hands`` replaces MediaPipe by the ground-truth hands (geometry only).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from praxis_cli.compile import CompileOptions, compile_demo  # noqa: E402
from praxis_cli.compile.retarget import motor_commands, retarget_angles  # noqa: E402
from praxis_cli.compile.se3_batch import so3_exp  # noqa: E402
from praxis_cli.errors import PraxisError  # noqa: E402
from praxis_cli.geometry import SE3  # noqa: E402
from praxis_cli.tasks import TASK_NAMES  # noqa: E402
from tests.compile.gt_hands import GroundTruthEstimator, read_ground_truth, tracks_from_ground_truth  # noqa: E402

SAMPLES = ("hand_over", "pour_water", "pull_drawer", "open_lid", "manipulate_pipette")
COLUMNS = ("pos_all", "rot_all", "pos_kf", "rot_kf", "finger", "motor", "obj_pos", "obj_rot")


def _rot_deg(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    c = (np.trace(np.swapaxes(Ra, -1, -2) @ Rb, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def _stats(x: np.ndarray) -> str:
    x = np.asarray(x, dtype=float)
    return "    n/a     " if len(x) == 0 else f"{np.median(x):5.1f} {np.percentile(x, 95):6.1f}"


def _pose(d: dict) -> np.ndarray:
    return SE3.from_quat_wxyz_xyz(d["wxyz"], d["xyz"]).as_matrix()


def _object_errors(kfs: list, gt_frames: list) -> tuple[np.ndarray, np.ndarray]:
    """Position [mm] and rotation [deg] errors of every object pose stored at the keyframes."""
    pos, rot = [], []
    for k in kfs:
        truth = {o["name"]: _pose(o["T_robot_object"]) for o in gt_frames[k.frame_index]["objects"]}
        for name, pose in k.object_poses.items():
            if name in truth:
                T = pose.to_se3().as_matrix()
                pos.append(1e3 * np.linalg.norm(T[:3, 3] - truth[name][:3, 3]))
                rot.append(_rot_deg(T[:3, :3], truth[name][:3, :3]))
    return np.array(pos), np.array(rot)


def _arm(result, side: str, arm: dict, truth, gt: dict, T_rc: np.ndarray) -> dict:
    t_s = np.asarray(arm["t_s"])
    frames = np.clip(np.searchsorted(truth.t_s, t_s - 1e-6), 0, len(truth.t_s) - 1)
    T_true = T_rc @ truth.T_camera_wrist[frames]
    R_all = so3_exp(np.asarray(arm["wrist_rotvec"]))
    kfs = getattr(result.skill.arms, side)
    kf_frames = np.array([k.frame_index for k in kfs], dtype=int)
    T_kf = np.stack([k.T_robot_ee.to_se3().as_matrix() for k in kfs]) if kfs else np.zeros((0, 4, 4))
    T_kf_true = T_rc @ truth.T_camera_wrist[kf_frames]
    unrepaired = np.array([not k.verification.repaired for k in kfs], dtype=bool)
    a_true = retarget_angles(truth.angles_deg[kf_frames])
    a_kf = np.array([k.hand_angles_deg for k in kfs]).reshape(-1, 11)
    m_kf = np.array([k.motor_commands for k in kfs]).reshape(-1, 6)
    fps = (len(truth.t_s) - 1) / max(truth.t_s[-1], 1e-9)
    events = [e for e in gt["events"] if e["side"] == side]
    gaps = [float(np.min(np.abs(kf_frames - e["t_s"] * fps))) if len(kf_frames) else np.inf for e in events]
    obj_pos, obj_rot = _object_errors(kfs, gt["frames"])
    return {"pos_all": 1e3 * np.linalg.norm(np.asarray(arm["wrist_xyz"]) - T_true[:, :3, 3], axis=1),
            "rot_all": _rot_deg(R_all, T_true[:, :3, :3]),
            "pos_kf": (1e3 * np.linalg.norm(T_kf[:, :3, 3] - T_kf_true[:, :3, 3], axis=1))[unrepaired],
            "rot_kf": _rot_deg(T_kf[:, :3, :3], T_kf_true[:, :3, :3])[unrepaired],
            "finger": np.abs(a_kf - a_true).ravel(), "motor": np.abs(m_kf - motor_commands(a_true)).ravel(),
            "obj_pos": obj_pos, "obj_rot": obj_rot, "event_gap_frames": gaps,
            "rec_mean_cm": 100 * arm["reconstruction"]["position_mean_m"],
            "K": (arm["K_selected"], arm["K_verified"])}


def evaluate(path: Path, task: str, gt_hands: bool) -> dict:
    """Compile one demo and compare with its ground truth."""
    t0 = time.perf_counter()
    result = compile_demo(path, CompileOptions(task=task), GroundTruthEstimator(path) if gt_hands else None)
    wall = time.perf_counter() - t0
    gt = read_ground_truth(path)
    truth = {s.value: t for s, t in tracks_from_ground_truth(gt, require_in_view=False).items()}
    T_rc = result.skill.camera.T_robot_camera.to_se3().as_matrix()
    rep = result.report
    out = {"wall_s": wall, "frames": rep["frames"], "detection": rep["detection_rates"]}
    for side, arm in rep["arms"].items():
        out[side] = _arm(result, side, arm, truth[side], gt, T_rc)
    truth_starts = [s["t_start_s"] for s in gt["steps"]][1:]
    out["step_error_s"] = np.abs(np.array(rep["step_starts_s"]) - truth_starts) if truth_starts else []
    out["repaired"], out["dropped"] = rep["repaired"], rep["dropped"]
    return out


def _task_of(path: Path) -> str | None:
    return next((t for t in sorted(TASK_NAMES, key=len, reverse=True) if path.name.startswith(t)), None)


def _print_demo(path: Path, r: dict) -> None:
    for side in ("left", "right"):
        if side not in r:
            continue
        a = r[side]
        gaps = a["event_gap_frames"]
        gap = f"{max(gaps):4.0f}" if gaps else " n/a"
        cells = "  ".join(_stats(a[c]) for c in COLUMNS)
        print(f"{path.stem[:18]:18s} {side:5s} {cells}  {gap}  {a['rec_mean_cm']:5.2f}  {a['K'][0]:3d}/{a['K'][1]:<3d}")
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
    args = parser.parse_args()
    print("median p95 per column; pos [mm], rot [deg], finger [deg], motor [/1000], gap = worst "
          "contact/release-to-keyframe [frames], rec = reconstruction mean [cm]")
    head = "  ".join(f"{c:>12s}" for c in COLUMNS)
    print(f"{'demo':18s} {'arm':5s} {head}   gap    rec  K sel/ver")
    for path in args.demos:
        try:
            r = evaluate(path, _task_of(path), args.gt_hands)
        except PraxisError as err:
            print(f"{path.stem[:18]:18s} does not compile: {err}")
            continue
        _print_demo(path, r)


if __name__ == "__main__":
    main()
