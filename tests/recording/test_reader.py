from __future__ import annotations

import gc
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from praxis_cli.errors import RecordingError, UnknownNameError
from praxis_cli.recording import ReadOptions, RecordingWriter, open_recording
from praxis_cli.recording.topics import T_optical_camera_link
from tests.recording.conftest import (
    PERIOD_NS,
    T0_NS,
    T_PELVIS_CAMERA_LINK,
    color_image,
    depth_image,
    intrinsics,
    write_recording,
)

FORMATS = [
    ("ros2", "raw", "raw"),
    ("ros2", "jpeg", "compressedDepth"),
    ("ros2", "png", "compressedDepth"),
    ("ros2", "raw", "compressedDepth"),
    ("foxglove", "raw", "raw"),
    ("foxglove", "jpeg", "compressedDepth"),
    ("foxglove", "png", "raw"),
]


@pytest.mark.parametrize(("profile", "color_format", "depth_format"), FORMATS)
def test_round_trip_gives_back_frames_intrinsics_and_extrinsic(tmp_path, profile, color_format, depth_format):
    path = write_recording(
        tmp_path / "r.mcap", profile=profile, color_format=color_format, depth_format=depth_format
    )
    recording = open_recording(path)
    frames = list(recording.frames())
    assert [f.t_ns for f in frames] == [T0_NS + i * PERIOD_NS for i in range(6)]
    for i, frame in enumerate(frames):
        assert frame.index == i
        assert frame.color_rgb.dtype == np.uint8 and frame.color_rgb.shape == (48, 64, 3)
        np.testing.assert_array_equal(frame.depth_mm, depth_image(i))  # depth is always lossless
        error = np.abs(frame.color_rgb.astype(int) - color_image(i)).mean()
        assert error == 0 if color_format != "jpeg" else error < 4
        assert not frame.color_rgb.flags.writeable and not frame.depth_mm.flags.writeable
    assert recording.intrinsics == intrinsics()
    expected = T_PELVIS_CAMERA_LINK.as_matrix() @ np.linalg.inv(T_optical_camera_link())
    np.testing.assert_allclose(recording.T_robot_camera.as_matrix(), expected, atol=1e-9)
    assert recording.report.paired == 6 and recording.report.unpaired_color == 0


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8"])
def test_raw_bgr8_and_rgb8_both_read_as_rgb(tmp_path, encoding):
    path = write_recording(tmp_path / "r.mcap", color_format="raw", raw_color_encoding=encoding)
    recording = open_recording(path)
    first = next(recording.frames())
    np.testing.assert_array_equal(first.color_rgb, color_image(0))
    assert recording.topics.images[recording.topics.color].first.encoding == encoding


def test_pairing_with_jitter_and_drops_counts_the_unpaired(tmp_path):
    rng = np.random.default_rng(7)
    dropped_color, dropped_depth = {3, 9}, {5, 6, 14}
    with RecordingWriter(tmp_path / "r.mcap") as writer:
        writer.write_static(intrinsics(), [("pelvis", "camera_link", T_PELVIS_CAMERA_LINK)], T0_NS)
        for i in range(20):
            t = T0_NS + i * PERIOD_NS
            if i not in dropped_color:
                writer.write_color(t, color_image(i))
            if i not in dropped_depth:
                writer.write_depth(t + int(rng.integers(-8_000_000, 8_000_000)), depth_image(i))
    recording = open_recording(tmp_path / "r.mcap")
    frames = list(recording.frames())
    kept = [i for i in range(20) if i not in dropped_color | dropped_depth]
    assert [f.t_ns for f in frames] == [T0_NS + i * PERIOD_NS for i in kept]
    for frame, i in zip(frames, kept, strict=True):
        np.testing.assert_array_equal(frame.depth_mm, depth_image(i))
    report = recording.report
    assert (report.paired, report.unpaired_color, report.unpaired_depth) == (len(kept), 3, 2)
    assert 0 < report.max_offset_ns <= 8_000_000


def test_depth_of_another_size_is_a_misalignment_error(tmp_path):
    with RecordingWriter(tmp_path / "r.mcap") as writer:
        writer.write_static(intrinsics(), [("pelvis", "camera_link", T_PELVIS_CAMERA_LINK)], T0_NS)
        writer.write_color(T0_NS, color_image(0))
        writer.write_depth(T0_NS, depth_image(0, width=40, height=30))
    with pytest.raises(RecordingError, match="expected depth aligned to color"):
        open_recording(tmp_path / "r.mcap")


def test_depth_in_another_frame_is_a_misalignment_error(tmp_path):
    with RecordingWriter(tmp_path / "r.mcap", depth_format="raw") as writer:
        writer.write_static(intrinsics(), [("pelvis", "camera_link", T_PELVIS_CAMERA_LINK)], T0_NS)
        writer.write_color(T0_NS, color_image(0))
        writer.write_depth(T0_NS, depth_image(0), frame_id="camera_depth_optical_frame")
    with pytest.raises(RecordingError, match="camera_depth_optical_frame"):
        open_recording(tmp_path / "r.mcap")


def test_missing_tf_path_lists_frames_unless_an_extrinsic_file_is_given(tmp_path):
    path = tmp_path / "r.mcap"
    with RecordingWriter(path) as writer:
        writer.write_static(intrinsics(), [], T0_NS)
        writer.write_rgbd(T0_NS, color_image(0), depth_image(0))
    with pytest.raises(
        RecordingError, match="frames found: camera_color_frame, camera_color_optical_frame, camera_link"
    ):
        open_recording(path)
    extrinsic = tmp_path / "mount.json"
    extrinsic.write_text(
        '{"parent": "pelvis", "child": "camera_link", "translation_m": [0.1, 0, 0.4],'
        ' "rotation_wxyz": [1, 0, 0, 0]}'
    )
    recording = open_recording(path, ReadOptions(extrinsic_file=extrinsic))
    np.testing.assert_allclose(recording.T_robot_camera.translation, [0.1, 0.015, 0.4], atol=1e-12)


def test_no_camera_info_is_an_error_unless_intrinsics_file_is_given(tmp_path):
    path = write_recording(tmp_path / "r.mcap", static=False)
    with pytest.raises(RecordingError, match="no camera info .* --intrinsics FILE"):
        open_recording(path)
    file = tmp_path / "k.json"
    file.write_text('{"width": 64, "height": 48, "fx": 50, "fy": 51, "cx": 32, "cy": 24}')
    extrinsic = tmp_path / "e.json"
    extrinsic.write_text(
        '{"parent": "pelvis", "child": "camera_color_optical_frame", "translation_m": [0, 0, 1],'
        ' "rotation_wxyz": [1, 0, 0, 0]}'
    )
    recording = open_recording(path, ReadOptions(intrinsics_file=file, extrinsic_file=extrinsic))
    assert (recording.intrinsics.fx, recording.intrinsics.fy, recording.intrinsics.frame_id) == (
        50.0,
        51.0,
        "camera_color_optical_frame",
    )
    assert len(list(recording.frames())) == 6


def test_topic_override_must_name_a_topic_in_the_file(ros2_recording):
    with pytest.raises(UnknownNameError, match="valid: "):
        open_recording(ros2_recording, ReadOptions(color_topic="/camera/color/image_rect"))


def test_out_of_order_timestamps_are_an_error(tmp_path):
    with RecordingWriter(tmp_path / "r.mcap") as writer:
        writer.write_static(intrinsics(), [("pelvis", "camera_link", T_PELVIS_CAMERA_LINK)], T0_NS)
        for k, i in enumerate((0, 2, 1, 3)):  # received in order, stamped out of order
            log_time = T0_NS + k * PERIOD_NS + 1_000_000
            writer.write_color(T0_NS + i * PERIOD_NS, color_image(i), log_time_ns=log_time)
            writer.write_depth(T0_NS + i * PERIOD_NS, depth_image(i), log_time_ns=log_time)
    with pytest.raises(RecordingError, match="timestamps out of order"):
        list(open_recording(tmp_path / "r.mcap").frames())


def test_truncated_file_falls_back_to_a_linear_scan_and_says_so(tmp_path, caplog):
    path = write_recording(tmp_path / "r.mcap", n=40, color_format="png", chunk_size=32_768)
    cut = tmp_path / "cut.mcap"
    data = path.read_bytes()
    cut.write_bytes(data[: int(len(data) * 0.7)])
    recording = open_recording(cut)
    frames = list(recording.frames())
    assert 0 < len(frames) < 40
    assert recording.report.linear_scan and recording.report.truncated
    assert any("linear scan" in note for note in recording.report.notes)
    assert "linear scan" in caplog.text


def test_frames_iterator_does_not_accumulate_per_frame(tmp_path):
    path = write_recording(tmp_path / "r.mcap", n=60)
    recording = open_recording(path)
    frames = recording.frames()
    for _ in range(10):
        next(frames)
    gc.collect()
    tracemalloc.start()
    base = tracemalloc.take_snapshot()
    for _ in range(40):
        next(frames)
    gc.collect()
    grown = sum(s.size_diff for s in tracemalloc.take_snapshot().compare_to(base, "filename"))
    tracemalloc.stop()
    assert grown < 200_000  # 40 frames of 64x48 RGB-D are ~370 kB: nothing per frame is kept


def test_rosbag2_folder_with_one_mcap_is_accepted(tmp_path):
    folder = tmp_path / "bag"
    write_recording(folder / "bag_0.mcap")
    assert open_recording(folder).report.tolerance_ns > 0
    write_recording(folder / "bag_1.mcap")
    with pytest.raises(RecordingError, match="exactly one"):
        open_recording(folder)


@pytest.mark.parametrize("writer_kwargs", [{"color_format": "raw"}, {"color_format": "jpeg"}])
def test_empty_image_is_an_error(tmp_path, writer_kwargs):
    with RecordingWriter(tmp_path / "r.mcap", **writer_kwargs) as writer:
        writer.write_static(intrinsics(), [("pelvis", "camera_link", T_PELVIS_CAMERA_LINK)], T0_NS)
        writer._add(
            writer.topics.color_raw
            if writer_kwargs["color_format"] == "raw"
            else writer.topics.color_compressed,
            "sensor_msgs/msg/Image"
            if writer_kwargs["color_format"] == "raw"
            else "sensor_msgs/msg/CompressedImage",
            T0_NS,
            _empty_message(writer, writer_kwargs["color_format"]),
        )
        writer.write_depth(T0_NS, depth_image(0))
    with pytest.raises(RecordingError, match="empty image"):
        list(open_recording(tmp_path / "r.mcap").frames())


def _empty_message(writer: RecordingWriter, color_format: str) -> bytes:
    encoder = writer._ready()
    if color_format == "raw":
        return encoder.raw_image(T0_NS, "camera_color_optical_frame", np.zeros((0, 0, 3), np.uint8), "rgb8")
    return encoder.compressed_image(T0_NS, "camera_color_optical_frame", b"", "rgb8; jpeg compressed bgr8")


def test_unknown_encoding_is_an_error(tmp_path):
    with RecordingWriter(tmp_path / "r.mcap", color_format="raw") as writer:
        writer.write_static(intrinsics(), [("pelvis", "camera_link", T_PELVIS_CAMERA_LINK)], T0_NS)
        data = writer._ready().raw_image(T0_NS, "camera_color_optical_frame", color_image(0), "yuv422")
        writer._add(writer.topics.color_raw, "sensor_msgs/msg/Image", T0_NS, data)
        writer.write_depth(T0_NS, depth_image(0))
    with pytest.raises(RecordingError, match="unknown .*encoding 'yuv422'"):
        list(open_recording(tmp_path / "r.mcap").frames())


def test_not_an_mcap_is_an_error(tmp_path: Path):
    path = tmp_path / "video.mp4"
    path.write_bytes(b"\x00\x00\x00\x18ftypmp42" + bytes(100))
    with pytest.raises(RecordingError, match="not an MCAP file"):
        open_recording(path)
