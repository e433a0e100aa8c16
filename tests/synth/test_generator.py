import json

import jsonschema
import numpy as np
import pytest
from mcap.reader import make_reader

from praxis_cli.errors import InvalidInputError, UnknownNameError
from praxis_cli.recording import open_recording
from praxis_cli.synth import ground_truth as gt
from praxis_cli.synth.generator import synthesize
from praxis_cli.synth.options import SynthOptions

TINY = SynthOptions(width=160, height=120, fps=5.0, max_duration_s=2.0, seed=1)


@pytest.fixture(scope="module")
def tiny_demo(tmp_path_factory):
    path = tmp_path_factory.mktemp("synth") / "pull_drawer.mcap"
    return synthesize("pull_drawer", path, TINY)


def test_same_command_and_seed_give_a_byte_identical_file(tiny_demo, tmp_path):
    again = synthesize("pull_drawer", tmp_path / "again.mcap", TINY)
    assert again.path.read_bytes() == tiny_demo.path.read_bytes()


def test_noise_and_random_layout_are_seeded(tmp_path):
    options = SynthOptions(width=64, height=48, fps=2.0, max_duration_s=1.0, seed=5, noise=True, layout="random")
    a = synthesize("hand_over", tmp_path / "a.mcap", options).path.read_bytes()
    b = synthesize("hand_over", tmp_path / "b.mcap", options).path.read_bytes()
    assert a == b


def test_recording_reads_back_through_the_compile_path(tiny_demo):
    recording = open_recording(tiny_demo.path)
    frames = list(recording.frames())
    assert len(frames) == tiny_demo.frames == 11
    assert frames[0].color_rgb.shape == (120, 160, 3) and frames[0].depth_mm.dtype == np.uint16
    assert recording.intrinsics.fx == pytest.approx(151.25)
    assert 300 < np.median(frames[0].depth_mm[frames[0].depth_mm > 0]) < 1500  # table about 0.5-1 m away


def _messages(path, topic):
    with open(path, "rb") as stream:
        return [(c, json.loads(m.data)) for _, c, m in make_reader(stream).iter_messages(topics=[topic])]


def test_ground_truth_topics_match_their_json_schemas(tiny_demo):
    for topic, schema in ((gt.FRAME_TOPIC, gt.FRAME_SCHEMA), (gt.STEPS_TOPIC, gt.STEP_SCHEMA)):
        messages = _messages(tiny_demo.path, topic)
        assert messages, topic
        for channel, message in messages:
            assert channel.message_encoding == "json"
            jsonschema.validate(message, schema)


def test_ground_truth_frames_carry_hands_objects_and_joints(tiny_demo):
    frames = [m for _, m in _messages(tiny_demo.path, gt.FRAME_TOPIC)]
    assert [f["frame"] for f in frames] == list(range(11))
    first = frames[0]
    assert {h["side"] for h in first["hands"]} <= {"left", "right"} and first["hands"]
    assert len(first["hands"][0]["landmarks_camera_m"]) == 21 and len(first["hands"][0]["finger_angles_deg"]) == 11
    assert "cabinet_drawer_joint" in first["joints"]


def test_wrist_in_camera_frame_is_the_landmark_zero(tiny_demo):
    hand = _messages(tiny_demo.path, gt.FRAME_TOPIC)[5][1]["hands"][0]
    assert np.allclose(hand["T_camera_wrist"]["xyz"], hand["landmarks_camera_m"][0], atol=1e-6)


def test_bad_options_raise_one_line_errors():
    with pytest.raises(UnknownNameError, match="skin tone"):
        SynthOptions(skin_tone="green")
    with pytest.raises(InvalidInputError, match="fps"):
        SynthOptions(fps=60)
    with pytest.raises(UnknownNameError, match="task"):
        synthesize("juggle", "/nonexistent/x.mcap", TINY)
