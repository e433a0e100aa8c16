from praxis_cli.cli.app import main
from praxis_cli.schema import save_skill
from tests.runtime.fakes import task_skill


def test_exit_codes(tmp_path, capsys):
    path = tmp_path / "ho.json"
    save_skill(task_skill("hand_over"), path)
    assert main(["run", str(tmp_path / "missing.json"), "--backend", "fake"]) == 3
    assert main(["run", str(path), "--backend", "nope"]) == 3
    assert main(["run", str(path), "--backend", "fake", "--approach", "sideways"]) == 3
    assert main(["run", str(path), "--backend", "fake", "--retry-from", "keyframe"]) == 3
    assert "expected one of step, skill" in capsys.readouterr().err
    code = main(["run", str(path), "--backend", "fake", "--start-distance", "0", "--json"])
    assert code in (0, 6)
    assert '"steps"' in capsys.readouterr().out



def test_no_heading_reaches_the_calibration_config(tmp_path, monkeypatch):
    from praxis_cli.runtime import session

    path = tmp_path / "ho.json"
    save_skill(task_skill("hand_over"), path)
    seen = []
    real = session.run_skills
    def spy(backend, task, skills, config, options):
        seen.append(config)
        return real(backend, task, skills, config, options)

    monkeypatch.setattr(session, "run_skills", spy)
    for extra in ([], ["--no-heading"]):
        main(["run", str(path), "--backend", "fake", "--start-distance", "0", *extra])
    assert [c.calibration.align_heading for c in seen] == [True, False]
