"""The run log: an MCAP file viewable in Foxglove.

It holds base and EE transforms, joints, commands, object poses, camera frames (downsampled), tactile forces,
verifier decisions, stage events and the resolved configuration.

Messages are JSON (``jsonschema`` schemas) written through :class:`~praxis_cli.recording.RecordingWriter`
with the Foxglove profile. Transforms use Foxglove's ``foxglove.FrameTransforms`` layout (quaternions xyzw at
this boundary, CONVENTIONS), so the 3D panel shows ``world -> pelvis -> {side}_ee`` and the objects; camera
frames are JPEG ``foxglove.CompressedImage`` (downsampled in time). Topics are under ``/praxis/``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from praxis_cli.geometry import SE3, Side, quat_xyzw_from_wxyz
from praxis_cli.perception.objects.base import ObjectEstimate
from praxis_cli.runtime.interface import CameraFrame, Command, Observation

_OBJECT_SCHEMA = {"type": "object"}
_TF_SCHEMA = {
    "title": "foxglove.FrameTransforms",
    "type": "object",
    "properties": {"transforms": {"type": "array", "items": {"type": "object", "properties": {
        "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
        "parent_frame_id": {"type": "string"}, "child_frame_id": {"type": "string"},
        "translation": {"type": "object", "properties": {k: {"type": "number"} for k in "xyz"}},
        "rotation": {"type": "object", "properties": {k: {"type": "number"} for k in "xyzw"}},
    }}}},
}


class RunLog(Protocol):  # noqa: D101 - methods documented on McapRunLog
    """What the executor records."""

    def config(self, settings: dict[str, Any]) -> None: ...  # noqa: D102
    def tick(self, obs: Observation, sent: Command, estimate: ObjectEstimate) -> None: ...  # noqa: D102
    def event(self, t_s: float, stage: str, text: str, data: dict[str, Any] | None = None) -> None: ...  # noqa: D102
    def camera(self, frame: CameraFrame) -> None: ...  # noqa: D102
    def ee(self, t_s: float, T_robot_ee: dict[Side, SE3]) -> None: ...  # noqa: D102
    def grasp(self, t_s: float, side: Side, state: Callable[[], dict[str, Any]]) -> None: ...  # noqa: D102
    def close(self) -> None: ...  # noqa: D102


class NullRunLog:
    """Records nothing."""

    camera_period_s = 0.0

    def config(self, settings: dict[str, Any]) -> None:  # noqa: D102
        del settings

    def tick(self, obs: Observation, sent: Command, estimate: ObjectEstimate) -> None:  # noqa: D102
        del obs, sent, estimate

    def event(self, t_s: float, stage: str, text: str, data: dict[str, Any] | None = None) -> None:  # noqa: D102
        del t_s, stage, text, data

    def camera(self, frame: CameraFrame) -> None:  # noqa: D102
        del frame

    def ee(self, t_s: float, T_robot_ee: dict[Side, SE3]) -> None:  # noqa: D102
        del t_s, T_robot_ee

    def grasp(self, t_s: float, side: Side, state: Callable[[], dict[str, Any]]) -> None:  # noqa: D102
        del t_s, side, state  # never computed

    def close(self) -> None:  # noqa: D102
        """Nothing to close."""


def _ns(t_s: float) -> int:
    return int(round(max(t_s, 0.0) * 1e9))


def _transform(t_s: float, parent: str, child: str, T: SE3) -> dict[str, Any]:
    quat_wxyz, xyz = T.as_quat_wxyz_xyz()
    x, y, z, w = (float(v) for v in quat_xyzw_from_wxyz(quat_wxyz))
    ns = _ns(t_s)
    return {
        "timestamp": {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000},
        "parent_frame_id": parent, "child_frame_id": child,
        "translation": {"x": float(xyz[0]), "y": float(xyz[1]), "z": float(xyz[2])},
        "rotation": {"x": x, "y": y, "z": z, "w": w},
    }


def _vec(a: np.ndarray) -> list[float]:
    return [round(float(v), 6) for v in np.ravel(a)]


class McapRunLog:
    """Writes the run log to an MCAP file (atomically on :meth:`close`).

    Args:
        path: Output ``.mcap`` path.
        camera_period_s: Log a head-camera frame at most this often [s] (0: none).
        tick_every: Log joint states, commands and transforms every n-th tick.
        camera_stride: Keep every n-th pixel of a logged camera frame in both axes (640x480 -> 320x240).
    """

    def __init__(self, path: Path, camera_period_s: float = 1.0, tick_every: int = 1, camera_stride: int = 2) -> None:
        from praxis_cli.recording import RecordingWriter

        self.camera_period_s, self.tick_every = camera_period_s, max(1, tick_every)
        self.camera_stride = max(1, camera_stride)
        self._writer = RecordingWriter(path, profile="foxglove", color_format="jpeg", jpeg_quality=80)
        self._writer.__enter__()
        self._count = 0

    def _json(self, topic: str, t_s: float, payload: dict[str, Any], schema: str = "praxis.Json",
              json_schema: dict[str, Any] = _OBJECT_SCHEMA) -> None:
        self._writer.write_json(topic, _ns(t_s), payload, schema, json_schema)

    def config(self, settings: dict[str, Any]) -> None:  # noqa: D102
        """The resolved run configuration (every stage's parameters)."""
        self._json("/praxis/config", 0.0, settings)

    def tick(self, obs: Observation, sent: Command, estimate: ObjectEstimate) -> None:  # noqa: D102
        """Joint states, the sent command, base transform, perceived objects and tactile forces of one tick."""
        self._count += 1
        if (self._count - 1) % self.tick_every:
            return
        t = obs.t_s
        names = sorted(obs.q)
        self._json("/praxis/joint_states", t, {"name": names, "position": [round(obs.q[n], 6) for n in names],
                                                "velocity": [round(obs.dq.get(n, 0.0), 6) for n in names]})
        base = sent.base
        self._json("/praxis/command", t, {
            "arm_q": {str(s): _vec(q) for s, q in sent.arm_q.items()},
            "hand_motors": {str(s): [int(v) for v in m] for s, m in sent.hand_motors.items()},
            "base": None if base is None else {"vx": base.vx, "vy": base.vy, "yaw_rate": base.yaw_rate,
                                               "height_m": base.height_m},
        })
        tfs = [_transform(t, "world", "pelvis", obs.base.T_world_pelvis)]
        tfs += [_transform(t, "pelvis", f"perceived/{n}", T) for n, T in sorted(estimate.poses.items())]
        self._json("/praxis/tf", t, {"transforms": tfs}, "foxglove.FrameTransforms", _TF_SCHEMA)
        self._json("/praxis/tactile", t, {str(s): {"normal_n": _vec(r.normal_force_n),
                                                   "tangential_n": _vec(r.tangential_force_n),
                                                   "indentation_m": _vec(r.indentation_m)}
                                          for s, r in obs.tactile.items()})

    def ee(self, t_s: float, T_robot_ee: dict[Side, SE3]) -> None:  # noqa: D102
        """EE transforms (measured, from forward kinematics)."""
        tfs = [_transform(t_s, "pelvis", f"{s}_ee", T) for s, T in T_robot_ee.items()]
        self._json("/praxis/tf_ee", t_s, {"transforms": tfs}, "foxglove.FrameTransforms", _TF_SCHEMA)

    def grasp(self, t_s: float, side: Side, state: Callable[[], dict[str, Any]]) -> None:  # noqa: D102
        """One hand's grasp regulator after its step, every tick.

        ``state()`` gives it JSON-ready (``tactile.TactileRegulator.summary``); a log that records nothing never
        calls it.
        """
        self._json("/praxis/grasp", t_s, {"side": str(side), **state()})

    def event(self, t_s: float, stage: str, text: str, data: dict[str, Any] | None = None) -> None:  # noqa: D102
        """A stage event (navigation actions, calibration phases, keyframes, verifier decisions, retries)."""
        self._json("/praxis/events", t_s, {"stage": stage, "text": text, "data": data or {}})

    def camera(self, frame: CameraFrame) -> None:  # noqa: D102
        """A head-camera frame, downsampled by ``camera_stride`` in both axes (JPEG)."""
        k = self.camera_stride
        self._writer.write_color(_ns(frame.t_s), np.ascontiguousarray(frame.color_rgb[::k, ::k]),
                                 frame_id="head_camera")

    def close(self) -> None:  # noqa: D102
        """Finish the file (atomic rename)."""
        self._writer.__exit__(None, None, None)


__all__ = ["McapRunLog", "NullRunLog", "RunLog"]
