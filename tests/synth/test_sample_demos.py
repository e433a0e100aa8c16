import importlib.util
import re
from pathlib import Path

import pytest

from praxis_cli.tasks import TASK_NAMES

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "sample_demos"
LIMIT_BYTES = 8_000_000


def _script():
    spec = importlib.util.spec_from_file_location("make_sample_demos", ROOT / "scripts" / "make_sample_demos.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_readme_lists_one_sample_per_task_and_the_regeneration_command():
    readme = (SAMPLES / "README.md").read_text()
    assert set(re.findall(r"(\w+)\.mcap", readme)) >= set(TASK_NAMES)
    assert "scripts/make_sample_demos.py" in readme
    assert set(_script().SAMPLES) == set(TASK_NAMES)


@pytest.mark.parametrize("task", TASK_NAMES)
def test_each_sample_exists_and_fits_the_size_limit(task):
    path = SAMPLES / f"{task}.mcap"
    assert path.is_file() and 0 < path.stat().st_size <= LIMIT_BYTES


@pytest.mark.slow
def test_regenerating_a_sample_gives_the_same_bytes(tmp_path):
    assert _script().main(["--out", str(tmp_path), "manipulate_pipette"]) == 0
    assert (tmp_path / "manipulate_pipette.mcap").read_bytes() == (SAMPLES / "manipulate_pipette.mcap").read_bytes()
