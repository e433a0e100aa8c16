"""The recorded object-track topic: writer -> reader round trip and its errors."""

from pathlib import Path

import numpy as np
import pytest

from praxis_cli.errors import ExitCode, InvalidInputError, UnknownNameError
from praxis_cli.geometry import SE3
from praxis_cli.perception.objects import TrackedObject, read_object_observations, read_object_track, write_object_track
from praxis_cli.perception.objects.track_topic import decode_frame, observations_from_track
from praxis_cli.recording import RecordingWriter

TOPIC = "/praxis/object_track"


def _pose(k: int) -> np.ndarray:
    return SE3.exp(np.array([0.1 * k, -0.05, 0.6, 0.3, -0.2 * k, 0.1])).as_matrix()


@pytest.fixture
def track(tmp_path: Path) -> Path:
    path = tmp_path / "track.mcap"
    with RecordingWriter(path) as writer:
        for k in range(4):
            objects = [TrackedObject("cup", _pose(k), 0.9)] + ([TrackedObject("bottle", _pose(-k))] if k % 2 else [])
            write_object_track(writer, 1_000 + k * 66_666_667, objects, TOPIC)
    return path


def test_round_trip_keeps_times_names_and_poses(track: Path) -> None:
    messages = list(read_object_track(track, TOPIC))
    assert [t for t, _ in messages] == [1_000 + k * 66_666_667 for k in range(4)]
    assert [[o.name for o in objs] for _, objs in messages] == [["cup"], ["cup", "bottle"], ["cup"], ["cup", "bottle"]]
    for k, (_, objs) in enumerate(messages):
        np.testing.assert_allclose(objs[0].T_camera_object, _pose(k), atol=1e-12)
        assert objs[0].score == pytest.approx(0.9)


def test_observations_are_per_object_frames_like_arucos(track: Path) -> None:
    obs = read_object_observations(track, TOPIC, ["cup", "bottle", "drawer"])
    assert obs.frames["cup"].tolist() == [0, 1, 2, 3] and obs.frames["bottle"].tolist() == [1, 3]
    assert obs.seen("drawer") == 0 and obs.detections.tolist() == [1, 2, 1, 2]
    np.testing.assert_allclose(obs.T_camera_object["bottle"][1], _pose(-3), atol=1e-12)
    np.testing.assert_allclose(obs.pose_at("cup", 2, window=0), _pose(2), atol=1e-9)
    assert TOPIC in obs.source


def test_a_missing_topic_lists_the_topics(track: Path) -> None:
    with pytest.raises(UnknownNameError, match=r"unknown object-track topic '/objects'.*valid: /praxis/object_track"):
        list(read_object_track(track, "/objects"))


def test_an_object_the_task_lacks_is_named(track: Path) -> None:
    with pytest.raises(UnknownNameError, match=r"unknown object \(frame 1 of object-track topic .*\) 'bottle'") as e:
        read_object_observations(track, TOPIC, ["cup"])
    assert e.value.exit_code == ExitCode.INVALID_INPUT and "\n" not in str(e.value)


def test_an_empty_track_is_an_input_error() -> None:
    with pytest.raises(InvalidInputError, match="holds no messages; expected one per color frame"):
        observations_from_track([], ["cup"], TOPIC)


@pytest.mark.parametrize("payload", [
    {"objects": []},
    {"t_ns": 1, "objects": [{"name": "cup"}]},
    {"t_ns": 1, "objects": [{"name": "cup", "T_camera_object": {"xyz": [0, 0], "wxyz": [1, 0, 0, 0]}}]},
    {"t_ns": 1, "objects": [{"name": "cup", "T_camera_object": {"xyz": [0, 0, 1], "wxyz": [0, 0, 0, 0]}}]},
])
def test_malformed_messages_are_one_line_input_errors(payload: dict) -> None:
    with pytest.raises(InvalidInputError) as err:
        decode_frame(payload)
    assert "\n" not in str(err.value) and "object-track" in str(err.value)
