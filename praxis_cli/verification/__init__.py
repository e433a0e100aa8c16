"""Whole-skill verification: every keyframe and the paths between them (used by validate and compile)."""

from praxis_cli.verification.report import KeyframeResult, PathResult, SkillReport
from praxis_cli.verification.skill_check import CheckOptions, check_skill, rest_arm_posture, skill_checker

__all__ = [
    "CheckOptions",
    "KeyframeResult",
    "PathResult",
    "SkillReport",
    "check_skill",
    "rest_arm_posture",
    "skill_checker",
]
