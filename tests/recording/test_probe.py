from __future__ import annotations

import json

import pytest

from praxis_cli.cli.app import main
from tests.recording.conftest import write_recording


def test_probe_json_lists_topics_and_what_compile_uses(tmp_path, capsys):
    path = write_recording(tmp_path / "r.mcap", n=16)
    assert main(["probe", str(path), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    rows = {row["topic"]: row for row in doc["topics"]}
    color = rows["/camera/camera/color/image_raw/compressed"]
    assert (color["count"], color["role"], color["image"].split()[0]) == (16, "color", "64x48")
    assert color["rate_hz"] == pytest.approx(15.0, rel=1e-3)
    assert doc["uses"]["depth"] == "/camera/camera/aligned_depth_to_color/image_raw/compressedDepth"
    assert doc["uses"]["extrinsic"] == "pelvis -> camera_color_optical_frame from /tf_static"
    assert doc["ready"] and doc["duration_s"] == pytest.approx(1.0, abs=1e-3)


def test_probe_table_reports_what_is_missing_with_exit_3(tmp_path, capsys):
    path = write_recording(tmp_path / "r.mcap", static=False)
    assert main(["probe", str(path)]) == 3
    err = capsys.readouterr().err
    assert "camera_info MISSING" in err and "--intrinsics FILE" in err


@pytest.mark.parametrize(
    ("content", "expected"),
    [(b"not an mcap at all", "not an MCAP file"), (None, "does not exist")],
)
def test_bad_input_is_one_error_line_and_exit_3(tmp_path, capsys, content, expected):
    path = tmp_path / "bad.mcap"
    if content is not None:
        path.write_bytes(content)
    assert main(["probe", str(path)]) == 3
    err = capsys.readouterr().err
    assert err.startswith("error: ") and expected in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_unknown_topic_override_lists_the_valid_topics(tmp_path, capsys):
    path = write_recording(tmp_path / "r.mcap")
    assert main(["probe", str(path), "--color-topic", "/nope"]) == 3
    assert "valid: /camera/camera/aligned_depth_to_color/camera_info" in capsys.readouterr().err
