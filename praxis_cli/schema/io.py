"""Reading and writing skill files: version dispatch, clear errors, atomic and deterministic writes."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from praxis_cli.atomic import write_atomic
from praxis_cli.errors import SchemaError
from praxis_cli.schema.skill_v1 import SCHEMA_VERSION_V1, SkillV1

Skill = SkillV1
"""The latest skill version; every reader returns it (older versions are migrated)."""

_READERS: dict[str, type[BaseModel]] = {SCHEMA_VERSION_V1: SkillV1}
_MAX_BYTES = 256 * 1024 * 1024


def supported_versions() -> list[str]:
    """The ``schema_version`` values this praxis reads."""
    return sorted(_READERS)


def _decode(data: bytes, source: str) -> dict[str, Any]:
    if b"\x00" in data[:4096]:
        raise SchemaError(f"{source}: binary data, expected a JSON skill file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise SchemaError(
            f"{source}: not UTF-8 text (byte {err.start}), expected a JSON skill file"
        ) from None
    if not text.strip():
        raise SchemaError(f"{source}: empty file, expected a JSON skill file")
    try:
        document = json.loads(text)
    except json.JSONDecodeError as err:
        raise SchemaError(
            f"{source}: invalid JSON at line {err.lineno} column {err.colno} ({err.msg}); truncated or not a skill?"
        ) from None
    if not isinstance(document, dict):
        raise SchemaError(f"{source}: top level is a JSON {type(document).__name__}, expected an object")
    return document


def _first_error(err: ValidationError) -> str:
    first = err.errors()[0]
    where = ".".join(str(p) for p in first["loc"]) or "(top level)"
    more = f" (and {err.error_count() - 1} more)" if err.error_count() > 1 else ""
    return f"{where}: {first['msg']}{more}"


def parse_skill(data: bytes, source: str = "<skill>") -> Skill:
    """Parse and validate skill bytes, migrating older schema versions to the latest.

    Raises:
        SchemaError: for binary, truncated or non-JSON data, an unknown ``schema_version``, or any schema
            violation; the message names the field and what was expected.
    """
    document = _decode(data, source)
    version = document.get("schema_version")
    reader = _READERS.get(version) if isinstance(version, str) else None
    if reader is None:
        raise SchemaError(
            f"{source}: schema_version is {version!r}, expected one of {', '.join(supported_versions())}"
        )
    try:
        skill = reader.model_validate(document)
    except ValidationError as err:
        raise SchemaError(f"{source}: {_first_error(err)}") from None
    assert isinstance(skill, SkillV1)
    return skill


def load_skill(path: str | os.PathLike[str]) -> Skill:
    """Read a skill file; see :func:`parse_skill`.

    Raises:
        SchemaError: if the file cannot be read or is not a valid skill.
    """
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > _MAX_BYTES:
            raise SchemaError(f"{p}: {size} bytes, expected a skill file under {_MAX_BYTES} bytes")
        data = p.read_bytes()
    except OSError as err:
        raise SchemaError(f"{p}: cannot read ({err.strerror or err})") from None
    return parse_skill(data, str(p))


def dump_skill(skill: Skill) -> bytes:
    """Serialise a skill deterministically: fixed field order, 2-space indent, trailing newline."""
    document = skill.model_dump(mode="json")
    return (json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n").encode("utf-8")


def save_skill(skill: Skill, path: str | os.PathLike[str]) -> None:
    """Write a skill file atomically (nothing half-written on failure)."""
    write_atomic(path, dump_skill(skill))
