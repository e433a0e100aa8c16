"""Scripted demonstrations: timing, steps, events, holds, articulation and hand placement."""

from __future__ import annotations

import numpy as np
import pytest

from praxis_cli.errors import InvalidInputError
from praxis_cli.geometry import Side
from praxis_cli.tasks import TASK_NAMES, demo_script, get_task, hand_state_at, object_poses_at, random_layout
from praxis_cli.tasks.fixtures import TABLE_TOP_Z

DT = 0.02


def _layouts(name: str):
    task = get_task(name)
    return [task.default_layout(), random_layout(task, np.random.default_rng(3))]


def _surface_distance(geom, p_object: np.ndarray) -> float:
    """Distance [m] from a point in the object frame to a primitive's surface (negative inside)."""
    q = geom.T_object_geom.inverse() @ p_object
    s = geom.size
    if geom.shape == "box":
        d = np.abs(q) - np.asarray(s)
        return float(np.linalg.norm(np.maximum(d, 0)) + min(d.max(), 0.0))
    if geom.shape == "sphere":
        return float(np.linalg.norm(q) - s[0])
    if geom.shape == "capsule":
        return float(np.linalg.norm(q - [0, 0, np.clip(q[2], -s[1], s[1])]) - s[0])
    d = np.array([np.hypot(q[0], q[1]) - s[0], abs(q[2]) - s[1]])
    return float(np.linalg.norm(np.maximum(d, 0)) + min(d.max(), 0.0))


@pytest.mark.parametrize("name", TASK_NAMES)
def test_duration_is_human_like_and_speed_scales_it(name: str) -> None:
    slow, fast = demo_script(name), demo_script(name, speed=2.0)
    assert 10.0 <= slow.duration_s <= 30.0
    assert fast.duration_s == pytest.approx(slow.duration_s / 2.0)


def test_speed_must_be_positive() -> None:
    with pytest.raises(InvalidInputError, match="speed"):
        demo_script("hand_over", speed=0.0)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_steps_are_the_tasks_in_order_and_inside_the_demo(name: str) -> None:
    task, script = get_task(name), demo_script(name)
    assert [s[2] for s in script.steps] == [s.name for s in task.steps]
    bounds = np.array([s[:2] for s in script.steps])
    assert (bounds[:, 1] > bounds[:, 0]).all() and (bounds[1:, 0] >= bounds[:-1, 1] - 1e-9).all()
    assert bounds[0, 0] >= 0.0 and bounds[-1, 1] <= script.duration_s


@pytest.mark.parametrize("name", TASK_NAMES)
def test_sides_match_the_arms_the_steps_use(name: str) -> None:
    arms = {s.arm for s in get_task(name).steps}
    expected = {Side.LEFT, Side.RIGHT} if arms - {"R"} else {Side.RIGHT}
    assert set(demo_script(name).hands) == expected


@pytest.mark.parametrize("name", TASK_NAMES)
def test_waypoints_and_joint_tracks_are_time_ordered(name: str) -> None:
    script = demo_script(name)
    for waypoints in script.hands.values():
        t = [w.t_s for w in waypoints]
        assert t[0] == 0.0 and np.all(np.diff(t) > 0) and t[-1] == pytest.approx(script.duration_s)
        assert all(len(w.finger_angles_deg) == 11 for w in waypoints)
    for track in script.joint_tracks.values():
        assert np.all(np.diff([p[0] for p in track]) > 0)


@pytest.mark.parametrize("name", TASK_NAMES)
def test_contact_and_release_events_pair_up_per_hand_and_object(name: str) -> None:
    script = demo_script(name)
    open_holds: dict = {}
    for e in script.events:
        key = (e.side, e.object)
        if e.kind == "contact":
            assert key not in open_holds
            open_holds[key] = e.t_s
        else:
            assert open_holds.pop(key) < e.t_s
    assert not open_holds


@pytest.mark.parametrize("name", TASK_NAMES)
def test_joint_tracks_stay_in_their_joints_ranges(name: str) -> None:
    task, script = get_task(name), demo_script(name)
    ranges = {f"{o.name}_{p.name}_joint": p.joint.range for o in task.objects for p in o.parts}
    assert set(script.joint_tracks) <= set(ranges)
    for joint, track in script.joint_tracks.items():
        lo, hi = ranges[joint]
        assert all(lo <= v <= hi for _, v in track)


def _held_at(script, t: float) -> dict[str, Side]:
    held = {}
    for side, waypoints in script.hands.items():
        obj = hand_state_at(waypoints, t)[2]
        if obj is not None:
            assert obj not in held, f"{obj} held by two hands at {t:.2f}"
            held[obj] = side
    return held


@pytest.mark.parametrize("name", TASK_NAMES)
@pytest.mark.parametrize("which", [0, 1])
def test_objects_move_only_when_held_or_riding_and_never_jump(name: str, which: int) -> None:
    layout = _layouts(name)[which]
    script = demo_script(name, layout)
    riding = {r.object for r in script.rides}
    prev = object_poses_at(script, layout, 0.0)
    for t in np.arange(DT, script.duration_s + DT, DT):
        now = object_poses_at(script, layout, t)
        held = set(_held_at(script, t)) | set(_held_at(script, t - DT))
        for obj, T in now.items():
            shift = np.linalg.norm(T.translation - prev[obj].translation)
            assert shift < 0.012, f"{obj} jumped {shift:.3f} m at {t:.2f} s"
            if shift > 1e-9:
                assert obj in held or obj in riding, f"{obj} moved unheld at {t:.2f} s"
            assert T.translation[2] >= TABLE_TOP_Z - 0.04 - 1e-6
        prev = now


@pytest.mark.parametrize("name", TASK_NAMES)
@pytest.mark.parametrize("which", [0, 1])
def test_hand_is_still_at_the_grasp_pose_while_fingers_close_and_2_to_8_cm_from_the_object(
    name: str, which: int
) -> None:
    task, layout = get_task(name), _layouts(name)[which]
    script = demo_script(name, layout)
    for e in (e for e in script.events if e.kind == "contact"):
        waypoints = script.hands[e.side]
        k = next(i for i, w in enumerate(waypoints) if w.t_s == e.t_s)
        assert waypoints[k - 1].T_robot_wrist.distance_to(waypoints[k].T_robot_wrist)[0] < 1e-9
        T_object = object_poses_at(script, layout, e.t_s)[e.object]
        p = (T_object.inverse() @ waypoints[k].T_robot_wrist.translation[None])[0]
        obj = task.object(e.object)
        geoms = [*obj.geoms, *(g for part in obj.parts for g in part.geoms)]
        poses = [g for g in obj.geoms]
        distance = min(_surface_distance(g, p) for g in poses) if poses else np.inf
        if obj.parts:  # a handle on a part: measure to the part's geoms in their zero pose
            for part in obj.parts:
                q = (part.T_object_part.inverse() @ p[None])[0]
                distance = min(distance, *(_surface_distance(g, q) for g in part.geoms))
        assert 0.015 <= distance <= 0.08, f"{e.side} wrist {distance:.3f} m from {e.object}"
        assert geoms


@pytest.mark.parametrize("name", TASK_NAMES)
def test_wrists_stay_above_the_table(name: str) -> None:
    script = demo_script(name)
    for waypoints in script.hands.values():
        for t in np.arange(0.0, script.duration_s, 0.05):
            assert hand_state_at(waypoints, t)[0].translation[2] > TABLE_TOP_Z + 0.02


@pytest.mark.parametrize("name", TASK_NAMES)
def test_back_or_palm_of_the_hand_faces_the_camera_most_of_the_time(name: str) -> None:
    from praxis_cli.tasks import T_ROBOT_CAMERA

    script = demo_script(name)
    for waypoints in script.hands.values():
        faced = []
        for t in np.arange(0.0, script.duration_s, 0.1):
            T = hand_state_at(waypoints, t)[0]
            to_camera = T_ROBOT_CAMERA.translation - T.translation
            normal = T.rotation.as_matrix()[:, 2]
            faced.append(abs(normal @ to_camera) / np.linalg.norm(to_camera) > np.cos(np.deg2rad(75.0)))
        assert np.mean(faced) >= 0.5


def test_a_retreat_backs_the_open_hand_off_along_its_palm_normal_or_its_fingers() -> None:
    from praxis_cli.geometry import SE3
    from praxis_cli.tasks.choreography import Choreography, retreat
    from praxis_cli.tasks.presets import OPEN

    rng = np.random.default_rng(5)
    for along_fingers in (False, True):
        T = SE3.exp(np.concatenate([rng.uniform(-0.3, 0.3, 3), rng.uniform(-1.5, 1.5, 3)]))
        ch = Choreography("hand_over", 1.0)
        ch.start(Side.RIGHT, T)
        retreat(ch, Side.RIGHT, None, SE3.identity(), along_fingers=along_fingers)
        opened, backed = ch.hands[Side.RIGHT].waypoints[1:3]
        assert opened.T_robot_wrist.distance_to(T)[0] == 0.0 and opened.finger_angles_deg == OPEN
        axes = T.rotation.as_matrix()
        axis, distance, lift = (axes[:, 0], 0.08, 0.02) if along_fingers else (axes[:, 2], 0.10, 0.06)
        expected = T.translation - distance * axis + (0.0, 0.0, lift)
        assert np.allclose(backed.T_robot_wrist.translation, expected) and backed.T_robot_wrist.distance_to(T)[1] == 0
