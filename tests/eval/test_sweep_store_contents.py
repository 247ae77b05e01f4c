"""A store's contents: junk reported, damaged cells run again, temporaries cleaned, reports."""

from __future__ import annotations

import fcntl
import json
import warnings

import pytest

import eval.sweep.report as sweep_report
from eval.cli import main
from eval.errors import EvalFileError
from eval.io import MANIFEST
from eval.sweep import ResultsStore, SweepGrid, run_sweep, write_report
from eval.sweep.contents import LOCK_NAME, StoreWarning, cleaned, scan

TINY = {"maps": "3x3", "minutes": "0.5", "seeds": "0,1", "iterations": 300, "test_minutes": 0.5}
ARGV = ["sweep", "--map", "3x3", "--minutes", "0.5", "--seeds", "0,1", "--iterations", "300",
        "--test-minutes", "0.5", "--quiet"]


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    """A finished store of the two TINY cells (copied by the tests that change it)."""
    store = ResultsStore(tmp_path_factory.mktemp("done") / "store")
    run_sweep(SweepGrid(**TINY), store, progress=False)
    return store


def _copy(store: ResultsStore, where) -> ResultsStore:
    import shutil

    shutil.copytree(store.path, where)
    return ResultsStore(where)


def test_scan_sorts_every_kind_of_entry(done, tmp_path):
    store = _copy(done, tmp_path / "s")
    key = sorted(store.keys())[0]
    store.file_for(key).write_bytes(store.file_for(key).read_bytes()[:100])  # truncated
    other = sorted(store.keys())[1]
    store.file_for("f" * 64).write_bytes(store.file_for(other).read_bytes())  # wrong name
    (store.path / "notes.txt").write_text("mine")
    (store.path / "figures").mkdir()
    tmp = store.path / f".cell-{'1' * 64}.parquet.abcdef012345.tmp"
    tmp.write_bytes(b"x")
    write_report(store.read([other]), store.path / "_report")
    (store.path / "._report.tmp-0badcafe").mkdir()  # after: a report run cleans its leftovers
    contents = scan(store.path)
    assert contents.cells == {other}
    assert {p.name: why.split(":")[0] for p, why in contents.damaged.items()} == {
        store.file_for(key).name: "not a readable Parquet file",
        store.file_for("f" * 64).name: "its cell's JSON does not hash to its name"}
    assert sorted(p.name for p in contents.junk) == ["figures", "notes.txt"]
    assert sorted(p.name for p in contents.temporaries) == ["._report.tmp-0badcafe", tmp.name]


def test_damaged_cells_are_said_and_run_again(done, tmp_path):
    store = _copy(done, tmp_path / "s")
    key = sorted(store.keys())[0]
    good = store.read([key]).drop_columns(["cell_s", "babble_s", "train_s", "eval_s",
                                           "worker", "finished_utc"])
    store.file_for(key).write_bytes(b"PAR1 not really")
    with pytest.warns(StoreWarning, match=r"1 damaged cell file\(s\).*not a readable Parquet"):
        result = run_sweep(SweepGrid(**TINY), store, progress=False)
    assert (result.n_skipped, result.n_run) == (1, 1)
    again = store.read([key]).drop_columns(["cell_s", "babble_s", "train_s", "eval_s",
                                            "worker", "finished_utc"])
    assert again.equals(good) and not scan(store.path).damaged


def test_temporaries_are_left_while_another_sweep_holds_the_lock(done, tmp_path):
    store = _copy(done, tmp_path / "s")
    tmp = store.path / f".cell-{'2' * 64}.parquet.abcdef012345.tmp"
    tmp.write_bytes(b"x")
    fd = open(store.path / LOCK_NAME, "a")  # noqa: SIM115 (held across the block)
    try:
        fcntl.flock(fd, fcntl.LOCK_SH)  # another sweep running on the store
        with cleaned(store.path) as removed:
            assert removed == 0 and tmp.exists()
    finally:
        fd.close()
    with cleaned(store.path) as removed:
        assert removed == 1 and not tmp.exists()


def test_junk_is_refused_then_passed_with_force_and_said(done, tmp_path, capsys):
    store = _copy(done, tmp_path / "s")
    (store.path / "notes.txt").write_text("mine")
    before = sorted(p.name for p in store.path.iterdir())
    assert main([*ARGV, "--store", str(store.path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "notes.txt (not a cell file" in err and "--force" in err
    assert sorted(p.name for p in store.path.iterdir()) == before
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the CLI shows it as one line, not a Python warning
        assert main([*ARGV, "--store", str(store.path), "--force"]) == 0
    captured = capsys.readouterr()
    assert captured.out.startswith("2 cells: 0 run, 2 already in")
    assert captured.err.strip().splitlines() == [
        f"nao-pointing: warning: the store {str(store.path)!r} holds 1 entries that are not "
        "its own, left as they are: notes.txt (not a cell file cell-<64 hex digits>.parquet)"]
    assert (store.path / "notes.txt").read_text() == "mine"


def test_report_only_writes_a_whole_report_with_its_manifest(done, tmp_path, capsys):
    report = tmp_path / "rep"
    assert main(["sweep", "--store", str(done.path), "--report-only", "--quiet",
                 "--report-dir", str(report)]) == 0
    assert "wrote" in capsys.readouterr().out
    manifest = json.loads((report / MANIFEST).read_text())
    assert sorted(f["path"] for f in manifest["files"]) == [
        "learning_curves.csv", "learning_curves.md", "learning_curves.png"]
    assert "--report-only" in manifest["command"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]  # no temporary left


def test_a_report_that_fails_half_way_leaves_the_old_one(done, tmp_path, monkeypatch):
    report = tmp_path / "rep"
    write_report(done.read(), report)
    old = {p.name: p.read_bytes() for p in report.iterdir()}

    def broken(points, path):
        raise EvalFileError("disk full")

    monkeypatch.setattr(sweep_report, "plot_curves", broken)
    with pytest.raises(EvalFileError, match="disk full"):
        write_report(done.read(), report)
    assert {p.name: p.read_bytes() for p in report.iterdir()} == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_dry_run_and_a_failed_report_only_create_nothing(tmp_path, capsys):
    store = tmp_path / "new"
    assert main([*ARGV, "--store", str(store), "--dry-run"]) == 0
    assert capsys.readouterr().out.startswith("2 cells, 0 in")
    assert main(["sweep", "--store", str(store), "--report-only"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
