import json

from praxis_cli.cli.app import main


def test_synth_writes_a_file_and_a_json_summary(tmp_path, capsys):
    out = tmp_path / "demo.mcap"
    code = main(["synth", "manipulate_pipette", "--out", str(out), "--width", "64", "--height", "48",
                 "--fps", "2", "--duration", "1", "--json"])
    assert code == 0 and out.is_file()
    summary = json.loads(capsys.readouterr().out)
    assert summary["frames"] == 3 and summary["task"] == "manipulate_pipette"


def test_bad_options_exit_3_with_one_line(tmp_path, capsys):
    for argv in (["synth", "juggle", "--out", str(tmp_path / "x.mcap")],
                 ["synth", "hand_over", "--out", str(tmp_path / "x.mcap"), "--width", "4000"],
                 ["synth", "hand_over", "--out", str(tmp_path / "x.mcap"), "--lighting", "disco"]):
        assert main(argv) == 3
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ")
