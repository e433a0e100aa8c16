"""Calibration files given on the command line: ``--intrinsics FILE`` and ``--extrinsic FILE``.

Both are JSON objects (YAML too when PyYAML is installed); formats in docs/RECORDINGS.md.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from praxis_cli.errors import RecordingError
from praxis_cli.recording._pose import matrix_from_quat_translation
from praxis_cli.recording.types import Intrinsics, StaticTransform

_INTRINSICS_KEYS = ("width", "height", "fx", "fy", "cx", "cy")
_EXTRINSIC_KEYS = ("parent", "child", "translation_m", "rotation_wxyz")


def _load_mapping(path: Path, what: str) -> dict[str, Any]:
    try:
        text = path.read_text()
    except OSError as err:
        raise RecordingError(
            f"cannot read {what} file {path}: {err.strerror}; expected a JSON file"
        ) from None
    try:
        data = json.loads(text) if path.suffix.lower() not in (".yaml", ".yml") else _yaml(path, text)
    except ValueError as err:
        raise RecordingError(
            f"{what} file {path} is not valid JSON ({err}); expected a JSON object"
        ) from None
    if not isinstance(data, dict):
        raise RecordingError(f"{what} file {path} holds a {type(data).__name__}; expected a JSON object")
    return data


def _yaml(path: Path, text: str) -> Any:
    try:
        import yaml
    except ImportError:
        raise RecordingError(f"{path} is YAML but PyYAML is not installed; expected a .json file") from None
    return yaml.safe_load(text)


def _require(data: dict[str, Any], keys: tuple[str, ...], path: Path, what: str) -> None:
    missing = [k for k in keys if k not in data]
    if missing:
        raise RecordingError(
            f"{what} file {path} lacks {', '.join(missing)}; expected keys {', '.join(keys)}"
        )


def load_intrinsics(path: str | Path, default_frame_id: str) -> Intrinsics:
    """Read color intrinsics: width, height [px], fx, fy, cx, cy [px], optional distortion model/coefficients.

    Raises:
        RecordingError: Unreadable file, missing keys or non-positive focal lengths or size.
    """
    file = Path(path)
    data = _load_mapping(file, "intrinsics")
    _require(data, _INTRINSICS_KEYS, file, "intrinsics")
    try:
        intrinsics = Intrinsics(
            width=int(data["width"]),
            height=int(data["height"]),
            fx=float(data["fx"]),
            fy=float(data["fy"]),
            cx=float(data["cx"]),
            cy=float(data["cy"]),
            distortion_model=str(data.get("distortion_model", "plumb_bob")),
            distortion=tuple(float(x) for x in data.get("distortion", (0.0,) * 5)),
            frame_id=str(data.get("frame_id", default_frame_id)),
        )
    except (TypeError, ValueError) as err:
        raise RecordingError(
            f"intrinsics file {file} has a malformed value ({err}); expected numbers"
        ) from None
    if min(intrinsics.width, intrinsics.height) <= 0 or min(intrinsics.fx, intrinsics.fy) <= 0:
        raise RecordingError(
            f"intrinsics file {file} has size {intrinsics.width}x{intrinsics.height}, "
            f"fx={intrinsics.fx}, fy={intrinsics.fy}; expected positive values"
        )
    return intrinsics


def load_extrinsic(path: str | Path) -> StaticTransform:
    """Read one static edge ``T_parent_child``: parent, child, translation_m [m], rotation_wxyz.

    Raises:
        RecordingError: Unreadable file, missing keys, or vectors of the wrong length or a zero quaternion.
    """
    file = Path(path)
    data = _load_mapping(file, "extrinsic")
    _require(data, _EXTRINSIC_KEYS, file, "extrinsic")
    try:
        xyz = np.asarray(data["translation_m"], dtype=np.float64)
        q_wxyz = np.asarray(data["rotation_wxyz"], dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise RecordingError(
            f"extrinsic file {file} has a malformed vector ({err}); expected numbers"
        ) from None
    if xyz.shape != (3,) or q_wxyz.shape != (4,) or not np.linalg.norm(q_wxyz) > 0:
        raise RecordingError(
            f"extrinsic file {file} has translation_m {xyz.tolist()} and rotation_wxyz "
            f"{q_wxyz.tolist()}; expected 3 numbers and a non-zero quaternion w, x, y, z"
        )
    return StaticTransform(str(data["parent"]), str(data["child"]), matrix_from_quat_translation(q_wxyz, xyz))
