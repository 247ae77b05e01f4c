"""The study command writes its files on a tiny configuration; findings follow the numbers."""

from __future__ import annotations

import json

import pytest

from eval.errors import EvalInputError
from eval.experiments.study import StudyConfig, findings, run_study


def test_study_writes_its_files(tmp_path):
    cfg = StudyConfig(train_minutes=1.0, test_minutes=0.3, size=6, n_iterations=600,
                      sample_counts=(200, 600), n_test=200, n_ik=3)
    results = run_study(cfg, tmp_path, progress=False)
    for name in ("README.md", "tables.md", "results.json", "readouts.png", "goal_vs_random.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    stored = json.loads((tmp_path / "results.json").read_text())
    assert stored["goal"]["n_samples"] == [200, 600]
    readme = (tmp_path / "README.md").read_text()
    winner = results["readouts"]["winner"]["mean"]
    assert f"{winner:.1f} mm with the paper's winner readout" in readme
    # a finding states whether it holds, from the numbers
    flipped = json.loads(json.dumps(results))
    flipped["readouts"]["local_linear"]["mean"] = 99.0
    assert "goal is not met" in findings(flipped)[0]
    flipped["readouts"]["local_linear"]["mean"] = 1.0
    assert "goal is met" in findings(flipped)[0]


def test_command_line(tmp_path, capsys, monkeypatch):
    from eval.cli import main
    from eval.experiments import study

    seen = {}

    def fake(cfg, out, progress):
        seen["cfg"] = cfg
        raise EvalInputError("stop here")

    monkeypatch.setattr(study, "run_study", fake)
    assert main(["study", "--out", str(tmp_path), "--size", "7", "--quiet"]) == 2
    assert seen["cfg"].size == 7
    assert "stop here" in capsys.readouterr().err


def test_config_checks():
    with pytest.raises(EvalInputError, match="sample_counts"):
        StudyConfig(sample_counts=(100, 50))
    with pytest.raises(EvalInputError, match="size"):
        StudyConfig(size=3)
