"""The body's standoff from the table: its front at each height, and calibration's forward reference."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from praxis_cli.geometry import SE3
from praxis_cli.perception.objects.oracle import OracleConfig, OracleEstimator
from praxis_cli.robots.assembly import g1_revo2_model
from praxis_cli.runtime.calibration import calibration_feature
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.executor import Executor
from praxis_cli.runtime.navigation import TargetSeekingPlanner
from praxis_cli.runtime.standoff import (
    STANDOFF_MARGIN_M,
    FixtureSlab,
    body_front_m,
    fixture_slabs,
    forward_reference,
)
from praxis_cli.runtime.verifier import AlwaysSucceeds
from praxis_cli.tasks import get_task
from tests.runtime.fakes import GraspingFake, task_skill


def _pelvis_box():
    pelvis = next(link for link in g1_revo2_model().links if link.name == "pelvis")
    return pelvis.collision[0]


def test_the_front_at_pelvis_height_is_the_pelvis_box_face():
    box = _pelvis_box()
    front = box.center[0] + box.size[0] / 2.0
    assert body_front_m(-0.08, -0.05) == pytest.approx(front)


def test_the_torso_reaches_farther_forward_than_the_pelvis_above_it():
    """The torso capsule (radius 9 cm) stands out past the pelvis box (7 cm) from about 5 cm above the pelvis."""
    assert body_front_m(0.06, 0.09) > body_front_m(-0.08, -0.05)
    assert body_front_m(1.0, 1.1) == -np.inf


def test_the_table_edge_is_its_nearest_slab():
    task = get_task("hand_over")
    slabs = fixture_slabs(task.fixture, task.T_robot_fixture)
    top = min(slabs, key=lambda s: s.x_near_m)
    assert top.x_near_m == pytest.approx(0.15) and top.z_high_m == pytest.approx(-0.053)


@settings(max_examples=60, deadline=None)
@given(x_ref=st.floats(0.3, 0.5), feature_x=st.floats(0.3, 0.6), edge=st.floats(0.05, 0.3),
       top=st.floats(-0.15, 0.15), rise=st.floats(0.0, 0.19))
def test_the_forward_reference_keeps_the_margin_and_is_the_papers_where_there_is_room(x_ref, feature_x, edge, top,
                                                                                      rise):
    slab = FixtureSlab(edge, top - 0.03, top)
    out = forward_reference(x_ref, feature_x, [slab], rise)
    edge_after = edge + (out - feature_x)  # the robot moves so that the feature lands at ``out``
    front = body_front_m(slab.z_low_m + rise, slab.z_high_m + rise)
    assert out >= x_ref
    if np.isfinite(front):
        assert edge_after >= front + STANDOFF_MARGIN_M - 1e-9
        assert out == pytest.approx(x_ref) or edge_after == pytest.approx(front + STANDOFF_MARGIN_M)


def _calibrated(table_shift_x, fixture):
    """A fake-backend run to the end of calibration with the table moved ``table_shift_x`` [m] toward the robot."""
    task = get_task("pour_water")
    poses = {**task.default_layout().poses,
             task.fixture.name: SE3.from_translation((table_shift_x, 0.0, 0.0)) @ task.T_robot_fixture}
    backend = GraspingFake(poses)
    backend.connect()
    perception = OracleEstimator(backend.object_poses, OracleConfig(position_noise_m=0.0, rotation_noise_rad=0.0))
    config = RunConfig(navigate=False, max_retries=0, wrap_shift_m=0.0, wrap_clearance_m=0.0)
    executor = Executor(backend, perception, TargetSeekingPlanner(), AlwaysSucceeds(), config,
                        fixture=task.fixture if fixture else None)
    result = executor.run([task_skill("pour_water")])
    return result, backend, task


def test_calibration_stands_back_from_a_table_whose_edge_the_paper_reference_would_reach():
    """Objects 9 cm farther behind the table's edge: at x_ref = 0.4 the edge would be 3 cm ahead of the pelvis,
    inside its 7 cm box."""
    result, backend, task = _calibrated(-0.09, fixture=True)
    assert any("the body keeps its standoff from the table" in e[2] for e in result.events), result.events
    edge = min(s.x_near_m for s in fixture_slabs(task.fixture, backend.object_poses()[task.fixture.name]))
    top = max(s.z_high_m for s in fixture_slabs(task.fixture, backend.object_poses()[task.fixture.name]))
    eps_x = RunConfig().calibration.eps_x_m
    assert edge >= body_front_m(top - 0.03, top) + STANDOFF_MARGIN_M - eps_x


def test_without_the_fixture_calibration_keeps_the_paper_reference():
    result, backend, task = _calibrated(-0.09, fixture=False)
    assert not any("standoff" in e[2] for e in result.events)
    positions = {n: T.translation for n, T in backend.object_poses().items() if n != task.fixture.name}
    assert calibration_feature(positions).x == pytest.approx(RunConfig().calibration.x_ref_m, abs=0.03)

