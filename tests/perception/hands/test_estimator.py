from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from praxis_cli.errors import InvalidInputError, UnknownNameError
from praxis_cli.geometry import SE3, Side
from praxis_cli.perception.hands import (
    DEFAULT_HAND_TRACK_TOPIC,
    HandOptions,
    TrackedHand,
    estimate_hands,
    read_hand_track,
    write_hand_track,
)
from praxis_cli.perception.hands.depth_lift import SURFACE_OFFSET_M
from praxis_cli.recording import ReadOptions, RecordingWriter, open_recording
from tests.perception.hands.clips import INTRINSICS, make_clip, project, rotation_error_deg

T0_NS, PERIOD_NS = 1_700_000_000_000_000_000, 33_333_333


def _depth(points_list) -> np.ndarray:
    depth = np.full((INTRINSICS.height, INTRINSICS.width), 1500, dtype=np.uint16)
    for points in points_list:
        for (u, v), z, offset in zip(
            np.rint(project(points)).astype(int), points[:, 2], SURFACE_OFFSET_M, strict=True
        ):
            depth[v - 3 : v + 4, u - 3 : u + 4] = np.uint16(round((z - offset) * 1000))
    return depth


def _write(path: Path, clips, *, with_points: bool, empty_frames: tuple[int, ...] = ()) -> Path:
    n = len(clips[0].observations)
    with RecordingWriter(path, color_format="raw", depth_format="raw") as writer:
        writer.write_static(INTRINSICS, [("pelvis", "camera_link", SE3.identity())], T0_NS)
        for i in range(n):
            t_ns = T0_NS + i * PERIOD_NS
            truth = [c.landmarks_camera[i] for c in clips]
            writer.write_rgbd(
                t_ns, np.zeros((INTRINSICS.height, INTRINSICS.width, 3), np.uint8), _depth(truth)
            )
            hands = (
                []
                if i in empty_frames
                else [
                    TrackedHand(
                        Side.LEFT if c.side is Side.RIGHT else Side.RIGHT,  # labels all wrong
                        0.9,
                        project(c.landmarks_camera[i]),
                        c.landmarks_camera[i] if with_points else None,
                    )
                    for c in clips
                ]
            )
            write_hand_track(writer, t_ns, hands)
    return path


def test_hand_track_messages_round_trip(tmp_path: Path) -> None:
    clip = make_clip(5, seed=10)
    path = _write(tmp_path / "demo.mcap", [clip], with_points=True, empty_frames=(2,))
    messages = list(read_hand_track(path))
    assert [t for t, _ in messages] == [T0_NS + i * PERIOD_NS for i in range(5)]
    assert messages[2][1] == []
    hand = messages[0][1][0]
    assert hand.side is Side.LEFT and hand.world_landmarks_m is None
    np.testing.assert_allclose(hand.landmarks_camera_m, clip.landmarks_camera[0], atol=1e-6)


@pytest.mark.parametrize("with_points", [True, False])
def test_recorded_track_gives_both_hands_with_correct_sides(tmp_path: Path, with_points: bool) -> None:
    clips = [make_clip(30, Side.RIGHT, seed=11), make_clip(30, Side.LEFT, seed=12)]
    path = _write(tmp_path / "demo.mcap", clips, with_points=with_points, empty_frames=(10, 11))
    recording = open_recording(path, ReadOptions())
    tracks = estimate_hands(recording, HandOptions(hand_track_topic=DEFAULT_HAND_TRACK_TOPIC))
    assert set(tracks) == {Side.LEFT, Side.RIGHT}
    for clip in clips:
        track = tracks[clip.side]
        assert track.t_s[1] == pytest.approx(PERIOD_NS * 1e-9)
        assert not track.detected[10] and track.valid[10] and track.confidence[10] < track.confidence[9]
        position = np.linalg.norm(track.T_camera_wrist[:, :3, 3] - clip.T_camera_wrist[:, :3, 3], axis=1)
        rotation = rotation_error_deg(track.T_camera_wrist[:, :3, :3], clip.T_camera_wrist[:, :3, :3])
        assert np.median(position) < 0.008 and np.median(rotation) < 5.0
        assert np.median(np.abs(track.angles_deg - clip.angles_deg)) < 5.0


def test_a_missing_hand_track_topic_lists_the_topics(tmp_path: Path) -> None:
    path = _write(tmp_path / "demo.mcap", [make_clip(3, seed=13)], with_points=True)
    with pytest.raises(UnknownNameError, match="/praxis/hand_track"):
        estimate_hands(open_recording(path, ReadOptions()), HandOptions(hand_track_topic="/hands"))


def test_no_hands_at_all_is_an_error_with_rates(tmp_path: Path) -> None:
    path = _write(
        tmp_path / "demo.mcap", [make_clip(4, seed=14)], with_points=True, empty_frames=(0, 1, 2, 3)
    )
    with pytest.raises(
        InvalidInputError, match=r"no hands found: detection rate left 0.0%, right 0.0% over 4 frames"
    ):
        estimate_hands(
            open_recording(path, ReadOptions()), HandOptions(hand_track_topic=DEFAULT_HAND_TRACK_TOPIC)
        )
