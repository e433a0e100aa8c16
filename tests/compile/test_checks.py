"""Input checks of compile (exit 3) and --strict (exit 4), on a scripted demo's perception (no images)."""

import dataclasses

import numpy as np
import pytest

from praxis_cli.compile.options import CompileOptions
from praxis_cli.compile.pipeline import check_strict, compile_perception
from praxis_cli.compile.repair import RepairOptions, verify_and_repair
from praxis_cli.errors import ExitCode, InvalidInputError, VerificationError
from praxis_cli.geometry import Side
from praxis_cli.schema import Provenance
from praxis_cli.tasks import get_task
from tests.compile.script_perception import script_perception

PROVENANCE = Provenance(recording="demo.mcap", recording_sha256="0" * 64, praxis_version="0", settings={})


@pytest.fixture(scope="module")
def hand_over():
    return script_perception("hand_over", fps=10.0)[0]


def _fails(perception, match: str) -> None:
    with pytest.raises(InvalidInputError, match=match) as err:
        compile_perception(get_task("hand_over"), perception, CompileOptions(task="hand_over"), PROVENANCE)
    assert err.value.exit_code == ExitCode.INVALID_INPUT
    assert "\n" not in str(err.value)


def test_no_hands_names_the_detection_rates(hand_over) -> None:
    _fails(
        dataclasses.replace(hand_over, hands={}),
        r"no hands found: detection rate left 0\.0%, right 0\.0% over 169 frames",
    )


def test_depth_missing_at_the_wrist_in_most_frames(hand_over) -> None:
    holes = np.zeros_like(hand_over.depth_valid)
    _fails(
        dataclasses.replace(hand_over, depth_valid=holes), r"depth missing at the left wrist in 100\.0% of \d+ detected"
    )


def test_swapped_hands_are_inconsistent_handedness(hand_over) -> None:
    left, right = hand_over.hands[Side.LEFT], hand_over.hands[Side.RIGHT]
    swapped = {
        Side.LEFT: dataclasses.replace(right, side=Side.LEFT),
        Side.RIGHT: dataclasses.replace(left, side=Side.RIGHT),
    }
    _fails(dataclasses.replace(hand_over, hands=swapped), r"handedness inconsistent: the left hand's median y is")


def test_a_track_that_jumps_between_the_hands_is_inconsistent_handedness(hand_over) -> None:
    left, right = hand_over.hands[Side.LEFT], hand_over.hands[Side.RIGHT]
    T = np.array(left.T_camera_wrist)
    T[::2] = right.T_camera_wrist[::2]  # every other frame the right wrist: a side swap per frame
    jumping = {Side.LEFT: dataclasses.replace(left, T_camera_wrist=T), Side.RIGHT: right}
    _fails(
        dataclasses.replace(hand_over, hands=jumping),
        r"handedness inconsistent: the left wrist jumps more than 0\.25 m",
    )


def test_strict_with_a_dropped_keyframe_is_a_verification_error() -> None:
    from tests.compile.test_repair import _skill_with_target_pushed

    verified = verify_and_repair(_skill_with_target_pushed(0.25), RepairOptions(max_position_m=0.03))
    check_strict(verified, CompileOptions(task="hand_over"))  # not strict: fine
    with pytest.raises(VerificationError, match=r"--strict: 1 keyframe\(s\) dropped, first right arm") as err:
        check_strict(verified, CompileOptions(task="hand_over", strict=True))
    assert err.value.exit_code == ExitCode.VERIFICATION_FAILED
    assert "\n" not in str(err.value)
