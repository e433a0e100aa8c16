"""The compile report: a JSON document and one self-contained HTML page with inline SVG plots.

Plots: twist magnitude over time with the keyframes marked, 3D wrist paths (top and side projections),
detection rate over time, a per-keyframe table, object poses at keyframes.
"""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any

import numpy as np

from praxis_cli.compile import se3_batch
from praxis_cli.compile.repair import VerifiedSkill
from praxis_cli.geometry import Side
from praxis_cli.schema import write_atomic

_COLORS = {"left": "#1f77b4", "right": "#d62728"}


def _r(values: Any, digits: int = 4) -> Any:
    return np.round(np.asarray(values, dtype=float), digits).tolist()


def _arm_doc(side: str, arm: Any, skill_keyframes: list) -> dict[str, Any]:
    traj, sel = arm.trajectory, arm.selection
    rec = sel.reconstruction
    return {
        "samples": len(traj),
        "K_selected": len(sel.events),
        "K_verified": len(skill_keyframes),
        "reconstruction": {
            "position_mean_m": rec.position_mean_m,
            "position_max_m": rec.position_max_m,
            "rotation_mean_rad": rec.rotation_mean_rad,
            "rotation_max_rad": rec.rotation_max_rad,
        },
        "t_s": _r(traj.t_s),
        "twist_magnitude": _r(sel.magnitude),
        "twist_magnitude_smooth": _r(sel.magnitude_smooth),
        "wrist_xyz": _r(traj.T_robot_ee[:, :3, 3]),
        "wrist_rotvec": _r(se3_batch.so3_log(traj.T_robot_ee[:, :3, :3])),
        "closure": _r(arm.closure),
        "selected": [
            {
                "t_s": float(traj.t_s[e.index]),
                "frame_index": int(traj.frame_index[e.index]),
                "kind": e.kind,
                "object": e.object,
            }
            for e in sel.events
        ],
    }


def _detection(perception: Any) -> dict[str, Any]:
    out = {}
    for side in Side:
        if side in perception.hands:
            t = perception.hands[side]
            out[side.value] = {
                "t_s": _r(t.t_s),
                "detected": [bool(v) for v in t.detected],
                "valid": [bool(v) for v in t.valid],
            }
    return out


def build_report(verified: VerifiedSkill, perception: Any, data: dict[str, Any], timings: dict[str, float]) -> dict:
    """The JSON-ready report of one compile."""
    skill = verified.skill
    arms = {side: _arm_doc(side, arm, getattr(skill.arms, side)) for side, arm in data["arms"].items()}
    keyframes = [
        {"side": side, "index": k, **kf.model_dump(mode="json", exclude={"ik", "object_poses"})}
        for side in ("left", "right")
        for k, kf in enumerate(getattr(skill.arms, side))
    ]
    return {
        "task": skill.task,
        "recording": skill.provenance.recording,
        "frames": perception.frame_count,
        "detection_rates": data["detection_rates"],
        "held_hands": [{"side": h.side.value, "object": h.object, "frames": list(h.frames), "source": h.source,
                        "completed_frames": len(h.completed)} for h in data.get("held_hands", ())],
        "depth_missing_at_wrist": data["depth_missing"],
        "step_starts_s": list(data["step_starts_s"]),
        "steps": [s.name for s in skill.steps],
        "arms": arms,
        "keyframes": keyframes,
        "objects_seen_frames": {n: perception.objects.seen(n) for n in sorted(perception.objects.frames)},
        "dropped": [
            {"side": d.side, "t_s": d.t_s, "frame_index": d.frame_index, "step": d.step, "reasons": list(d.reasons)}
            for d in verified.dropped
        ],
        "repaired": verified.repaired,
        "verification_failures": list(verified.report.failures),
        "detection": _detection(perception),
        "timings_s": timings,
    }


def _polyline(xs, ys, box, color, width=1.5) -> str:
    x0, x1, y0, y1, W, H = box
    sx = lambda v: 40 + (v - x0) / max(x1 - x0, 1e-9) * (W - 50)  # noqa: E731
    sy = lambda v: H - 20 - (v - y0) / max(y1 - y0, 1e-9) * (H - 30)  # noqa: E731
    pts = " ".join(f"{sx(a):.1f},{sy(b):.1f}" for a, b in zip(xs, ys, strict=True))
    return f'<polyline fill="none" stroke="{color}" stroke-width="{width}" points="{pts}"/>'


def _svg(
    series: list[tuple[list, list, str]],
    marks: list[tuple[float, str]] = (),
    title: str = "",
    W: int = 720,
    H: int = 220,
) -> str:
    xs = [v for s in series for v in s[0]] or [0.0, 1.0]
    ys = [v for s in series for v in s[1]] or [0.0, 1.0]
    box = (min(xs), max(xs), min(ys), max(ys), W, H)
    body = [_polyline(x, y, box, c) for x, y, c in series if len(x) > 1]
    for t, c in marks:
        x = 40 + (t - box[0]) / max(box[1] - box[0], 1e-9) * (W - 50)
        body.append(f'<line x1="{x:.1f}" y1="10" x2="{x:.1f}" y2="{H - 20}" stroke="{c}" stroke-dasharray="3,3"/>')
    label = (
        f'<text x="40" y="12" font-size="12">{html.escape(title)} (x {box[0]:.2f}..{box[1]:.2f}, '
        f"y {box[2]:.3f}..{box[3]:.3f})</text>"
    )
    return f'<svg width="{W}" height="{H}" xmlns="http://www.w3.org/2000/svg">{label}{"".join(body)}</svg>'


def _table(rows: list[dict], cols: list[str]) -> str:
    head = "".join(f"<th>{html.escape(c)}</th>" for c in cols)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(r.get(c, '')))}</td>" for c in cols) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _keyframe_rows(report: dict) -> list[dict]:
    rows = []
    for k in report["keyframes"]:
        v = k.get("verification") or {}
        rows.append(
            {
                "arm": k["side"],
                "k": k["index"],
                "t [s]": f"{k['t_s']:.2f}",
                "frame": k["frame_index"],
                "step": k["step"],
                "why": k["interaction"],
                "object": k["reference_object"],
                "xyz [m]": ", ".join(f"{c:.3f}" for c in k["T_robot_ee"]["position_m"]),
                "motors": k["motor_commands"],
                "ok": not v.get("reasons"),
                "repaired [mm]": f"{1e3 * v.get('repair_position_m', 0.0):.1f}" if v.get("repaired") else "",
            }
        )
    return rows


def render_html(report: dict) -> str:
    """The self-contained HTML page of a report."""
    parts = [
        f"<h1>praxis compile: {html.escape(report['task'])}</h1>",
        f"<p>{html.escape(report['recording'])}: {report['frames']} frames; detection rate "
        + ", ".join(f"{s} {100 * r:.1f}%" for s, r in report["detection_rates"].items())
        + "</p>",
    ]
    for side, arm in report["arms"].items():
        rec = arm["reconstruction"]
        parts.append(
            f"<h2>{side} arm: K = {arm['K_verified']} ({arm['K_selected']} selected, {arm['samples']} frames)</h2>"
            f"<p>reconstruction error: position mean {100 * rec['position_mean_m']:.2f} cm, max "
            f"{100 * rec['position_max_m']:.2f} cm; rotation mean {np.degrees(rec['rotation_mean_rad']):.2f} deg, "
            f"max {np.degrees(rec['rotation_max_rad']):.2f} deg</p>"
        )
        marks = [(s["t_s"], "#888") for s in arm["selected"]]
        parts.append(
            _svg(
                [
                    (arm["t_s"], arm["twist_magnitude"], "#bbb"),
                    (arm["t_s"], arm["twist_magnitude_smooth"], _COLORS[side]),
                ],
                marks,
                "twist magnitude [m/s]",
            )
        )
    paths = [
        (list(np.array(a["wrist_xyz"])[:, 0]), list(np.array(a["wrist_xyz"])[:, 1]), _COLORS[s])
        for s, a in report["arms"].items()
    ]
    parts.append("<h2>wrist paths (robot frame)</h2>" + _svg(paths, title="top view: x [m] vs y [m]", H=300))
    side_view = [
        (p[0], list(np.array(report["arms"][s]["wrist_xyz"])[:, 2]), p[2])
        for s, p in zip(report["arms"], paths, strict=True)
    ]
    parts.append(_svg(side_view, title="side view: x [m] vs z [m]", H=300))
    det = [
        (d["t_s"], list(_rolling(np.array(d["detected"], dtype=float))), _COLORS[s])
        for s, d in report["detection"].items()
    ]
    parts.append("<h2>detection rate over time (1 s window)</h2>" + _svg(det, title="detected fraction"))
    parts.append(
        "<h2>keyframes</h2>"
        + _table(
            _keyframe_rows(report),
            ["arm", "k", "t [s]", "frame", "step", "why", "object", "xyz [m]", "motors", "ok", "repaired [mm]"],
        )
    )
    objs = [
        {
            "arm": k["side"],
            "k": k["index"],
            "object": k["reference_object"],
            "T_object_ee xyz [m]": ", ".join(f"{c:.3f}" for c in k["T_object_ee"]["position_m"])
            if k["T_object_ee"]
            else "",
        }
        for k in report["keyframes"]
    ]
    parts.append("<h2>object-relative poses</h2>" + _table(objs, ["arm", "k", "object", "T_object_ee xyz [m]"]))
    parts.append(
        "<h2>dropped keyframes</h2>" + _table(report["dropped"], ["side", "t_s", "frame_index", "step", "reasons"])
    )
    style = (
        "body{font-family:sans-serif;margin:20px}table{border-collapse:collapse}"
        "td,th{border:1px solid #ccc;padding:2px 6px;font-size:12px}"
    )
    head = f"<head><meta charset='utf-8'><title>compile report</title><style>{style}</style></head>"
    return f"<!DOCTYPE html><html>{head}<body>{''.join(parts)}</body></html>\n"


def _rolling(x: np.ndarray, n: int = 15) -> np.ndarray:
    if len(x) == 0:
        return x
    return np.convolve(np.pad(x, n // 2, mode="edge"), np.ones(n) / n, mode="valid")[: len(x)]


def write_report(report: dict, report_dir: Path) -> None:
    """Write ``compile_report.json`` and ``compile_report.html`` into ``report_dir`` (atomically each)."""
    report_dir.mkdir(parents=True, exist_ok=True)
    write_atomic(report_dir / "compile_report.json", (json.dumps(report, indent=1, sort_keys=True) + "\n").encode())
    write_atomic(report_dir / "compile_report.html", render_html(report).encode())
