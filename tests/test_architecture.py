"""The import layers of docs/ARCHITECTURE.md, enforced on the source text."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "praxis_cli"

# Which praxis subpackages each subpackage may import (besides itself, praxis_cli.errors and praxis_cli.atomic,
# the stdlib-only modules every layer may use).
ALLOWED: dict[str, set[str]] = {
    "geometry": set(),
    "robots": {"geometry"},
    "kinematics": {"geometry", "robots"},
    "schema": {"geometry"},
    "verification": {"geometry", "robots", "kinematics", "schema"},
    "recording": {"geometry", "robots"},
    "perception": {"geometry", "robots", "recording"},
    "tasks": {"geometry", "robots"},
    "synth": {"geometry", "robots", "recording", "perception", "tasks"},
    "compile": {
        "geometry",
        "robots",
        "kinematics",
        "schema",
        "verification",
        "recording",
        "perception",
        "tasks",
    },
    "runtime": {
        "geometry",
        "robots",
        "kinematics",
        "schema",
        "verification",
        "recording",
        "perception",
        "tasks",
        "compile",
    },
    "backends": {"geometry", "robots", "kinematics", "schema", "perception", "tasks", "runtime", "recording"},
    "cli": {"*"},
}
# Hardware SDKs and viewers: imported only inside the functions that need them, never at module level.
LAZY_ONLY = {"bc_stark_sdk", "unitree_sdk2py", "cyclonedds", "rerun", "viser", "mujoco.viewer", "meshcat"}
# Heavy libraries the CLI must not load before a command needs them (start-up time, headless boxes).
HEAVY = {"mujoco", "cv2", "mediapipe", "torch", *LAZY_ONLY}


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py"))


def _subpackage(path: Path) -> str:
    rel = path.relative_to(PACKAGE).parts
    return rel[0] if len(rel) > 1 else ""


def _imports(tree: ast.AST, *, top_level_only: bool) -> list[str]:
    nodes = tree.body if top_level_only and isinstance(tree, ast.Module) else list(ast.walk(tree))
    names: list[str] = []
    for node in nodes:
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.append(node.module)
    return names


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_point_one_way(path: Path) -> None:
    sub = _subpackage(path)
    allowed = ALLOWED.get(sub, set())
    for name in _imports(ast.parse(path.read_text()), top_level_only=False):
        parts = name.split(".")
        if parts[0] != "praxis_cli" or len(parts) < 2 or parts[1] in {sub, "errors", "atomic", "headless"}:
            continue
        assert "*" in allowed or parts[1] in allowed, f"{path.name} ({sub}) imports {name}"
        assert parts[1] != "cli" or sub == "cli", f"{path.name} imports the CLI"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_heavy_modules_are_imported_lazily(path: Path) -> None:
    for name in _imports(ast.parse(path.read_text()), top_level_only=True):
        assert name not in LAZY_ONLY and name.split(".")[0] not in LAZY_ONLY, (
            f"{path.name} imports {name} at module level"
        )


def test_geometry_imports_only_numpy() -> None:
    for path in (PACKAGE / "geometry").glob("*.py"):
        for name in _imports(ast.parse(path.read_text()), top_level_only=False):
            root = name.split(".")[0]
            assert root in {"numpy", "praxis_cli", "__future__", *sys.stdlib_module_names}, (path.name, name)
            if root == "praxis_cli":
                assert name.startswith(("praxis_cli.geometry", "praxis_cli.errors")), (path.name, name)


def test_cli_start_up_imports_no_heavy_module() -> None:
    code = "import sys, json, praxis_cli.cli.app; print(json.dumps(sorted(sys.modules)))"
    loaded = set(
        json.loads(
            subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
        )
    )
    assert not {m for m in loaded if m.split(".")[0] in HEAVY}


def test_public_api_lists_only_names_that_exist() -> None:
    import importlib

    for module_name in ("praxis_cli", "praxis_cli.geometry", "praxis_cli.schema", "praxis_cli.errors"):
        module = importlib.import_module(module_name)
        for name in module.__all__:
            assert hasattr(module, name), f"{module_name}.__all__ names missing {name}"
