"""The committed skills/ (scripts/make_sample_skills.py): each validates, covers its task's arms, regenerates."""

import importlib.util
import json
from pathlib import Path

import pytest

from praxis_cli.cli.app import main as praxis
from praxis_cli.schema import load_skill
from praxis_cli.tasks import get_task

ROOT = Path(__file__).resolve().parents[2]
SKILLS = sorted((ROOT / "skills").glob("*.skill.json"))
ARM_SIDES = {"L": ("left",), "R": ("right",), "both": ("left", "right")}
# Arms the default compile cannot see in a sample demo (docs/COMPILE.md, "Sample skills"): MediaPipe finds
# the hand in too few frames (below CompileOptions.min_detection_rate), so the arm is left out. None from the
# lens blur and the turned grasps of session 2 (three arms were missing before) to session 7's tall Hand Over cup.
KNOWN_MISSING_ARMS: dict[tuple[str, str], str] = {}
"""(task, side) -> why the committed skill has no keyframes for an arm its task uses. Hand Over's right hand,
wrapping the tall cup from behind, was found in 11% of the frames; it is completed from the cup's track
(compile/held_hands.py)."""
REGENERATED = "pour_water"  # the fastest sample to compile


def _script():
    spec = importlib.util.spec_from_file_location("make_sample_skills", ROOT / "scripts" / "make_sample_skills.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _task_sides(task_name: str) -> set[str]:
    return {side for step in get_task(task_name).steps for side in ARM_SIDES[step.arm]}


def test_there_is_a_skill_per_sample_task_the_script_knows():
    assert SKILLS, "skills/ holds no *.skill.json"
    assert {p.name.removesuffix(".skill.json") for p in SKILLS} <= set(_script().TASKS)


@pytest.mark.parametrize("path", SKILLS, ids=lambda p: p.name)
def test_committed_skill_validates(path, capsys):
    assert praxis(["validate", str(path)]) == 0, capsys.readouterr().err


@pytest.mark.parametrize("path", SKILLS, ids=lambda p: p.name)
def test_committed_skill_has_keyframes_for_the_arms_its_task_uses(path):
    skill = load_skill(path)
    task = skill.task
    assert path.name == f"{task}.skill.json"
    missing = {side for side in _task_sides(task) if not getattr(skill.arms, side)}
    expected = {side for (t, side) in KNOWN_MISSING_ARMS if t == task}
    assert missing == expected, f"{task}: arms without keyframes {sorted(missing)}, known {sorted(expected)}"
    for side in _task_sides(task) - missing:
        assert len(getattr(skill.arms, side)) >= 2


FLOAT_TOLERANCE = 1e-5
"""How far a number of a regenerated skill may lie from the committed one: regenerated on another CPU, Pour
Water's skill kept every integer, string and keyframe and moved its floats by up to 1e-6 (hand angles at their
sixth decimal; poses by ~1e-11): numpy, torch and MediaPipe's kernels round differently across CPUs. On one
machine compile is byte-for-byte deterministic (``tests/compile/test_pipeline.py``)."""


def _differences(a, b, path: str = "") -> list[str]:
    """Where two parsed skills differ: structure, integers, strings; floats by more than ``FLOAT_TOLERANCE``."""
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            return [f"{path}: keys {sorted(set(a) ^ set(b))}"]
        return [d for k in a for d in _differences(a[k], b[k], f"{path}/{k}")]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} items, committed {len(b)}"]
        return [d for i, (u, v) in enumerate(zip(a, b, strict=True)) for d in _differences(u, v, f"{path}[{i}]")]
    if isinstance(a, float) and isinstance(b, float):
        return [] if abs(a - b) <= FLOAT_TOLERANCE else [f"{path}: {a} against {b}"]
    return [] if a == b and type(a) is type(b) else [f"{path}: {a!r} against {b!r}"]


def test_skills_differing_beyond_the_tolerance_are_told_apart():
    skill = {"arms": {"left": [{"t_s": 1.0, "motor_commands": [1, 2], "step": "pick"}]}}
    assert _differences(skill, json.loads(json.dumps(skill))) == []
    near = {"arms": {"left": [{"t_s": 1.0 + FLOAT_TOLERANCE / 2, "motor_commands": [1, 2], "step": "pick"}]}}
    assert _differences(near, skill) == []
    for changed in ({"t_s": 1.0 + 2 * FLOAT_TOLERANCE, "motor_commands": [1, 2], "step": "pick"},
                    {"t_s": 1.0, "motor_commands": [1, 3], "step": "pick"},
                    {"t_s": 1.0, "motor_commands": [1, 2], "step": "place"},
                    {"t_s": 1.0, "motor_commands": [1, 2]}):
        assert _differences({"arms": {"left": [changed]}}, skill)
    assert _differences({"arms": {"left": []}}, skill) == ["/arms/left: 0 items, committed 1"]


@pytest.mark.slow
def test_regenerating_a_skill_gives_the_committed_skill(tmp_path):
    """Byte for byte on the CPU it was made on; elsewhere the same within ``FLOAT_TOLERANCE``."""
    assert _script().main(["--out", str(tmp_path), "--report-root", str(tmp_path / "reports"), REGENERATED]) == 0
    name = f"{REGENERATED}.skill.json"
    regenerated, committed = (p.read_bytes() for p in (tmp_path / name, ROOT / "skills" / name))
    if regenerated != committed:
        differences = _differences(json.loads(regenerated), json.loads(committed))
        assert not differences, f"{len(differences)} differences, first: {differences[:3]}"
