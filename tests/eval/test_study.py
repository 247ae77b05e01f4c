"""The study command writes its files on a tiny configuration; findings follow the numbers."""

from __future__ import annotations

import json

import pytest

from eval.errors import EvalInputError
from eval.experiments.study import StudyConfig, run_study
from eval.report.study_page import findings
from som import MapSize


def test_study_writes_its_files(tmp_path):
    cfg = StudyConfig(train_minutes=1.0, test_minutes=0.3, maps="6x6", n_iterations=600,
                      sample_counts=(200, 600), n_test=200, n_ik=3, bodies="romeo")
    results = run_study(cfg, tmp_path, progress=False)
    for name in ("README.md", "tables.md", "results.json", "readouts_6x6.png",
                 "goal_vs_random_6x6.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    stored = json.loads((tmp_path / "results.json").read_text())
    assert list(stored["maps"]) == ["6x6"]
    assert stored["maps"]["6x6"]["goal"]["n_samples"] == [200, 600]
    readme = (tmp_path / "README.md").read_text()
    winner = results["maps"]["6x6"]["readouts"]["reach_mm"]["winner"]["mean"]
    assert f"{winner:.1f} mm with the paper's winner readout" in readme
    assert "One 6x6 pair" in readme and "15x15" not in readme
    assert stored["config"]["robot"] == "nao" and stored["config"]["bodies"] == ["romeo"]
    romeo = stored["maps"]["6x6"]["bodies"]["romeo"]
    assert romeo["baseline"] == "numerical IK" and romeo["reach_mm"]["numerical IK"]["n"] == 3
    assert "On romeo's arm" in readme and "the Nao's" in readme
    # a finding states whether it holds, from the numbers
    flipped = json.loads(json.dumps(results))
    reach = flipped["maps"]["6x6"]["readouts"]["reach_mm"]
    reach["local_linear"]["mean"] = 99.0
    assert "goal is not met" in findings(flipped)[0]
    reach["local_linear"]["mean"] = 1.0
    assert "goal is met" in findings(flipped)[0]


def test_study_on_another_body(tmp_path):
    """``robot`` moves the first three comparisons to that body; the Nao can be an other body."""
    cfg = StudyConfig(robot="talos", bodies="nao", train_minutes=0.5, test_minutes=0.2,
                      maps="5x5", n_iterations=400, sample_counts=(100, 300), n_test=100,
                      n_ik=3)
    results = run_study(cfg, tmp_path, progress=False)
    readme = (tmp_path / "README.md").read_text()
    assert "`nao-pointing study --robot talos`" in readme
    nao = results["maps"]["5x5"]["bodies"]["nao"]
    assert nao["baseline"] == "analytic IK" and "analytic IK" in nao["reach_mm"]
    assert "On the Nao's arm" in readme and "talos's" in readme
    assert "Romeo" not in readme and "romeo" not in readme


@pytest.fixture
def seen_config(monkeypatch):
    """Runs the command line up to the study, and keeps the config it was given."""
    from eval.experiments import study

    seen = {}

    def fake(cfg, out, progress, **kwargs):
        seen["cfg"] = cfg
        raise EvalInputError("stop here")

    monkeypatch.setattr(study, "run_study", fake)
    return seen


def test_command_line_map_list(tmp_path, capsys, seen_config):
    from eval.cli import main

    assert main(["study", "--out", str(tmp_path), "--map", "6,8x8", "--quiet"]) == 2
    assert seen_config["cfg"].maps == (MapSize(6, 6), MapSize(8, 8))
    err = capsys.readouterr().err
    assert "stop here" in err and "deprecated" not in err


def test_old_size_flag_is_an_alias(tmp_path, capsys, seen_config):
    from eval.cli import main

    assert main(["study", "--out", str(tmp_path), "--size", "7", "--quiet"]) == 2
    assert seen_config["cfg"].maps == (MapSize(7, 7),)
    err = capsys.readouterr().err
    assert "--size is deprecated" in err and "use --map" in err and "stop here" in err


def test_command_line_robot_and_bodies(tmp_path, capsys, seen_config):
    from eval.cli import main

    assert main(["study", "--out", str(tmp_path), "--robot", "romeo", "--bodies",
                 "nao,tiago", "--quiet"]) == 2
    assert seen_config["cfg"].robot == "romeo"
    assert seen_config["cfg"].bodies == ("nao", "tiago")
    assert main(["study", "--out", str(tmp_path), "--robot", "pr2", "--quiet"]) == 2
    assert seen_config["cfg"].bodies == ("nao", "romeo", "talos", "tiago")


def test_config_checks():
    with pytest.raises(EvalInputError, match="sample_counts"):
        StudyConfig(sample_counts=(100, 50))
    with pytest.raises(EvalInputError, match="at least 5x5"):
        StudyConfig(maps="3x3")
    with pytest.raises(EvalInputError, match="map size"):
        StudyConfig(maps="axb")
    assert StudyConfig().maps == (MapSize(15, 15),)
    with pytest.raises(EvalInputError, match="robot: unknown body 'asimo'"):
        StudyConfig(robot="asimo")
    with pytest.raises(EvalInputError, match="bodies: unknown body 'asimo'"):
        StudyConfig(bodies="romeo,asimo")
    assert StudyConfig().robot == "nao"
    assert StudyConfig().to_dict()["bodies"] == ["pr2", "romeo", "talos", "tiago"]
    assert StudyConfig(bodies="").bodies == () == StudyConfig(bodies=()).bodies


def test_study_output_is_checked_first_and_written_all_or_nothing(tmp_path, monkeypatch):
    """A foreign folder is refused before any babbling; an interrupt leaves the old run."""
    import importlib

    from eval.errors import EvalFileError
    from eval.io import MANIFEST

    study = importlib.import_module("eval.experiments.study")
    cfg = StudyConfig(train_minutes=0.5, test_minutes=0.2, maps="5x5", n_iterations=400,
                      sample_counts=(100, 300), n_test=100, n_ik=3, bodies="")
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep me\n")
    babble = study.babble

    def no_babbling(*args, **kwargs):
        raise AssertionError("computed before the output folder was checked")

    monkeypatch.setattr(study, "babble", no_babbling)
    with pytest.raises(EvalFileError, match="--force"):
        run_study(cfg, tmp_path / "mine", progress=False)
    with pytest.raises(EvalFileError, match="existing file"):
        run_study(cfg, tmp_path / "mine" / "notes.txt", progress=False)
    monkeypatch.setattr(study, "babble", babble)
    out = tmp_path / "run"
    run_study(cfg, out, progress=False)
    manifest = json.loads((out / MANIFEST).read_text())
    assert {e["path"] for e in manifest["files"]} == {p.name for p in out.iterdir()} - {MANIFEST}
    assert manifest["command"].startswith("nao-pointing study --out ")
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(study, "tables_markdown", interrupted)  # after figures and results.json
    with pytest.raises(KeyboardInterrupt):
        run_study(cfg, out, progress=False)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine", "run"]
    assert (tmp_path / "mine" / "notes.txt").read_text() == "keep me\n"
