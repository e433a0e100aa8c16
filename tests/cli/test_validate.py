import json
from pathlib import Path

import pytest

from praxis_cli.cli.app import main
from praxis_cli.geometry import SE3
from praxis_cli.schema import Pose, dump_skill
from tests.skill_builder import build_skill


@pytest.fixture(scope="module")
def skill_bytes() -> bytes:
    return dump_skill(build_skill(n_per_arm=5, seed=11))


@pytest.fixture
def skill_path(tmp_path: Path, skill_bytes: bytes) -> Path:
    path = tmp_path / "skill.json"
    path.write_bytes(skill_bytes)
    return path


def _edit(path: Path, edit) -> Path:
    doc = json.loads(path.read_text())
    edit(doc)
    path.write_text(json.dumps(doc))
    return path


def test_valid_skill_exits_zero_and_prints_the_table(skill_path: Path, capsys) -> None:
    assert main(["validate", str(skill_path)]) == 0
    err = capsys.readouterr().err
    assert "VALID" in err and "minimum clearance" in err and "NOT VALID" not in err
    # units in brackets are text, not rich markup; a log's table keeps one row per keyframe
    assert all(unit in err for unit in ("t [s]", "pos [mm]", "rot [deg]", "clear [mm]"))
    assert sum(line.startswith("│ left") for line in err.splitlines()) == 5


@pytest.mark.parametrize(("command", "text"), [("synth", "Wrist to middle fingertip [m]."),
                                               ("synth", "[px per 320 px of width]"),
                                               ("run", "Start this far from the table [m].")])
def test_help_keeps_the_units_in_brackets(command: str, text: str, capsys) -> None:
    assert main([command, "--help"]) == 0
    assert text in " ".join(capsys.readouterr().out.split())


def test_json_report_goes_to_stdout(skill_path: Path, capsys) -> None:
    assert main(["validate", "--json", str(skill_path)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["exit_code"] == 0
    assert doc["skills"][0]["valid"] is True
    assert len(doc["skills"][0]["keyframes"]) == 10


def test_unreachable_keyframe_exits_four_and_names_arm_keyframe_and_numbers(skill_path: Path, capsys) -> None:
    far = Pose.from_se3(SE3.from_translation([1.5, 0.2, 0.3])).model_dump()
    _edit(skill_path, lambda d: d["arms"]["left"][2].update(T_robot_ee=far, ik=None))
    assert main(["validate", str(skill_path)]) == 4
    err = capsys.readouterr().err
    assert "left arm keyframe 2" in err and "IK did not reach" in err and "mm" in err


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (
            lambda d: d["arms"]["right"][0]["motor_commands"].__setitem__(0, 1001),
            "less than or equal to 1000",
        ),
        (lambda d: d.update(schema_version="praxis.skill/0"), "schema_version is 'praxis.skill/0'"),
        (
            lambda d: d["arms"]["right"][1]["T_robot_ee"]["position_m"].__setitem__(0, float("nan")),
            "position_m",
        ),
    ],
)
def test_schema_invalid_skills_exit_three_with_one_line(
    skill_path: Path, capsys, edit, expected: str
) -> None:
    _edit(skill_path, edit)
    assert main(["validate", str(skill_path)]) == 3
    err = capsys.readouterr().err
    assert expected in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    ("content", "expected"),
    [(b"\x00\x01\x02binary\xff" * 20, "binary data"), (None, "invalid JSON")],
)
def test_unreadable_files_exit_three(
    tmp_path: Path, skill_bytes: bytes, capsys, content, expected: str
) -> None:
    path = tmp_path / "bad.json"
    path.write_bytes(content if content is not None else skill_bytes[: len(skill_bytes) // 3])
    assert main(["validate", str(path)]) == 3
    err = capsys.readouterr().err
    assert expected in err and "Traceback" not in err


def test_mixed_files_report_each_and_exit_with_the_input_error(
    tmp_path: Path, skill_path: Path, capsys
) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    assert main(["validate", "--json", str(skill_path), str(bad)]) == 3
    doc = json.loads(capsys.readouterr().out)
    assert [s["valid"] for s in doc["skills"]] == [True, False]


def test_missing_argument_is_a_usage_error(capsys) -> None:
    assert main(["validate"]) == 2


def test_inspect_summarises_steps_keyframes_and_objects(skill_path: Path, capsys) -> None:
    assert main(["inspect", "--json", str(skill_path)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["keyframes"] == {"left": 5, "right": 5}
    assert doc["objects"] == [{"name": "cup", "perception": "aruco"}]


def test_inspect_of_a_bad_file_exits_three(tmp_path: Path, capsys) -> None:
    path = tmp_path / "x.json"
    path.write_text("[]")
    assert main(["inspect", str(path)]) == 3
    assert capsys.readouterr().err.startswith("error: ")


def test_version_flag_prints_the_package_version(capsys) -> None:
    from praxis_cli import __version__

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"praxis {__version__}"
