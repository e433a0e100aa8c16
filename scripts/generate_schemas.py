"""Regenerate the committed JSON Schema files in schemas/ (run after changing praxis_cli/schema)."""

from pathlib import Path

from praxis_cli.schema import skill_json_schema_text
from praxis_cli.schema.io import write_atomic

ROOT = Path(__file__).resolve().parents[1]

if __name__ == "__main__":
    write_atomic(ROOT / "schemas" / "skill.v1.schema.json", skill_json_schema_text().encode())
