"""Test/benchmark utility: a compiled skill against the ground truth of its synthetic demo (docs/SYNTH.md).

Shared by ``benchmarks/bench_compile_accuracy.py`` (the full figures) and ``tests/compile/test_accuracy.py``
(regression bounds). Per arm: wrist position [mm] and rotation [deg] errors of the compiled EE trajectory over
all its samples and at the verified, unrepaired keyframes; finger angle [deg] and motor command [/1000] errors
at the keyframes; the distance [frames] from every ground-truth contact and release of the arm to its nearest
keyframe; object pose errors at the keyframes; the reconstruction error [cm]; K selected / verified.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from praxis_cli.compile import CompileOptions, compile_demo
from praxis_cli.compile.retarget import motor_commands, retarget_angles
from praxis_cli.compile.se3_batch import so3_exp
from praxis_cli.geometry import SE3
from tests.compile.gt_hands import read_ground_truth, tracks_from_ground_truth

COLUMNS = ("pos_all", "rot_all", "pos_kf", "rot_kf", "finger", "motor", "obj_pos", "obj_rot")


@dataclass(frozen=True)
class Target:
    """One of issue 4's accuracy targets: ``statistic`` of ``column`` at most ``bound``."""

    column: str
    statistic: str  # "median", "p95" or "max"
    bound: float

    def value(self, errors: Mapping[str, Any]) -> float:
        """The statistic over one arm's errors (NaN where the column is empty)."""
        x = np.asarray(errors[self.column], dtype=float).ravel()
        if len(x) == 0:
            return float("nan")
        return float({"median": np.median, "p95": lambda v: np.percentile(v, 95), "max": np.max}[self.statistic](x))

    def label(self) -> str:
        return f"{self.column} {self.statistic} <= {self.bound:g}"


TARGETS = (
    *(Target(c, "median", 10.0) for c in ("pos_all", "pos_kf")),
    *(Target(c, "p95", 25.0) for c in ("pos_all", "pos_kf")),
    *(Target(c, "median", 6.0) for c in ("rot_all", "rot_kf")),
    *(Target(c, "p95", 15.0) for c in ("rot_all", "rot_kf")),
    Target("finger", "median", 10.0),
    Target("motor", "median", 80.0),
    Target("event_gap_frames", "max", 3.0),
    Target("rec_mean_cm", "max", 1.5),
)
"""Issue 4, section 9: wrist position median <= 10 mm and p95 <= 25 mm, rotation median <= 6 deg and p95 <= 15
deg (over all frames and at keyframes), finger angles median <= 10 deg, motor commands median <= 80 /1000, every
ground-truth grasp and release within 3 frames of a keyframe, reconstruction mean <= 1.5 cm."""


def missed(errors: Mapping[str, Any], targets: tuple[Target, ...] = TARGETS) -> list[str]:
    """``column statistic value`` of each target one arm misses; an empty column (NaN) misses nothing."""
    values = [(t, t.value(errors)) for t in targets]
    return [f"{t.column} {t.statistic} {v:.1f}" for t, v in values if v > t.bound]


def _rot_deg(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    c = (np.trace(np.swapaxes(Ra, -1, -2) @ Rb, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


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


def arm_errors(result: Any, side: str, truth: Any, gt: dict) -> dict[str, Any]:
    """One arm's errors (the module docstring's columns) against its ground-truth track."""
    arm = result.report["arms"][side]
    T_rc = result.skill.camera.T_robot_camera.to_se3().as_matrix()
    frames = np.clip(np.searchsorted(truth.t_s, np.asarray(arm["t_s"]) - 1e-6), 0, len(truth.t_s) - 1)
    T_true = T_rc @ truth.T_camera_wrist[frames]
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
            "rot_all": _rot_deg(so3_exp(np.asarray(arm["wrist_rotvec"])), T_true[:, :3, :3]),
            "pos_kf": (1e3 * np.linalg.norm(T_kf[:, :3, 3] - T_kf_true[:, :3, 3], axis=1))[unrepaired],
            "rot_kf": _rot_deg(T_kf[:, :3, :3], T_kf_true[:, :3, :3])[unrepaired],
            "finger": np.abs(a_kf - a_true).ravel(), "motor": np.abs(m_kf - motor_commands(a_true)).ravel(),
            "obj_pos": obj_pos, "obj_rot": obj_rot, "event_gap_frames": gaps,
            "rec_mean_cm": 100 * arm["reconstruction"]["position_mean_m"],
            "K": (arm["K_selected"], arm["K_verified"])}


def evaluate(path: Path, task: str, estimator: Any = None, options: CompileOptions | None = None) -> dict:
    """Compile one demo (``estimator`` and ``options`` as ``compile_demo`` takes them) against its ground truth.

    Returns the wall time [s], frames, detection rates, per arm (``"left"``/``"right"``) :func:`arm_errors`,
    the step-start errors [s], repairs and drops.
    """
    t0 = time.perf_counter()
    result = compile_demo(path, options or CompileOptions(task=task), estimator)
    wall = time.perf_counter() - t0
    gt = read_ground_truth(path)
    truth = {s.value: t for s, t in tracks_from_ground_truth(gt, require_in_view=False).items()}
    rep = result.report
    out = {"wall_s": wall, "frames": rep["frames"], "detection": rep["detection_rates"]}
    for side in rep["arms"]:
        out[side] = arm_errors(result, side, truth[side], gt)
    truth_starts = [s["t_start_s"] for s in gt["steps"]][1:]
    out["step_error_s"] = np.abs(np.array(rep["step_starts_s"]) - truth_starts) if truth_starts else []
    out["repaired"], out["dropped"] = rep["repaired"], rep["dropped"]
    return out
