"""Assembling a run from names: perception, planner, verifier and log around a connected backend.

Shared by ``praxis run`` and ``benchmarks/bench_run.py``; backends are built by the caller (runtime never
imports ``praxis_cli.backends``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from praxis_cli.errors import InvalidInputError
from praxis_cli.perception.objects.base import ObjectPoseEstimator
from praxis_cli.perception.objects.oracle import OracleConfig, OracleEstimator
from praxis_cli.perception.objects.tracker import MarkerSpec
from praxis_cli.runtime.clearance import object_bounds
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.executor import Executor, task_objects
from praxis_cli.runtime.interface import Backend, StartPose
from praxis_cli.runtime.log import McapRunLog, RunLog
from praxis_cli.runtime.navigation import TargetSeekingPlanner
from praxis_cli.runtime.result import RunResult
from praxis_cli.runtime.verifier import GeometricVerifier, GeometricVerifierConfig
from praxis_cli.schema import Skill
from praxis_cli.tasks import TaskDefinition

PERCEPTION_NAMES = ("oracle", "camera")
APPROACH_NAMES = ("straight", "turn")


@dataclass(frozen=True)
class SessionOptions:
    """How a run perceives and logs.

    Attributes:
        perception: ``oracle`` or ``camera``.
        oracle: Noise model of the oracle (and of the navigation stand-in in camera mode).
        camera_rate_hz: ArUco detection rate in camera mode [Hz].
        log_path: Run-log MCAP path, or None.
        log_camera_period_s: Camera frames in the log at most this often [s].
    """

    perception: str = "oracle"
    oracle: OracleConfig = field(default_factory=OracleConfig)
    camera_rate_hz: float = 10.0
    log_path: Path | None = None
    log_camera_period_s: float = 1.0


def start_pose(distance_m: float, approach: str, seed: int) -> StartPose:
    """The navigation protocol's start: ``distance_m`` back; for ``turn`` rotated +-60..90 deg (seeded)."""
    if approach not in APPROACH_NAMES:
        raise InvalidInputError(f"approach is {approach!r}, expected one of {', '.join(APPROACH_NAMES)}")
    if distance_m < 0:
        raise InvalidInputError(f"start distance is {distance_m} m, expected >= 0")
    if approach == "straight":
        return StartPose(distance_m, 0.0, 0.0)
    rng = np.random.default_rng(seed)
    yaw = math.radians(rng.uniform(60.0, 90.0)) * (1.0 if rng.random() < 0.5 else -1.0)
    return StartPose(distance_m, 0.0, yaw)


def marker_specs(task: TaskDefinition) -> list[MarkerSpec]:
    """Every marker of the task (fixture included) for the camera estimator."""
    return [MarkerSpec(name, m.dictionary, m.marker_id, m.size_m, m.T_object_marker.as_matrix())
            for name, m in task.all_markers()]


def make_perception(backend: Backend, task: TaskDefinition, options: SessionOptions,
                    objects: tuple[str, ...]) -> tuple[ObjectPoseEstimator, ObjectPoseEstimator]:
    """(perception, navigation perception).

    Camera mode navigates on the oracle (the paper's torso L515 + VLN,
    not simulated) and calibrates and manipulates on ArUco detections in the head camera.
    """
    if options.perception not in PERCEPTION_NAMES:
        raise InvalidInputError(f"perception is {options.perception!r}, expected one of {', '.join(PERCEPTION_NAMES)}")
    truth = getattr(backend, "object_poses", None)
    seen = (*objects, task.fixture.name)  # the table: calibration's standoff (runtime/standoff.py)
    oracle = OracleEstimator(truth, options.oracle, seen) if truth is not None else None
    if options.perception == "oracle":
        if oracle is None:
            raise InvalidInputError(f"the {backend.name} backend has no ground truth, expected --perception camera")
        return oracle, oracle
    from praxis_cli.runtime.camera_perception import CameraArucoEstimator

    camera = CameraArucoEstimator(backend.capture, marker_specs(task), options.camera_rate_hz)
    return camera, oracle or camera


def _verifier(config: RunConfig) -> GeometricVerifier:
    """The built-in verifier, an unseen carried object judged by the tactile regulator's M fingertips."""
    return GeometricVerifier(GeometricVerifierConfig(min_grip_contacts=config.tactile_config.min_contacts))


def run_skills(backend: Backend, task: TaskDefinition, skills: list[Skill], config: RunConfig,
               options: SessionOptions, log: RunLog | None = None) -> RunResult:
    """Run ``skills`` on a connected backend with the built-in planner and verifier.

    The run log is ``log`` where given (the caller's to close), else the MCAP at ``options.log_path``, if any.
    """
    perception, nav = make_perception(backend, task, options, task_objects(skills))
    owned = McapRunLog(options.log_path, options.log_camera_period_s) if log is None and options.log_path else None
    try:
        executor = Executor(backend, perception, TargetSeekingPlanner(config.region), _verifier(config), config,
                            log or owned, navigation_perception=nav, obstacles=object_bounds(task),
                            fixture=task.fixture)
        return executor.run(skills)
    finally:
        if owned is not None:
            owned.close()


__all__ = ["APPROACH_NAMES", "PERCEPTION_NAMES", "SessionOptions", "make_perception", "marker_specs",
           "run_skills", "start_pose"]
