"""``nao-pointing babble``: summary on stdout, progress on stderr, errors as exit status 2."""

from babbling.dataset import BabblingDataset
from eval.cli import main


def test_babble_writes_a_dataset_and_a_summary(tmp_path, capsys):
    out = tmp_path / "train.parquet"
    assert main(["babble", "--minutes", "1", "--seed", "3", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    ds = BabblingDataset.load(out)
    assert ds.seed == 3 and ds.minutes == 1.0 and ds.strategy.name == "random_targets"
    text = captured.out
    for words in ("frames            1,800", f"detections        {ds.n_detections:,}",
                  "detection rate", "workspace (mm)", "occupied voxels", str(out)):
        assert words in text
    assert len(text.splitlines()) <= 24
    assert "babbling" in captured.err and "[" in captured.err  # the progress bar
    assert "[" not in text


def test_babble_strategy_and_quiet(capsys):
    assert main(["babble", "--minutes", "0.5", "--strategy", "uniform", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert "strategy uniform" in captured.out
    assert captured.err == ""


def test_babble_errors_exit_2(capsys, tmp_path):
    assert main(["babble", "--minutes", "-2", "--quiet"]) == 2
    assert "minutes must be" in capsys.readouterr().err
    missing = tmp_path / "no" / "x.parquet"
    assert main(["babble", "--minutes", "0.1", "--out", str(missing), "--quiet"]) == 2
    assert "does not exist" in capsys.readouterr().err
