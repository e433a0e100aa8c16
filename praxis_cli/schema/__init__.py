"""Skill file schema (pydantic models at the file boundary) and its reader and writer."""

from praxis_cli.schema.common import (
    ArucoPerception,
    Camera,
    ExternalPerception,
    Intrinsics,
    Marker,
    Pose,
    SkillObject,
    Step,
)
from praxis_cli.schema.io import (
    Skill,
    dump_skill,
    load_skill,
    parse_skill,
    save_skill,
    supported_versions,
    write_atomic,
)
from praxis_cli.schema.jsonschema import skill_json_schema, skill_json_schema_text
from praxis_cli.schema.skill_v1 import (
    SCHEMA_VERSION_V1,
    Arms,
    IKSolution,
    Keyframe,
    Provenance,
    Robot,
    SkillV1,
    Verification,
)

__all__ = [
    "SCHEMA_VERSION_V1",
    "Arms",
    "ArucoPerception",
    "Camera",
    "ExternalPerception",
    "IKSolution",
    "Intrinsics",
    "Keyframe",
    "Marker",
    "Pose",
    "Provenance",
    "Robot",
    "Skill",
    "SkillObject",
    "SkillV1",
    "Step",
    "Verification",
    "dump_skill",
    "load_skill",
    "parse_skill",
    "save_skill",
    "skill_json_schema",
    "skill_json_schema_text",
    "supported_versions",
    "write_atomic",
]
