"""The issue's acceptance test: MediaPipe finds the rendered hands, with the right side, in >= 90 % of the
frames where a hand is fully in view (inside the image, at most 2 landmarks hidden behind objects), on
every task (whole demonstration, 320x240 at 5 fps)."""

import pytest

from praxis_cli.synth.generator import synthesize
from praxis_cli.synth.measure import measure_detection
from praxis_cli.synth.options import SynthOptions
from praxis_cli.tasks import TASK_NAMES


@pytest.mark.slow
@pytest.mark.parametrize("task", TASK_NAMES)
def test_mediapipe_finds_the_hands_with_the_right_side(task, tmp_path):
    summary = synthesize(task, tmp_path / f"{task}.mcap", SynthOptions(width=320, height=240, fps=5.0))
    rates = measure_detection(summary.path)
    assert rates.visible >= 20
    assert rates.visible_correct_rate >= 0.9, rates
