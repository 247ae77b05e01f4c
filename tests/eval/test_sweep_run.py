"""Running sweeps: the store, resuming after Ctrl-C and kill -9, engines agree, reports."""

import json
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pyarrow.dataset as ds
import pyarrow.parquet as pq
import pytest
from scipy import stats

from eval.cli import main
from eval.errors import EvalError, EvalInputError
from eval.sweep import (
    SCHEMA,
    DaskEngine,
    JoblibEngine,
    ResultsStore,
    SweepGrid,
    learning_curves,
    run_cell,
    run_sweep,
    write_report,
)
from eval.sweep.contents import StoreWarning
from eval.sweep.report import mean_ci95
from eval.sweep.store import RUN_COLUMNS

#: Tiny cells (a few ms each): half a minute of babbling, small maps, few iterations.
SMALL = {"maps": "3x3,4x4", "minutes": "0.5,1", "seeds": "0,1", "iterations": 300,
         "test_minutes": 0.5}


def _numbers(store: ResultsStore):
    """The store's table without the columns that depend on where and when cells ran."""
    return store.read().drop_columns(list(RUN_COLUMNS))


class _Stop(Exception):
    pass


def _stop_after(k: int, exc: type[BaseException]):
    seen = []

    def on_cell(row: dict) -> None:
        seen.append(row["key"])
        if len(seen) == k:
            raise exc

    return on_cell, seen


def test_cell_row_matches_the_schema_and_is_reproducible():
    cell = SweepGrid(**SMALL).cells()[0]
    a, b = run_cell(cell), run_cell(cell)
    assert set(a) == set(SCHEMA.names)
    assert a["key"] == cell.key and json.loads(a["config_json"])["seed"] == cell.seed
    assert 0 < a["n_train"] and a["n_test"] == a["reach_mm_n"] == a["quantization_mm_n"]
    assert a["reach_mm_mean"] > 0 and a["cell_s"] >= a["train_s"]
    assert {k: a[k] for k in a if k not in RUN_COLUMNS} == {
        k: b[k] for k in b if k not in RUN_COLUMNS}


def test_fraction_trains_on_fewer_samples():
    cells = SweepGrid(maps="3x3", minutes=1, fractions="0.25,1", iterations=300,
                      test_minutes=0.5).cells()
    small, full = (run_cell(c) for c in cells)
    assert small["n_train"] == pytest.approx(0.25 * full["n_train"], abs=1)
    assert small["n_test"] == full["n_test"]  # the same test session


@pytest.mark.parametrize("jobs", [1, 2])
def test_interrupted_sweep_resumes_without_loss_or_repeat(tmp_path, jobs):
    grid = SweepGrid(**SMALL)
    store = ResultsStore(tmp_path / "store")
    stray = store.path / f".cell-{grid.cells()[-1].key}.parquet.abc123.tmp"
    stray.write_bytes(b"half a file")  # a write killed half-way
    on_cell, seen = _stop_after(3, KeyboardInterrupt)
    with pytest.raises(KeyboardInterrupt), pytest.warns(StoreWarning, match="removed 1 stale"):
        run_sweep(grid, store, engine=JoblibEngine(jobs), progress=False, on_cell=on_cell)
    assert not stray.exists()
    assert store.keys() == set(seen) and len(seen) == 3
    before = {k: store.file_for(k).stat().st_mtime_ns for k in seen}
    rerun, ran = _stop_after(-1, _Stop)
    result = run_sweep(grid, store, engine=JoblibEngine(jobs), progress=False, on_cell=rerun)
    assert (result.n_skipped, result.n_run) == (3, len(grid) - 3) and result.complete
    assert not set(ran) & set(seen) and len(set(ran)) == len(ran)  # none repeated
    assert store.keys() == set(result.keys)
    assert {k: store.file_for(k).stat().st_mtime_ns for k in seen} == before
    again = run_sweep(grid, store, progress=False)
    assert (again.n_skipped, again.n_run) == (len(grid), 0)
    assert ds.dataset(store.path, format="parquet").to_table().num_rows == len(grid)


def test_a_failing_cell_names_itself_and_keeps_the_finished_ones(tmp_path, monkeypatch):
    import eval.sweep.cell as sweep_cell

    grid = SweepGrid(**SMALL)
    bad = grid.cells()[2]

    def flaky(robot, minutes, seed, strategy, noise_px):
        if minutes == bad.minutes and seed == sweep_cell.cell_seeds(bad.seed)[0]:
            raise RuntimeError("disk on fire")
        return sweep_cell._babble(robot, minutes, seed, strategy, noise_px)

    monkeypatch.setattr(sweep_cell, "_train_session", flaky)
    store = ResultsStore(tmp_path / "s")
    with pytest.raises(EvalError, match=r"robot=nao map=3x3 minutes=1 .*RuntimeError: disk on"):
        run_sweep(grid, store, progress=False)
    assert len(store) == 2


def test_killed_sweep_process_loses_and_repeats_nothing(tmp_path):
    store_dir = tmp_path / "store"
    argv = [sys.executable, "-m", "eval.cli", "sweep", "--map", "3x3", "--minutes", "0.5",
            "--seeds", "0-79", "--iterations", "300", "--test-minutes", "0.5",
            "--store", str(store_dir), "--quiet"]
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    store = ResultsStore(store_dir)
    deadline = time.monotonic() + 60
    while len(store) < 5 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done = store.keys()
    assert 5 <= len(done) < 80, "the sweep should have been killed half-way"
    for key in done:  # every file present is complete
        assert pq.read_table(store.file_for(key)).num_rows == 1
    grid = SweepGrid(maps="3x3", minutes=0.5, seeds="0-79", iterations=300, test_minutes=0.5)
    result = run_sweep(grid, store, progress=False)
    assert (result.n_skipped, result.n_run) == (len(done), 80 - len(done))
    assert store.keys() == set(result.keys)


def test_engines_agree_joblib_and_dask_local_cluster(tmp_path):
    grid = SweepGrid(**SMALL)
    stores = {name: ResultsStore(tmp_path / name) for name in ("serial", "joblib", "dask")}
    run_sweep(grid, stores["serial"], progress=False)
    run_sweep(grid, stores["joblib"], engine=JoblibEngine(2), progress=False)
    engine = DaskEngine(n_workers=2)
    run_sweep(grid, stores["dask"], engine=engine, progress=False)
    assert engine.client is None  # closed on exit
    ref = _numbers(stores["serial"])
    assert ref.num_rows == len(grid)
    assert _numbers(stores["joblib"]).equals(ref)
    assert _numbers(stores["dask"]).equals(ref)
    workers = set(stores["dask"].read().column("worker").to_pylist())
    # which worker ran which cell is the scheduler's choice (a worker still compiling
    # numba kernels may get none): the numbers above are what must not depend on it
    assert 1 <= len(workers) <= 2


def test_unreachable_scheduler_says_how_to_start_one():
    with pytest.raises(EvalInputError, match="dask scheduler"), DaskEngine(
            "tcp://127.0.0.1:1", timeout_s=0.5):
        pass


def test_mean_ci95_is_students_t():
    v = np.array([10.0, 12.0, 11.0, 15.0])
    mean, sd, ci = mean_ci95(v)
    lo, hi = stats.t.interval(0.95, len(v) - 1, loc=v.mean(), scale=stats.sem(v))
    assert mean == pytest.approx(v.mean()) and sd == pytest.approx(v.std(ddof=1))
    assert (mean - ci, mean + ci) == pytest.approx((lo, hi))
    assert math.isnan(mean_ci95(np.array([3.0]))[2])


def test_report_files_and_curves(tmp_path):
    grid = SweepGrid(**SMALL)
    store = ResultsStore(tmp_path / "s")
    run_sweep(grid, store, progress=False)
    points = learning_curves(store.read())
    assert len(points) == 4 and all(p.n_seeds == 2 for p in points)
    assert [(p.config["map"], p.train_minutes) for p in points] == [
        ("3x3", 0.5), ("3x3", 1.0), ("4x4", 0.5), ("4x4", 1.0)]
    files = write_report(store.read(), store.path / "_report")
    assert files["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = files["csv"].read_text().splitlines()
    assert len(lines) == 5 and "reach_mm_ci95" in lines[0]
    assert "± " in files["md"].read_text()
    # The report folder does not disturb folder readers.
    assert pq.read_table(store.path).num_rows == len(grid)


def test_cli_sweep_plot_then_skip(tmp_path, capsys):
    store = tmp_path / "results"
    argv = ["sweep", "--map", "3x3", "--minutes", "0.5", "--seeds", "0,1", "--iterations",
            "300", "--test-minutes", "0.5", "--noise", "0.3,1", "--store", str(store), "--quiet"]
    assert main([*argv, "--plot"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("4 cells: 4 run, 0 already in")
    assert "| noise_px | map |" in out and (store / "_report" / "learning_curves.png").is_file()
    assert main(argv) == 0
    assert capsys.readouterr().out.startswith("4 cells: 0 run, 4 already in")
    assert main(["sweep", "--store", str(store), "--report-only", "--quiet",
                 "--report-dir", str(tmp_path / "rep")]) == 0
    assert (tmp_path / "rep" / "learning_curves.md").is_file()
    assert ds.dataset(store, format="parquet").to_table().num_rows == 4


def test_quick_benchmark_row():
    from eval.bench import run_all

    (row,) = run_all(["sweep"], quick=True)
    assert row.ours_per_s > 0 and row.baseline_per_s > 0
    assert row.extra["n_cells"] == 8 and row.extra["same_results"] is True
