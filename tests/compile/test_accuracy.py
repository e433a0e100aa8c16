"""Compile accuracy against the sample demos' ground truth: a small, bounded version of the accuracy benchmark.

``benchmarks/bench_compile_accuracy.py`` prints the full figures (docs/COMPILE.md). Here: with the recorded
ground-truth hand track (geometry only), every arm of every sample meets every target of issue 4; with
MediaPipe, Hand Over and Open Lid stay within regression bounds about 1.5x the figures measured when this
test was written (session 23), so a change that makes the image-based estimate markedly worse fails.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from praxis_cli.compile import CompileOptions
from tests.compile.accuracy import TARGETS, Target, evaluate, missed
from tests.compile.gt_tracks import HAND_TOPIC, OBJECT_TOPIC, copy_with_tracks

SAMPLES = Path(__file__).resolve().parents[2] / "sample_demos"
TASKS = ("hand_over", "pour_water", "pull_drawer", "open_lid", "manipulate_pipette")

# Measured at session 23 (MediaPipe, median): hand_over left pos_kf 8.5 mm, rot_kf 7.7 deg, fingers 4.8 deg,
# motors 55; right 12.6 / 3.1 / 0.0 / 0; open_lid left 6.8 / 4.0 / 3.9 / 51, right 8.8 / 5.8 / 5.1 / 62; worst
# grasp/release gap 2 frames, reconstruction <= 0.38 cm.
MEDIAPIPE_BOUNDS = (
    Target("pos_kf", "median", 20.0),
    Target("rot_kf", "median", 12.0),
    Target("finger", "median", 10.0),
    Target("motor", "median", 100.0),
    Target("event_gap_frames", "max", 4.0),
    Target("rec_mean_cm", "max", 1.5),
)
EXACT_HANDS_BOUNDS = (
    Target("pos_all", "median", 2.0),
    Target("rot_kf", "max", 2.0),
    Target("finger", "p95", 2.0),
    Target("motor", "p95", 15.0),
)
"""Tighter than the targets where the hands are exact: the fit follows the recorded points to 0.1-0.5 mm."""


@pytest.mark.parametrize("task", TASKS)
def test_with_exact_hands_every_arm_meets_every_target(task: str, tmp_path: Path) -> None:
    demo = tmp_path / f"{task}.mcap"
    copy_with_tracks(SAMPLES / f"{task}.mcap", demo)
    options = CompileOptions(task=task, hand_track_topic=HAND_TOPIC, object_track_topic=OBJECT_TOPIC)
    result = evaluate(demo, task, options=options)
    arms = [side for side in ("left", "right") if side in result]
    assert arms, "no arm compiled"
    for side in arms:
        assert missed(result[side], TARGETS + EXACT_HANDS_BOUNDS) == [], side


@pytest.mark.parametrize("task", ("hand_over", "open_lid"))
def test_with_mediapipe_the_errors_stay_within_their_regression_bounds(task: str) -> None:
    result = evaluate(SAMPLES / f"{task}.mcap", task)
    for side in ("left", "right"):
        assert missed(result[side], MEDIAPIPE_BOUNDS) == [], side
    assert np.max(result["step_error_s"]) < 1.5


def test_a_target_is_missed_by_its_statistic_and_an_empty_column_misses_nothing() -> None:
    errors = {"pos_all": np.array([1.0, 2.0, 30.0]), "pos_kf": np.array([]), "event_gap_frames": [5.0]}
    targets = (Target("pos_all", "median", 10.0), Target("pos_all", "p95", 25.0), Target("pos_kf", "median", 1.0),
               Target("event_gap_frames", "max", 3.0))
    assert missed(errors, targets) == ["pos_all p95 27.2", "event_gap_frames max 5.0"]
