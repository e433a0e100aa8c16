"""The runtime on the MuJoCo simulator backend with oracle perception (issue 5 §5), and the run log."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from praxis_cli import backends
from praxis_cli.kinematics import ArmKinematics
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.interface import BackendOptions, StartPose
from praxis_cli.runtime.reach import reach_drop
from praxis_cli.runtime.session import SessionOptions, run_skills
from praxis_cli.schema import load_skill
from praxis_cli.tasks import get_task, random_layout
from tests.runtime.fakes import GraspingFake, task_skill


def _sim_run(task_name, config, start=StartPose(), seed=None, camera=False, **session):  # noqa: B008 - frozen
    task = get_task(task_name)
    layout = task.default_layout() if seed is None else random_layout(task, np.random.default_rng(seed))
    options = BackendOptions(seed=seed or 0, start=start, camera=camera)
    backend = backends.make_backend("sim", task, layout, options)
    with backend:
        return run_skills(backend, task, [task_skill(task_name, layout)], config, SessionOptions(**session))


def test_sim_walks_3m_calibrates_and_lowers_the_pelvis_for_reach():
    """Short default-suite sim run: navigation from 3 m and calibration, then the first skill attempt."""
    result = _sim_run("hand_over", RunConfig(max_retries=0), StartPose(3.0))
    assert result.steps[0].success and result.steps[1].success, result.steps[:2]
    assert any("below the demonstrated height" in e[2] for e in result.events)


def test_sim_without_calibration_stands_where_keyframes_are_out_of_reach_and_fails():
    """At its standing height the pelvis is above the demonstrated one: 7 of the 29 object-anchored keyframes do
    not converge there (22 do; 25 at a 2 cm drop), and the run fails.

    Which way the pick fails varies: its keyframes lie at the edge of reach (in session 5 they missed by 2.5-7 mm;
    in session 6 they were reached and the cup tipped in the hand).
    """
    config = RunConfig(navigate=False, calibrate=False, max_retries=0)
    choice = reach_drop(task_skill("hand_over"), ArmKinematics(), config.ik, wrap_shift_m=config.wrap_shift_m,
                        wrap_clearance_m=config.wrap_clearance_m)
    assert choice.reached_at_zero < choice.reached <= choice.total
    result = _sim_run("hand_over", config)
    assert not result.success and not result.steps[2].success, result.steps
    assert not any("below the demonstrated height" in e[2] for e in result.events)


@pytest.mark.slow
def test_camera_perception_completes_pour_water_through_hidden_markers():
    """ArUco on the rendered head-camera frames: every step, first attempt, no stale-perception stop.

    The closing hand hides the cup's marker for over a second (the pose it was grounded on stands meanwhile);
    the bottle, turned in the hand, faces its marker away while it is carried and after it is put down (it is
    where the hold puts it, then where it was let go of).
    """
    result = _sim_run("pour_water", RunConfig(max_retries=0), StartPose(3.0), camera=True, perception="camera")
    assert result.success, result.steps


BOTTLE_LEFT_LYING = (
    "the run passes every keyframe's check but ends with the bottle lying ~90 deg over, which the check after the "
    "rest posture (session 23) now reports; before it these runs counted as complete (not yet traced)"
)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("task_name", "seed"),
    [
        ("pour_water", None),
        pytest.param("pour_water", 7, marks=pytest.mark.xfail(reason=BOTTLE_LEFT_LYING, strict=False)),
        ("hand_over", None),
        ("hand_over", 7),
    ],
)
def test_task_completes_every_step_in_simulation(task_name, seed):
    result = _sim_run(task_name, RunConfig(), StartPose(3.0), seed=seed)
    assert result.success, result.steps


@pytest.fixture(scope="module")
def compiled(tmp_path_factory):
    """Task -> its sample demo compiled with its recorded hand track (the ground-truth landmarks), once.

    The geometry-only path of ``praxis compile --hand-track-topic``: ArUco on the recorded colour images for the
    objects, the recorded hand track instead of MediaPipe (whose right hand misses these demos' picks, hidden
    behind the cup and the bottle it takes: docs/HANDS.md).
    """
    from praxis_cli.compile import CompileOptions, compile_demo
    from tests.compile.gt_tracks import HAND_TOPIC, copy_with_tracks

    skills = {}

    def skill(task_name: str):
        if task_name not in skills:
            demo = tmp_path_factory.mktemp("compiled") / f"{task_name}_tracked.mcap"
            sample = Path(__file__).parents[2] / "sample_demos" / f"{task_name}.mcap"
            copy_with_tracks(sample, demo, hands=True, objects=False)
            result = compile_demo(demo, CompileOptions(task=task_name, hand_track_topic=HAND_TOPIC))
            assert result.skill.arms.left and result.skill.arms.right
            skills[task_name] = result.skill
        return skills[task_name]

    return skill


@pytest.mark.slow
@pytest.mark.parametrize("task_name", ["hand_over", "pour_water"])
@pytest.mark.parametrize("seed", [None, 0])
def test_a_skill_compiled_from_the_sample_demo_completes_every_step(compiled, task_name, seed, request):
    if (task_name, seed) == ("pour_water", None):
        request.applymarker(pytest.mark.xfail(reason=BOTTLE_LEFT_LYING, strict=False))
    """Compile, then run: the default layout and a randomised one, 3 m straight, oracle perception."""
    task = get_task(task_name)
    layout = task.default_layout() if seed is None else random_layout(task, np.random.default_rng(seed))
    backend = backends.make_backend("sim", task, layout, BackendOptions(seed=seed or 0, start=StartPose(3.0)))
    with backend:
        result = run_skills(backend, task, [compiled(task_name)], RunConfig(), SessionOptions())
    assert result.success, result.steps


def test_run_log_holds_every_topic(tmp_path):
    task = get_task("hand_over")
    backend = GraspingFake(task.default_layout().poses)
    backend.connect()
    path = tmp_path / "run.mcap"
    run_skills(backend, task, [task_skill("hand_over")], RunConfig(navigate=False, max_retries=0),
               SessionOptions(log_path=path, log_camera_period_s=0.5))
    with path.open("rb") as f:
        reader = make_reader(f)
        counts: dict[str, int] = {}
        for _, channel, _ in reader.iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    for topic in ("/praxis/config", "/praxis/joint_states", "/praxis/command", "/praxis/tf", "/praxis/tf_ee",
                  "/praxis/tactile", "/praxis/grasp", "/praxis/events"):
        assert counts.get(topic, 0) > 0, (topic, counts)
    images = [t for t in counts if "image" in t or "color" in t]
    assert images and counts[images[0]] >= 5, counts


@pytest.mark.slow
@pytest.mark.parametrize(("task_name", "seed"), [("hand_over", None), ("hand_over", 0), ("pour_water", None),
                                               ("pour_water", 0)])
def test_the_mediapipe_sample_skill_completes_every_step(task_name, seed):
    """The committed sample skill (MediaPipe, the README main job's compile; ``test_sample_skills`` keeps it in
    step with the compiler): 3 m straight, oracle perception. Pour Water's default layout completes since its
    left hand opens fully and backs out level before it rises from the cup it put down (docs/RUNTIME.md,
    session 14)."""
    task = get_task(task_name)
    skill = load_skill(Path(__file__).parents[2] / "skills" / f"{task_name}.skill.json")
    layout = task.default_layout() if seed is None else random_layout(task, np.random.default_rng(seed))
    backend = backends.make_backend("sim", task, layout, BackendOptions(seed=seed or 0, start=StartPose(3.0)))
    with backend:
        result = run_skills(backend, task, [skill], RunConfig(), SessionOptions())
    assert result.success, result.steps
