"""The straight final approach into a grasp keyframe (runtime/approach.py) and its use by the skill runner."""

from dataclasses import replace

import numpy as np
import pytest

from praxis_cli.geometry import SE3, Side
from praxis_cli.kinematics import ArmKinematics, IKResult
from praxis_cli.perception.objects.oracle import OracleConfig, OracleEstimator
from praxis_cli.robots.g1 import NOMINAL_PELVIS_HEIGHT_M
from praxis_cli.runtime.approach import (
    APPROACH_M,
    CARRY_STEP_M,
    CARRY_STEP_RAD,
    MAX_PATH_STEP_RAD,
    STEP_M,
    approach_poses,
    carry_poses,
    is_grasp_approach,
    joint_path,
)
from praxis_cli.runtime.config import RunConfig
from praxis_cli.runtime.executor import Executor
from praxis_cli.runtime.navigation import TargetSeekingPlanner
from praxis_cli.runtime.regrounding import CLOSED_SUM, HOLD_PERCENTILE, closed_sum
from praxis_cli.runtime.schedule import Knot, build_schedule, interpolate_targets
from praxis_cli.runtime.verifier import AlwaysSucceeds
from praxis_cli.schema import Pose
from praxis_cli.tasks import get_task
from tests.runtime.fakes import GraspingFake, task_skill


def test_only_the_keyframe_where_the_open_hand_arrives_to_grasp_is_an_approach():
    skill = task_skill("hand_over")
    right = [i for i in range(len(skill.arms.right)) if is_grasp_approach(list(skill.arms.right), i)]
    left = [i for i in range(len(skill.arms.left)) if is_grasp_approach(list(skill.arms.left), i)]
    assert right == [3] and left == [4]  # the cup's side grasp (R) and its top grasp at the hand-over (L)
    assert sum(skill.arms.right[5].motor_commands) > sum(skill.arms.right[3].motor_commands)


def _moved(kf, dp):
    return kf.model_copy(update={"T_robot_ee": Pose.from_se3(SE3.from_translation(dp) @ kf.T_robot_ee.to_se3())})


def test_a_wrist_creeping_while_the_hand_closes_still_closes_in_place():
    """A person's wrist moves a few millimetres while the fingers close (6 mm at the Hand Over sample's grasp)."""
    right = list(task_skill("hand_over").arms.right)
    for j in (4, 5):  # the keyframes where the hand waits and closes, 6 mm and 12 mm on
        right[j] = _moved(right[j], (0.0, 0.006 * (j - 3), 0.0))
    assert [i for i in range(len(right)) if is_grasp_approach(right, i)] == [3]
    right[5] = _moved(right[5], (0.0, 0.02, 0.0))  # a hand that moves on while closing is not a grasp in place
    assert not is_grasp_approach(right, 3)


def _with_sum(kf, total):
    m = np.asarray(kf.motor_commands, float)
    return kf.model_copy(update={"motor_commands": [int(v) for v in np.floor(m * total / m.sum())]})


def test_a_curled_pre_shape_below_half_the_arms_hold_closure_is_still_open():
    """MediaPipe curls a hand approaching a cup more than the person did (Hand Over's left: 1782 before contact)."""
    right = list(task_skill("hand_over").arms.right)
    hold = float(np.percentile([sum(kf.motor_commands) for kf in right], HOLD_PERCENTILE))
    for j in (3, 4):  # arrival and waiting: curled past the fixed floor, below half the hold
        right[j] = _with_sum(right[j], 0.5 * hold - 100)
    assert sum(right[3].motor_commands) > CLOSED_SUM and closed_sum(right) == pytest.approx(0.5 * hold)
    assert [i for i in range(len(right)) if is_grasp_approach(right, i)] == [3]
    right[4] = _with_sum(right[4], 0.5 * hold + 100)  # closed at the keyframe after the arrival
    assert is_grasp_approach(right, 3) and not is_grasp_approach(right, 4)


def test_an_arm_that_never_holds_firmly_is_closed_from_the_fixed_floor():
    right = [_with_sum(kf, min(sum(kf.motor_commands), 1800)) for kf in task_skill("hand_over").arms.right]
    assert closed_sum(right) == CLOSED_SUM


def test_a_hand_arriving_from_a_few_centimetres_away_is_an_approach():
    """MediaPipe lost Hand Over's left hand for 0.8 s and saw it again 3-4 cm from where it closed."""
    right = list(task_skill("hand_over").arms.right)
    right[2] = right[3].model_copy(update={"T_robot_ee": _moved(right[3], (0.0, 0.0, 0.03)).T_robot_ee})
    assert is_grasp_approach(right, 3)
    right[2] = _moved(right[3], (0.0, 0.0, 0.01))  # the same pose: the approach starts before it
    assert not is_grasp_approach(right, 3)


def test_an_arm_waits_at_its_pre_grasp_until_its_approach_starts():
    """Between a pre-grasp and a grasp approach the other arm's knots do not pull the hand toward the object."""
    schedule = build_schedule(task_skill("hand_over"))
    right = schedule.keyframes[Side.RIGHT]
    i = next(i for i in range(len(right)) if is_grasp_approach(right, i))
    q_pre, q_grasp = np.full(7, 0.1), np.full(7, 0.5)
    mid = 0.5 * (right[i - 1].t_s + right[i].t_s)
    between = replace(schedule, knots=(Knot(mid, right[i].step, {Side.LEFT: 0}),))
    solved = {i - 1: q_pre, i: q_grasp}
    assert np.allclose(interpolate_targets(between, Side.RIGHT, solved, np.zeros(7), 0), q_pre)
    later = 0.5 * (right[i - 2].t_s + right[i - 1].t_s)  # an ordinary segment is blended
    solved = {i - 2: q_pre, i - 1: q_grasp}
    blend = interpolate_targets(replace(between, knots=(Knot(later, right[i].step, {}),)), Side.RIGHT, solved,
                                np.zeros(7), 0)
    s = (later - right[i - 2].t_s) / (right[i - 1].t_s - right[i - 2].t_s)
    assert 0.0 < s < 1.0 and np.allclose(blend, (1 - s) * q_pre + s * q_grasp)


class _RightArmAndHandFake(GraspingFake):
    """Records the right arm's joint commands and whether its hand is commanded closed (flexion >= 400)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.right_q: list[np.ndarray] = []
        self.right_closed: list[bool] = []

    def command(self, command):
        sent = super().command(command)
        if Side.RIGHT in sent.arm_q:
            self.right_q.append(np.array(sent.arm_q[Side.RIGHT]))
            motors = sent.hand_motors.get(Side.RIGHT, np.zeros(6))
            self.right_closed.append(bool(np.mean(np.asarray(motors)[[0, 2, 3, 4, 5]]) >= 400))
        return sent


def _with_left_knot_before_right_approach(skill):
    """Pour Water with a left keyframe (the left holding still) between the right's pre-grasp and approach."""
    right, left = list(skill.arms.right), list(skill.arms.left)
    i = next(i for i in range(len(right)) if is_grasp_approach(right, i))
    t_mid = 0.5 * (right[i - 1].t_s + right[i].t_s)
    held = max((k for k in left if k.t_s < t_mid), key=lambda k: k.t_s)
    left = sorted([*left, held.model_copy(update={"t_s": t_mid, "step": right[i].step})], key=lambda k: k.t_s)
    return skill.model_copy(update={"arms": skill.arms.model_copy(update={"left": left})})


def test_an_arm_waits_at_the_robots_own_pre_grasp_while_the_other_arm_moves():
    """Replaced by the robot's pre-grasp, the person's is not visited on the other arm's knot before the approach.

    A compiled Pour Water hand went from the robot's pre-grasp back to the person's, beside the bottle, and
    tipped it; from the robot's pre-grasp on, the hand now stays on the grasp's palm-normal line.
    """
    from praxis_cli.runtime.manipulation import PREGRASP_BACKOFFS_M

    task = get_task("pour_water")
    backend = _RightArmAndHandFake(task.default_layout().poses)
    backend.connect()
    perception = OracleEstimator(backend.object_poses, OracleConfig(position_noise_m=0.0, rotation_noise_rad=0.0))
    skill = _with_left_knot_before_right_approach(task_skill("pour_water"))
    config = RunConfig(navigate=False, max_retries=0)
    Executor(backend, perception, TargetSeekingPlanner(), AlwaysSucceeds(), config).run([skill])
    kin = ArmKinematics()
    g = backend.right_closed.index(True)  # where the hand begins to close on the bottle
    T_grasp = kin.forward(backend.right_q[g], "right")
    normal, p_grasp = T_grasp.rotation.as_matrix()[:, 2], T_grasp.translation
    ee = np.array([kin.forward(q, "right").translation for q in backend.right_q[:g]])
    starts = [np.linalg.norm(ee - (p_grasp - b * normal), axis=1) for b in PREGRASP_BACKOFFS_M]
    arrived = min(int(np.argmax(d < 0.002)) for d in starts if (d < 0.002).any())
    rel = ee[arrived:] - p_grasp
    off_line = np.linalg.norm(rel - (rel @ normal)[:, None] * normal, axis=1)
    assert len(rel) > 10 and off_line.max() < 0.003, off_line.max()


def test_approach_ends_straight_along_the_palm_normal():
    T_grasp = SE3.from_rpy_xyz((0.9, 0.1, -0.3), (0.35, -0.2, 0.05))
    T_from = SE3.from_rpy_xyz((0.5, 0.0, 0.2), (0.25, -0.3, 0.15))
    poses = approach_poses(T_from, T_grasp)
    assert np.allclose(poses[-1].as_matrix(), T_grasp.as_matrix())
    normal = T_grasp.rotation.as_matrix()[:, 2]
    straight = poses[-int(round(APPROACH_M / STEP_M)) - 1 :]
    for a, b in zip(straight, straight[1:], strict=False):
        step = b.translation - a.translation
        assert np.linalg.norm(step) <= STEP_M + 1e-9
        assert np.allclose(np.cross(step, normal), 0.0, atol=1e-9) and step @ normal > 0
        assert np.allclose(b.rotation.as_matrix(), T_grasp.rotation.as_matrix())


class _RecordingFake(GraspingFake):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.right_q: list[np.ndarray] = []

    def command(self, command):
        sent = super().command(command)
        if Side.RIGHT in sent.arm_q:
            self.right_q.append(np.array(sent.arm_q[Side.RIGHT]))
        return sent


def _approach_deviation(straight: bool) -> tuple[float, int]:
    """Largest distance [m] of the commanded right EE from the grasp's palm-normal line on its way in from the
    pre-grasp distance (``APPROACH_M``), and the number of commands on that way."""
    task = get_task("hand_over")
    backend = _RecordingFake(task.default_layout().poses)
    backend.connect()
    perception = OracleEstimator(backend.object_poses, OracleConfig(position_noise_m=0.0, rotation_noise_rad=0.0))
    config = RunConfig(navigate=False, max_retries=0, straight_approach=straight, wrap_shift_m=0.0,
                       wrap_clearance_m=0.0)  # the demonstrated grasp pose itself (grasp mapping: test_grasp_mapping)
    Executor(backend, perception, TargetSeekingPlanner(), AlwaysSucceeds(), config).run([task_skill("hand_over")])
    kin = ArmKinematics()
    drop = NOMINAL_PELVIS_HEIGHT_M - backend.observe().base.height_m  # calibration lowered the pelvis
    T_grasp = SE3.from_translation((0.0, 0.0, drop)) @ task_skill("hand_over").arms.right[3].T_robot_ee.to_se3()
    ee = np.array([kin.forward(q, "right").translation for q in backend.right_q])
    T_near = min((kin.forward(q, "right") for q in backend.right_q),
                 key=lambda T: np.linalg.norm(T.translation - T_grasp.translation))  # the grasp as reached
    normal, p_grasp = T_near.rotation.as_matrix()[:, 2], T_near.translation
    rel = ee - p_grasp
    dist = np.linalg.norm(rel, axis=1)
    arrive = int(np.argmax(dist < 0.003))  # the first time the hand is at the grasp
    start = int(np.flatnonzero(dist[:arrive] > 0.9 * APPROACH_M)[-1]) + 1  # ... in from 90% of the approach
    along = rel[start:arrive] @ normal
    off_line = np.linalg.norm(rel[start:arrive] - along[:, None] * normal, axis=1)
    return float(off_line.max()), arrive - start


@pytest.mark.parametrize("straight", [True, False])
def test_the_hand_enters_the_grasp_on_the_palm_normal_only_with_the_straight_approach(straight):
    deviation, samples = _approach_deviation(straight)
    if straight:
        assert samples >= 10 and deviation < 0.003, (deviation, samples)  # 2.7 mm onto the tall cup (8 cm: 1.1 mm)
    else:
        assert deviation > 0.005, deviation  # the joint-space arc from the demonstrated pre-grasp


def test_only_an_empty_hand_far_from_its_reference_object_may_fall_back_to_its_demonstrated_pose():
    from praxis_cli.runtime.regrounding import anchors
    from praxis_cli.runtime.retreat import away_from as _away_from

    right = list(task_skill("hand_over").arms.right)
    a = anchors(right)
    assert _away_from(a[0], empty_hand=True)  # resting 20 cm from the cup before the reach
    assert not _away_from(a[0], empty_hand=False)
    assert not _away_from(a[3], empty_hand=True)  # the grasp pose itself
    assert not any(_away_from(x, empty_hand=True) for x in a[5:8])  # carrying the cup


def test_a_carry_moves_on_the_straight_line_with_the_rotation_slerped():
    T0 = SE3.from_rpy_xyz((0.1, -0.2, 0.3), (0.30, -0.20, 0.10))
    T1 = SE3.from_rpy_xyz((0.1, -0.2, 1.1), (0.32, -0.05, 0.25))
    poses = carry_poses(T0, T1)
    assert poses[-1].distance_to(T1)[0] < 1e-12 and poses[-1].distance_to(T1)[1] < 1e-9
    chain = [T0, *poses]
    for a, b in zip(chain[:-1], chain[1:], strict=True):
        shift, turn = a.distance_to(b)
        assert shift <= CARRY_STEP_M + 1e-12 and turn <= CARRY_STEP_RAD + 1e-9
    d = T1.translation - T0.translation
    for T in poses:  # every position on the segment
        v = T.translation - T0.translation
        assert np.linalg.norm(np.cross(v, d)) < 1e-12


class _JumpingKinematics:
    """Solves every pose, but the k-th solution lands ``jump_rad`` away on every joint (another IK branch)."""

    def __init__(self, jump_at: int, jump_rad: float) -> None:
        self.calls, self.jump_at, self.jump_rad = 0, jump_at, jump_rad

    def solve_ik(self, target, side, q0, options):  # noqa: ANN001, ANN201
        self.calls += 1
        step = self.jump_rad if self.calls == self.jump_at else 0.01
        return IKResult(True, np.asarray(q0, float) + step, 0.0, 0.0, 1, 0)


def test_a_path_whose_ik_jumps_to_another_branch_is_refused():
    poses = [SE3.identity()] * 6
    q0 = np.zeros(7)
    path = joint_path(_JumpingKinematics(4, 0.05), "right", q0, poses, RunConfig().ik)
    assert path is not None and path.shape == (7, 7)
    assert joint_path(_JumpingKinematics(4, MAX_PATH_STEP_RAD + 0.01), "right", q0, poses, RunConfig().ik) is None
    onto_the_first = joint_path(_JumpingKinematics(1, 1.0), "right", q0, poses, RunConfig().ik)
    assert onto_the_first is not None and np.allclose(onto_the_first[1], 1.0)


def test_every_keyframe_of_a_grasp_is_regrounded_with_the_closing_keyframes_relation():
    """The straight approach ends where the hand closed, not 1.2 cm short where the person's hand arrived."""
    from praxis_cli.runtime.grasp_mapping import grasp_relation

    skill = task_skill("hand_over")
    right = list(skill.arms.right)
    for j in (4, 5):
        right[j] = _moved(right[j], (0.0, 0.006 * (j - 3), 0.0))
    schedule = build_schedule(skill.model_copy(update={"arms": skill.arms.model_copy(update={"right": right})}))
    closing = schedule.anchors[Side.RIGHT][5].T_object_ee
    for i in (3, 4, 5):
        assert np.allclose(grasp_relation(schedule, Side.RIGHT, i).as_matrix(), closing.as_matrix())
    assert not np.allclose(schedule.anchors[Side.RIGHT][3].T_object_ee.as_matrix(), closing.as_matrix())
    lift = schedule.anchors[Side.RIGHT][6]  # after the grasp: its own relation
    assert grasp_relation(schedule, Side.RIGHT, 6) is lift.T_object_ee
