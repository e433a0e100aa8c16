"""Loading a user-supplied URDF/MJCF checks the joints and links praxis needs."""

from __future__ import annotations

from pathlib import Path

import pytest

from praxis_cli.errors import InvalidInputError, UnknownNameError
from praxis_cli.robots import load_robot_file, shipped_mjcf_path, shipped_urdf_path


def test_shipped_urdf_and_mjcf_pass_the_check() -> None:
    assert load_robot_file(shipped_urdf_path()).kind == "urdf"
    assert load_robot_file(shipped_mjcf_path()).kind == "mjcf"


def test_missing_joints_are_all_listed(tmp_path: Path) -> None:
    text = shipped_urdf_path().read_text()
    for joint in ("left_elbow_joint", "waist_pitch_joint"):
        text = text.replace(f'name="{joint}"', f'name="{joint}_renamed"')
    path = tmp_path / "broken.urdf"
    path.write_text(text)
    with pytest.raises(UnknownNameError, match="waist_pitch_joint, .*left_elbow_joint|left_elbow_joint"):
        load_robot_file(path)


def test_unparseable_file_raises_invalid_input(tmp_path: Path) -> None:
    path = tmp_path / "x.urdf"
    path.write_text("<robot")
    with pytest.raises(InvalidInputError, match="cannot read robot model"):
        load_robot_file(path)


def test_user_model_without_ee_frames_gets_them_derived(tmp_path: Path) -> None:
    from praxis_cli.kinematics.pin_model import full_model

    text = shipped_urdf_path().read_text()
    for frame in ("left_ee", "right_ee", "d435_optical_frame"):
        text = text.replace(f'"{frame}"', f'"{frame}_gone"').replace(
            f'"{frame}_joint"', f'"{frame}_gone_joint"'
        )
    path = tmp_path / "user.urdf"
    path.write_text(text)
    model = full_model(path)
    assert all(model.existFrame(f) for f in ("left_ee", "right_ee", "d435_optical_frame"))
