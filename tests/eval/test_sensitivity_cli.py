"""``nao-pointing sensitivity``: a quick run writes its page; bad input is one line, exit 2."""

import json

import pytest

from eval.cli import main
from eval.experiments.presets import PAPER_FIT_FILE, fitted_preset


@pytest.mark.parametrize("argv, match", [
    (["--seeds", "5-2"], "--seeds"),
    (["--seeds", "a"], "--seeds"),
    (["--only", "speed,nope"], "unknown axis"),
    (["--jobs", "0"], "--jobs"),
    (["--preset", "nope"], "unknown preset"),
])
def test_bad_input_is_one_line_and_exit_2(argv, match, capsys, tmp_path):
    assert main(["sensitivity", "--out", str(tmp_path), "--quick", "--quiet", *argv]) == 2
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
