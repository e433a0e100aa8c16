from __future__ import annotations

import json

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

from praxis_cli.errors import InvalidInputError
from praxis_cli.recording import RecordingWriter, msgdefs
from tests.recording.conftest import T0_NS, intrinsics, write_recording

REALSENSE_TOPICS = {
    "/camera/camera/color/image_raw/compressed",
    "/camera/camera/color/camera_info",
    "/camera/camera/aligned_depth_to_color/image_raw/compressedDepth",
    "/camera/camera/aligned_depth_to_color/camera_info",
    "/tf_static",
}


def _read(path):
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        header, summary = reader.get_header(), reader.get_summary()
        messages = {}
        for schema, channel, _, decoded in reader.iter_decoded_messages():
            messages.setdefault(channel.topic, (schema, channel, decoded))
    return header, summary, messages


@pytest.mark.parametrize("profile", ["ros2", "foxglove"])
def test_same_input_gives_a_byte_identical_file(tmp_path, profile):
    a = write_recording(tmp_path / "a.mcap", profile=profile)
    b = write_recording(tmp_path / "b.mcap", profile=profile)
    assert a.read_bytes() == b.read_bytes()


def test_ros2_file_is_laid_out_as_rosbag2_records_realsense(tmp_path):
    header, summary, messages = _read(write_recording(tmp_path / "r.mcap"))
    assert header.profile == "ros2" and "praxis" in header.library
    assert set(messages) == REALSENSE_TOPICS
    for topic, (schema, channel, _) in messages.items():
        assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg"
        qos = channel.metadata["offered_qos_profiles"]
        assert (
            qos.startswith("- history: 3\n") and f"durability: {1 if topic == '/tf_static' else 2}\n" in qos
        )
    _, _, info = messages["/camera/camera/color/camera_info"]
    k = intrinsics()
    assert (info.width, info.height, info.distortion_model, list(info.d)) == (64, 48, "plumb_bob", [0.0] * 5)
    assert list(info.k) == [k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1]
    assert list(info.r) == [1, 0, 0, 0, 1, 0, 0, 0, 1]
    assert list(info.p) == [k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0]
    assert info.header.frame_id == "camera_color_optical_frame"
    _, _, depth = messages["/camera/camera/aligned_depth_to_color/image_raw/compressedDepth"]
    assert depth.format == "16UC1; compressedDepth png" and depth.data[12:16] == b"\x89PNG"
    _, _, tf = messages["/tf_static"]
    edges = [(t.header.frame_id, t.child_frame_id) for t in tf.transforms]
    assert edges == [
        ("pelvis", "camera_link"),
        ("camera_link", "camera_color_frame"),
        ("camera_color_frame", "camera_color_optical_frame"),
    ]
    optical = tf.transforms[2].transform.rotation  # rpy(-pi/2, 0, -pi/2) in ROS's x, y, z, w fields
    np.testing.assert_allclose([optical.x, optical.y, optical.z, optical.w], [-0.5, 0.5, -0.5, 0.5])


def test_msgdefs_use_rosbag2_concatenation():
    text = msgdefs.msgdef(msgdefs.IMAGE)
    assert text.splitlines()[0] == "std_msgs/Header header"
    assert "\n" + "=" * 80 + "\nMSG: std_msgs/Header\n" in text
    assert "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n" in text


def test_foxglove_profile_uses_foxglove_schemas(tmp_path):
    path = write_recording(tmp_path / "f.mcap", profile="foxglove", color_format="raw", depth_format="raw")
    with open(path, "rb") as stream:
        summary = make_reader(stream).get_summary()
    names = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
    assert names["/camera/camera/color/image_raw"] == "foxglove.RawImage"
    assert names["/camera/camera/color/camera_info"] == "foxglove.CameraCalibration"
    assert names["/tf_static"] == "foxglove.FrameTransform"
    assert {c.message_encoding for c in summary.channels.values()} == {"protobuf"}


def test_json_topics_carry_their_schema(tmp_path):
    schema = {"type": "object", "properties": {"x": {"type": "number"}}}
    with RecordingWriter(tmp_path / "j.mcap") as writer:
        writer.write_json("/praxis/ground_truth/wrist", T0_NS, {"x": 1.5}, "praxis.GroundTruth", schema)
    with open(tmp_path / "j.mcap", "rb") as stream:
        schema_rec, channel, message = next(make_reader(stream).iter_messages())
    assert (schema_rec.encoding, channel.message_encoding) == ("jsonschema", "json")
    assert json.loads(schema_rec.data) == schema and json.loads(message.data) == {"x": 1.5}


def test_a_failed_write_leaves_no_file(tmp_path):
    with pytest.raises(RuntimeError), RecordingWriter(tmp_path / "x.mcap") as writer:
        writer.write_static(intrinsics(), [], T0_NS)
        raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


def test_unknown_format_is_refused():
    with pytest.raises(InvalidInputError, match="expected one of jpeg, png, raw"):
        RecordingWriter("x.mcap", color_format="h264")  # type: ignore[arg-type]
