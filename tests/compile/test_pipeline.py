from pathlib import Path

import pytest

from praxis_cli.compile import CompileOptions, compile_demo, write_outputs
from praxis_cli.errors import ExitCode, InvalidInputError
from tests.compile.gt_hands import GroundTruthEstimator


@pytest.fixture(scope="module")
def tiny_demo(tmp_path_factory) -> Path:
    from praxis_cli.synth.generator import synthesize
    from praxis_cli.synth.options import SynthOptions

    path = tmp_path_factory.mktemp("demo") / "tiny.mcap"
    synthesize("hand_over", path, SynthOptions(width=160, height=120, fps=10, max_duration_s=0.5))
    return path


class _NoHands:
    def estimate(self, recording, options):
        for _ in recording.frames():
            pass
        return {}


def _fails(demo: Path, estimator, tmp_path: Path, match: str) -> None:
    out = tmp_path / "skill.json"
    with pytest.raises(InvalidInputError, match=match) as err:
        write_outputs(compile_demo(demo, CompileOptions(task="hand_over"), estimator), out, None)
    assert err.value.exit_code == ExitCode.INVALID_INPUT
    assert "\n" not in str(err.value)
    assert not out.exists() and not list(tmp_path.glob(".skill.json*"))


def test_a_marker_never_seen_is_an_input_error(tiny_demo: Path, tmp_path: Path) -> None:
    # At 160x120 the 2.5 cm cup marker is too small to detect.
    _fails(tiny_demo, GroundTruthEstimator(tiny_demo), tmp_path, r"marker of object '\w+' never seen")


@pytest.mark.slow
def test_compile_is_deterministic_end_to_end(tmp_path: Path) -> None:
    from praxis_cli.synth.generator import synthesize
    from praxis_cli.synth.options import SynthOptions

    demo = tmp_path / "ho.mcap"
    synthesize("hand_over", demo, SynthOptions(width=320, height=240, fps=15, max_duration_s=6.0))
    outs = []
    for k in range(2):
        result = compile_demo(demo, CompileOptions(task="hand_over"), GroundTruthEstimator(demo))
        write_outputs(result, tmp_path / f"s{k}.json", tmp_path / f"r{k}")
        outs.append((tmp_path / f"s{k}.json").read_bytes())
    assert outs[0] == outs[1]
    assert result.report["arms"]["right"]["K_verified"] >= 3
    assert (tmp_path / "r0" / "compile_report.html").read_text().startswith("<!DOCTYPE html>")
    _fails(demo, _NoHands(), tmp_path / "nohands" if (tmp_path / "nohands").mkdir() is None else tmp_path,
           r"no hands found: detection rate left 0\.0%, right 0\.0% over 91 frames")
