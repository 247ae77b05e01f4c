"""``nao-pointing sensitivity``: a quick run writes its page; bad input is one line, exit 2."""

import json

import pytest

from eval.cli import main
from eval.experiments.presets import PAPER_FIT_FILE, fitted_preset


@pytest.mark.parametrize("argv, match", [
    (["--seeds", "5-2"], "--seeds"),
    (["--seeds", "a"], "--seeds"),
    (["--only", "speed,nope"], "unknown setting(s) 'nope'"),
    (["--jobs", "0"], "--jobs"),
    (["--preset", "nope"], "argument --preset: invalid choice"),
])
def test_bad_input_is_one_line_and_exit_2(argv, match, capsys, tmp_path):
    with pytest.raises(SystemExit) as exit_:  # refused by the parser, before any computing
        main(["sensitivity", "--out", str(tmp_path), "--quick", "--quiet", *argv])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert match in err and err.startswith("nao-pointing: error:") and err.count("\n") == 1


def test_quick_run_writes_the_page(tmp_path, capsys):
    assert main(["sensitivity", "--out", str(tmp_path), "--quick", "--quiet",
                 "--only", "noise", "--seeds", "0-1", "--jobs", "1"]) == 0
    assert "README.md" in capsys.readouterr().out
    text = (tmp_path / "README.md").read_text(encoding="utf-8")
    assert "| noise |" in text and "seeds 0, 1" in text
    data = json.loads((tmp_path / "sensitivity.json").read_text())
    assert [a["name"] for a in data["axes"]] == ["noise"] and data["seeds"] == [0, 1]


def test_quick_fit_writes_into_out_not_the_preset_file(tmp_path, capsys):
    before = PAPER_FIT_FILE.read_bytes()
    assert main(["sensitivity", "--fit", "--quick", "--quiet", "--jobs", "1",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "paper-fit:" in out and str(tmp_path / "paper_fit.json") in out
    assert PAPER_FIT_FILE.read_bytes() == before
    page = (tmp_path / "paper_fit.md").read_text(encoding="utf-8")
    assert page.count("| 5x5 ") == 3 and page.count("| 15x15 ") == 3
    preset = fitted_preset(tmp_path / "paper_fit.json")
    assert preset.provenance["protocol"]["train_minutes"] == 3.0


def test_output_folder_refused_first_and_written_all_or_nothing(tmp_path, capsys, monkeypatch):
    """A foreign folder: exit 2 before computing; an interrupt while writing: the old run stays."""
    import eval.experiments.sensitivity as sens
    from eval.io import MANIFEST

    argv = ["sensitivity", "--quick", "--quiet", "--only", "noise", "--seeds", "0-1",
            "--jobs", "1"]
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep me\n")
    real_run, real_write, found = sens.run_sensitivity, sens.write_outputs, []

    def run_once(*args, **kwargs):
        if not found:
            found.append(real_run(*args, **kwargs))
        return found[0]

    monkeypatch.setattr(sens, "run_sensitivity", run_once)
    for out in (tmp_path / "mine", tmp_path / "mine" / "notes.txt"):
        assert main([*argv, "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and str(out) in err and "Traceback" not in err
    assert found == [] and (tmp_path / "mine" / "notes.txt").read_text() == "keep me\n"
    out = tmp_path / "run"
    assert main([*argv, "--out", str(out)]) == 0
    capsys.readouterr()
    manifest = json.loads((out / MANIFEST).read_text())
    assert {e["path"] for e in manifest["files"]} == {p.name for p in out.iterdir()} - {MANIFEST}
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def interrupted(*args, **kwargs):
        real_write(*args, **kwargs)
        raise KeyboardInterrupt

    monkeypatch.setattr(sens, "write_outputs", interrupted)
    assert main([*argv, "--out", str(out)]) == 130  # Ctrl-C: one line, exit 130
    assert capsys.readouterr().err.count("\n") == 1
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine", "run"]
    monkeypatch.setattr(sens, "write_outputs", real_write)
    assert main([*argv, "--out", str(tmp_path / "mine"), "--force"]) == 0
    assert not (tmp_path / "mine" / "notes.txt").exists()
