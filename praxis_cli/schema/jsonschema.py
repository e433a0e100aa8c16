"""The published JSON Schema of the skill file (committed in ``schemas/``)."""

from __future__ import annotations

import json
from typing import Any

from pydantic.json_schema import GenerateJsonSchema

from praxis_cli.schema.skill_v1 import SkillV1

SCHEMA_ID_V1 = "https://praxis.dev/schemas/skill.v1.schema.json"


class _WithDialect(GenerateJsonSchema):
    def generate(self, schema: Any, mode: Any = "validation") -> dict[str, Any]:
        document = super().generate(schema, mode=mode)
        return {"$schema": self.schema_dialect, "$id": SCHEMA_ID_V1, **document}


def skill_json_schema() -> dict[str, Any]:
    """The JSON Schema (2020-12) of ``praxis.skill/1`` files."""
    return SkillV1.model_json_schema(mode="validation", schema_generator=_WithDialect)


def skill_json_schema_text() -> str:
    """The schema as committed: sorted keys, 2-space indent, trailing newline."""
    return json.dumps(skill_json_schema(), indent=2, sort_keys=True) + "\n"
