"""The single steps on saved files: babble -> train -> evaluate, through the command line."""

import json

import pytest

from eval.cli import main


@pytest.fixture(scope="module")
def datasets(tmp_path_factory):
    d = tmp_path_factory.mktemp("data")
    assert main(["babble", "--minutes", "2", "--seed", "3", "--out", str(d / "train.parquet"),
                 "--quiet"]) == 0
    assert main(["babble", "--minutes", "1", "--seed", "4", "--out", str(d / "test.parquet"),
                 "--quiet"]) == 0
    return d


def test_train_then_evaluate(datasets, capsys):
    model = datasets / "model.npz"
    assert main(["train", "--dataset", str(datasets / "train.parquet"), "--out", str(model),
                 "--map", "5x5", "--iterations", "3000"]) == 0
    assert model.is_file()
    capsys.readouterr()
    assert main(["evaluate", "--dataset", str(datasets / "test.parquet"), "--model", str(model),
                 "--json"]) == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["reach_mm"]["n"] > 0
    assert 0 < metrics["quantization_mm"]["mean"] < metrics["reach_mm"]["mean"] * 10
    assert main(["evaluate", "--dataset", str(datasets / "test.parquet"), "--ik"]) == 0
    out = capsys.readouterr().out
    assert "n/a (no map)" in out and "reach_mm" in out


def test_bad_files_exit_2(datasets, tmp_path, capsys):
    assert main(["train", "--dataset", str(tmp_path / "missing.parquet"),
                 "--out", str(tmp_path / "m.npz")]) == 2
    assert main(["evaluate", "--dataset", str(datasets / "test.parquet"),
                 "--model", str(tmp_path / "missing.npz")]) == 2
    assert main(["train", "--dataset", str(datasets / "train.parquet"),
                 "--out", str(tmp_path / "m.npz"), "--map", "5by5"]) == 2
    err = capsys.readouterr().err
    assert err.count("nao-pointing: error:") == 3
