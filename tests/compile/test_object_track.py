"""Compile with a recorded object track: ArUco's own output as the track gives ArUco's skill, without images."""

from pathlib import Path

import numpy as np
import pytest

import praxis_cli.recording.reader as reader
from praxis_cli.cli.app import main
from praxis_cli.compile import CompileOptions, compile_demo
from praxis_cli.compile.perceive import marker_specs
from praxis_cli.geometry import SE3
from praxis_cli.perception.objects import ObjectTracker, TrackedObject
from praxis_cli.recording import ReadOptions, open_recording
from praxis_cli.tasks import get_task
from tests.compile.gt_tracks import HAND_TOPIC, OBJECT_TOPIC, copy_with_tracks, objects_from_observations

TASK = "pull_drawer"
DEMO = Path(__file__).resolve().parents[2] / "sample_demos" / f"{TASK}.mcap"


@pytest.fixture(scope="module")
def aruco_track(tmp_path_factory) -> Path:
    """The sample demo plus the ground-truth hand track and ArUco's own observations as the object track."""
    recording = open_recording(DEMO, ReadOptions())
    intr = recording.intrinsics
    tracker = ObjectTracker(marker_specs(get_task(TASK)), intr.K, intr.distortion)
    n = 0
    for frame in recording.frames():
        tracker.observe(frame.index, frame.color_rgb, frame.depth_mm)
        n += 1
    out = tmp_path_factory.mktemp("tracks") / f"{TASK}_tracks.mcap"
    copy_with_tracks(DEMO, out, objects=objects_from_observations(tracker.result(), n))
    return out


def _arms(skill) -> dict[str, list]:
    return {side: getattr(skill.arms, side) for side in ("left", "right")}


def test_arucos_own_output_as_the_track_gives_arucos_skill_without_decoding_colour(aruco_track, monkeypatch):
    with_aruco = compile_demo(aruco_track, CompileOptions(task=TASK, hand_track_topic=HAND_TOPIC))

    def no_colour(payload):
        raise AssertionError("a colour image was decoded")

    monkeypatch.setattr(reader, "decode_color", no_colour)
    with_track = compile_demo(aruco_track, CompileOptions(task=TASK, hand_track_topic=HAND_TOPIC,
                                                          object_track_topic=OBJECT_TOPIC))
    assert with_track.report["frames"] == with_aruco.report["frames"] == 251
    assert with_track.report["objects_seen_frames"] == with_aruco.report["objects_seen_frames"]
    assert with_track.skill.provenance.settings["object_track_topic"] == OBJECT_TOPIC
    assert "object_track_topic" not in with_aruco.skill.provenance.settings
    for side, keyframes in _arms(with_aruco.skill).items():
        other = _arms(with_track.skill)[side]
        assert [(k.t_s, k.step) for k in keyframes] == [(k.t_s, k.step) for k in other]
        for a, b in zip(keyframes, other, strict=True):
            pos, rot = a.T_robot_ee.to_se3().distance_to(b.T_robot_ee.to_se3())
            assert pos < 1e-6 and rot < 1e-6
            assert a.motor_commands == b.motor_commands
            for name, pose in a.object_poses.items():
                assert np.allclose(pose.to_se3().as_matrix(), b.object_poses[name].to_se3().as_matrix(), atol=1e-9)


def _compile_cli(demo: Path, tmp_path: Path, topic: str, capsys) -> tuple[int, str]:
    out = tmp_path / "skill.json"
    code = main(["compile", str(demo), "--task", TASK, "--out", str(out), "--hand-track-topic", HAND_TOPIC,
                 "--object-track-topic", topic])
    assert not out.exists()
    return code, capsys.readouterr().err.strip()


def test_a_missing_object_track_topic_exits_3_listing_the_topics(aruco_track, tmp_path, capsys):
    code, err = _compile_cli(aruco_track, tmp_path, "/objects", capsys)
    assert code == 3 and "\n" not in err
    assert "unknown object-track topic '/objects'" in err and OBJECT_TOPIC in err


def test_an_object_the_task_lacks_exits_3(tmp_path, capsys):
    frames = [[TrackedObject("teapot", SE3.identity().as_matrix())]] + [[] for _ in range(250)]
    demo = tmp_path / "teapot.mcap"
    copy_with_tracks(DEMO, demo, objects=frames)
    code, err = _compile_cli(demo, tmp_path, OBJECT_TOPIC, capsys)
    assert code == 3 and "\n" not in err and "unknown object (frame 0 of object-track topic" in err
    assert "'teapot'" in err


def test_an_object_never_in_the_track_exits_3(tmp_path, capsys):
    demo = tmp_path / "empty.mcap"
    copy_with_tracks(DEMO, demo, objects=[[] for _ in range(251)])
    code, err = _compile_cli(demo, tmp_path, OBJECT_TOPIC, capsys)
    assert code == 3 and "\n" not in err
    assert f"never seen: in none of the 251 messages of the object-track topic {OBJECT_TOPIC}" in err
