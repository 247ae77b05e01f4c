"""``kill -9`` of ``sweep --jobs 2``: its workers end with it; the resume cleans and completes."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from eval.sweep import ResultsStore, SweepGrid, run_sweep
from eval.sweep.store import RUN_COLUMNS

ROOT = Path(__file__).resolve().parents[2]
AXES = {"maps": "3x3", "minutes": "0.5", "seeds": "0-39", "iterations": 300,
        "test_minutes": 0.5}
ARGV = ["--map", "3x3", "--minutes", "0.5", "--seeds", "0-39", "--iterations", "300",
        "--test-minutes", "0.5"]


def _cli(*argv: str, **kwargs):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.Popen([sys.executable, "-m", "eval.cli", "sweep", *argv], env=env,
                            **kwargs)


def test_kill_9_ends_the_workers_and_the_resume_cleans_and_completes(tmp_path, procs):
    store_dir = tmp_path / "store"
    proc = _cli(*ARGV, "--jobs", "2", "--store", str(store_dir), "--quiet",
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    workers: set[int] = set()
    deadline = time.monotonic() + 120
    try:
        while proc.poll() is None and time.monotonic() < deadline:
            workers |= procs.children(proc.pid)
            names = os.listdir(store_dir) if store_dir.is_dir() else []
            if any(n.startswith(("cell-", ".cell-")) for n in names):
                break
            time.sleep(0.01)
        workers |= procs.children(proc.pid)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert workers, "the sweep should have started its worker processes"
    deadline = time.monotonic() + 10
    while any(map(procs.alive, workers)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not [pid for pid in workers if procs.alive(pid)], "workers outlived their parent"

    store = ResultsStore(store_dir)
    assert len(store) < 40, "the sweep should have been killed half-way"
    stray = store_dir / f".cell-{'0' * 64}.parquet.0123456789ab.tmp"
    stray.write_bytes(b"half a file")  # as a kill during a write leaves
    n_tmp = sum(n.endswith(".tmp") for n in os.listdir(store_dir))
    resume = _cli(*ARGV, "--jobs", "2", "--store", str(store_dir), "--quiet",
                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, err = resume.communicate(timeout=300)
    assert resume.returncode == 0, err
    assert f"removed {n_tmp} stale temporary file(s)" in err
    assert not [n for n in os.listdir(store_dir) if n.endswith(".tmp")]
    assert out.startswith("40 cells: ")

    reference = ResultsStore(tmp_path / "reference")
    grid = SweepGrid(**AXES)
    run_sweep(grid, reference, progress=False)
    assert store.keys() == reference.keys() == {c.key for c in grid.cells()}
    drop = list(RUN_COLUMNS)
    assert store.read().drop_columns(drop).equals(reference.read().drop_columns(drop))
