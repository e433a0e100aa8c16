import json
from pathlib import Path

import pytest

from praxis_cli.errors import ExitCode, SchemaError
from praxis_cli.geometry import SE3
from praxis_cli.schema import (
    Pose,
    dump_skill,
    load_skill,
    parse_skill,
    save_skill,
    skill_json_schema_text,
    supported_versions,
)
from tests.schema.documents import keyframe, skill_document

ROOT = Path(__file__).resolve().parents[2]


def _bytes(doc: dict) -> bytes:
    return json.dumps(doc).encode()


def test_valid_document_parses_and_round_trips_byte_identically() -> None:
    skill = parse_skill(_bytes(skill_document()))
    assert skill.arms.right[1].t_s == 1.5
    assert dump_skill(parse_skill(dump_skill(skill))) == dump_skill(skill)


def test_committed_json_schema_equals_a_fresh_generation() -> None:
    committed = (ROOT / "schemas" / "skill.v1.schema.json").read_text()
    assert committed == skill_json_schema_text(), "run: python scripts/generate_schemas.py"


def test_schema_forbids_extra_fields_and_states_its_dialect() -> None:
    schema = json.loads(skill_json_schema_text())
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["additionalProperties"] is False
    assert schema["properties"]["schema_version"]["const"] == "praxis.skill/1"


@pytest.mark.parametrize(
    ("mutate", "expected"),
    [
        (
            lambda d: d.update(schema_version="praxis.skill/9"),
            "schema_version is 'praxis.skill/9', expected one of",
        ),
        (lambda d: d.pop("schema_version"), "schema_version is None"),
        (lambda d: d.update(colour="red"), "colour: Extra inputs are not permitted"),
        (lambda d: d["arms"]["right"][0]["motor_commands"].__setitem__(2, 1001), "motor_commands.2"),
        (lambda d: d["arms"]["right"][0]["motor_commands"].__setitem__(2, 12.5), "motor_commands.2"),
        (lambda d: d["arms"]["right"][0]["hand_angles_deg"].pop(), "hand_angles_deg"),
        (
            lambda d: d["arms"]["right"][0]["T_robot_ee"].update(quat_wxyz=[1.0, 1.0, 0.0, 0.0]),
            "quaternion norm",
        ),
        (lambda d: d["arms"]["right"][0].update(step="fly"), "step is 'fly', expected one of"),
        (lambda d: d["arms"]["right"][0].update(reference_object="mug"), "reference_object is 'mug'"),
        (lambda d: d["arms"]["right"].reverse(), "earlier than the keyframe before"),
        (lambda d: d["arms"]["right"][0].update(T_object_ee=None), "must be given together"),
        (lambda d: d["steps"][0].update(arm="LR"), "steps.0.arm"),
        (lambda d: d["provenance"].update(recording_sha256="xyz"), "recording_sha256"),
    ],
)
def test_schema_violations_name_the_field(mutate, expected: str) -> None:
    doc = skill_document()
    mutate(doc)
    with pytest.raises(SchemaError, match=expected.replace("(", r"\(").replace(")", r"\)")):
        parse_skill(_bytes(doc))


def test_nan_is_rejected() -> None:
    text = json.dumps(skill_document()).replace('"t_s": 1.5', '"t_s": NaN')
    with pytest.raises(SchemaError, match="t_s"):
        parse_skill(text.encode())


@pytest.mark.parametrize(
    ("data", "expected"),
    [
        (b"", "empty file"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "binary data"),
        (b"\xff\xfe\xfa garbage", "not UTF-8"),
        (b"[1, 2, 3]", "top level is a JSON list"),
    ],
)
def test_unreadable_bytes_give_one_line_errors(data: bytes, expected: str) -> None:
    with pytest.raises(SchemaError, match=expected) as info:
        parse_skill(data)
    assert "\n" not in str(info.value)
    assert info.value.exit_code == ExitCode.INVALID_INPUT


def test_truncated_file_is_reported_with_its_position(tmp_path: Path) -> None:
    data = _bytes(skill_document())
    path = tmp_path / "cut.json"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(SchemaError, match="invalid JSON at line 1 column"):
        load_skill(path)


def test_missing_file_is_a_schema_error(tmp_path: Path) -> None:
    with pytest.raises(SchemaError, match="cannot read"):
        load_skill(tmp_path / "nope.json")


def test_save_is_atomic_and_leaves_no_temporary_files(tmp_path: Path) -> None:
    skill = parse_skill(_bytes(skill_document()))
    target = tmp_path / "skill.json"
    save_skill(skill, target)
    assert load_skill(target) == skill
    assert [p.name for p in tmp_path.iterdir()] == ["skill.json"]


def test_pose_converts_to_se3_and_back() -> None:
    pose = Pose(position_m=[0.1, 0.2, 0.3], quat_wxyz=[0.0, 0.0, 0.0, 1.0])
    back = Pose.from_se3(pose.to_se3())
    assert back.position_m == pytest.approx([0.1, 0.2, 0.3])
    assert SE3.from_quat_wxyz_xyz(back.quat_wxyz, back.position_m).distance_to(pose.to_se3())[1] < 1e-12


def test_only_v1_is_supported_for_now() -> None:
    assert supported_versions() == ["praxis.skill/1"]


def test_keyframe_factory_defaults_are_valid() -> None:
    doc = skill_document()
    doc["arms"]["left"] = [keyframe(0.2, step="place cup")]
    assert len(parse_skill(_bytes(doc)).arms.left) == 1


def test_saved_files_get_normal_permissions_not_the_temporary_files_0600(tmp_path: Path) -> None:
    import os
    import stat

    target = tmp_path / "skill.json"
    save_skill(parse_skill(_bytes(skill_document())), target)
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~umask
