"""The between-keyframes pass of compile (compile/path_repair.py): motor steps and colliding paths."""

import numpy as np

from praxis_cli.compile.path_repair import drop_colliding_paths, limit_motor_steps
from praxis_cli.kinematics.hand import angles_from_motors
from praxis_cli.verification import CheckOptions, check_skill
from tests.skill_builder import build_skill


def _with_motors(skill, side, motors):
    kfs = [kf.model_copy(update={"motor_commands": m, "hand_angles_deg": [float(a) for a in angles_from_motors(m)]})
           for kf, m in zip(getattr(skill.arms, side), motors, strict=False)]
    kfs += list(getattr(skill.arms, side))[len(kfs):]
    return skill.model_copy(update={"arms": skill.arms.model_copy(update={side: kfs})})


def test_a_closure_faster_than_the_step_limit_is_spread_over_the_next_keyframes():
    skill = _with_motors(build_skill(4, seed=1, sides=("right",)), "right",
                         [[0] * 6, [900, 1000, 950, 950, 950, 950], [900, 1000, 950, 950, 950, 950], [0] * 6])
    out = [kf.motor_commands for kf in limit_motor_steps(skill, 400).arms.right]
    assert out[1] == [400] * 6 and out[2] == [800, 800, 800, 800, 800, 800] and out[3] == [400] * 6
    assert np.max(np.abs(np.diff(np.array(out), axis=0))) <= 400
    kf = limit_motor_steps(skill, 400).arms.right[1]
    assert np.allclose(kf.hand_angles_deg, angles_from_motors(kf.motor_commands), atol=1e-3)
    assert limit_motor_steps(skill, 1000) == skill  # nothing to limit: the same skill


def test_a_skill_with_free_paths_is_left_alone():
    skill = build_skill(6, seed=2)
    check = CheckOptions()
    report = check_skill(skill, options=check)
    assert report.paths and all(p.collision_free for p in report.paths)
    out, out_report, dropped = drop_colliding_paths(skill, report, check, None, None)
    assert out == skill and out_report is report and dropped == []


def test_an_arms_first_and_last_keyframes_are_never_dropped_and_a_later_path_is_still_mended(monkeypatch):
    import dataclasses

    import praxis_cli.compile.path_repair as pr

    skill = build_skill(4, seed=4, sides=("right",))
    report = check_skill(skill, options=CheckOptions())
    ends = [skill.arms.right[0].t_s, skill.arms.right[-1].t_s, skill.arms.right[2].t_s]
    bad = tuple(dataclasses.replace(report.paths[0], t_start_s=0.0, t_end_s=t, collision_free=False) for t in ends)
    report = dataclasses.replace(report, paths=bad)
    ends_only = dataclasses.replace(report, paths=bad[:2])
    monkeypatch.setattr(pr, "check_skill", lambda s, **_: ends_only)
    out, _, dropped = drop_colliding_paths(skill, report, CheckOptions(), None, None)
    assert [kf.t_s for kf in out.arms.right] == [kf.t_s for i, kf in enumerate(skill.arms.right) if i != 2]
    assert len(dropped) == 1  # then only the end keyframes' paths are left: nothing more is dropped


def test_the_keyframe_ending_a_colliding_path_is_dropped_with_the_paths_reason(monkeypatch):
    import dataclasses

    import praxis_cli.compile.path_repair as pr

    skill = build_skill(5, seed=3, sides=("right",))
    report = check_skill(skill, options=CheckOptions())
    t_end = skill.arms.right[2].t_s
    bad = dataclasses.replace(report.paths[0], t_start_s=skill.arms.right[1].t_s, t_end_s=t_end,
                              collision_free=False, reasons=("self-collision at 3 of 8 samples",))
    report = dataclasses.replace(report, paths=(bad,))
    monkeypatch.setattr(pr, "check_skill", lambda s, **_: dataclasses.replace(report, paths=()))
    out, _, dropped = drop_colliding_paths(skill, report, CheckOptions(), None, None)
    assert [kf.t_s for kf in out.arms.right] == [kf.t_s for i, kf in enumerate(skill.arms.right) if i != 2]
    assert dropped[0][0] == "right" and "self-collision at 3 of 8 samples" in dropped[0][2]
