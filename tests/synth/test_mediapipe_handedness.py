"""Pins which MediaPipe label a real left hand gets in our non-mirrored head-camera images.

MediaPipe documents a mirrored-image convention; on our non-mirrored renders its label is the true side in
most task frames (docs/SYNTH.md explains why flat or odd views can flip it). The slow test measures it on a
rendered task clip; the fast one pins the mapping the wrapper uses.
"""

import pytest

from praxis_cli.geometry import Side
from praxis_cli.perception.hands.mediapipe_landmarker import SIDE_FROM_MEDIAPIPE_LABEL, model_path
from praxis_cli.synth.generator import synthesize
from praxis_cli.synth.measure import measure_detection
from praxis_cli.synth.options import SynthOptions


def test_model_file_ships_with_a_package():
    assert model_path().name == "hand_landmarker.task" and model_path().stat().st_size > 1_000_000


def test_label_mapping_is_not_mirrored():
    assert SIDE_FROM_MEDIAPIPE_LABEL == {"Left": Side.LEFT, "Right": Side.RIGHT}


@pytest.mark.slow
def test_most_detections_in_a_task_clip_carry_the_true_side(tmp_path):
    options = SynthOptions(width=320, height=240, fps=5.0, max_duration_s=12.0)
    rates = measure_detection(synthesize("pour_water", tmp_path / "pour.mcap", options).path)
    assert rates.detected >= 20
    assert rates.correct_side >= 0.85 * rates.detected, rates
