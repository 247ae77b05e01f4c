"""Bad input to ``nao-pointing sweep``: one line, exit 2, no traceback, nothing made or changed.

Every case runs as a subprocess of ``python -m eval.cli`` (the worktree's
code) in an empty folder of its own, beside shared inputs (a file, a store
with junk, grid files) that no case may change. The cases run four at a time
in one module-scoped fixture.
"""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: A grid of one tiny cell: the cases fail before it would run.
TINY = ["--map", "3x3", "--minutes", "0.5", "--iterations", "300", "--test-minutes", "0.5"]

GRIDS = {
    "bad.toml": "maps = [5x5\n",
    "unknown.toml": 'sizes = ["5x5"]\n',
    "value.toml": "minutes = [-1]\n",
    "seeds.toml": 'seeds = "0-99999999"\n',
}

#: name -> argv after ``sweep`` ({in} is the shared inputs folder); the message's fragment.
CASES = {
    "scheduler-word": (["--scheduler", "foo", "--store", "s", "--dry-run"],
                       "--scheduler 'foo' is not a scheduler address"),
    "scheduler-tls": (["--scheduler", "tls://head:8786", "--dry-run"], "not supported"),
    "seeds-huge": (["--seeds", "0-99999999", "--dry-run"], "more than this machine's"),
    "seeds-soft": (["--seeds", "0-1999999", "--dry-run"], "pass --force"),
    "seeds-empty": (["--seeds", "5-2", "--dry-run"], "--seeds: range '5-2' is empty"),
    "report-missing": (["--report-only", "--store", "nonexist"], "does not exist"),
    "report-empty": (["--report-only", "--store", "{in}/empty"], "holds no cells"),
    "report-damaged": (["--report-only", "--store", "{in}/damaged"], "damaged cell file"),
    "report-and-axes": (["--report-only", "--seeds", "0-3", "--store", "{in}/empty"],
                        "drop --seeds"),
    "report-dir-alone": (["--report-dir", "rep", "--dry-run"], "add one of them"),
    "report-dir-file": (["--plot", "--report-dir", "{in}/afile", "--dry-run", *TINY],
                        "is an existing file"),
    "store-file": (["--store", "{in}/afile", "--dry-run"], "is a file"),
    "store-under-file": (["--store", "{in}/afile/sub", *TINY], "lies under the file"),
    "store-junk": (["--store", "{in}/junk", "--dry-run", *TINY], "README.txt (not a cell"),
    "jobs-zero": (["--jobs", "0", "--dry-run"], "argument --jobs"),
    "two-engines": (["--jobs", "2", "--dask-local", "2", "--dry-run"], "choose one engine"),
    "map-workers": (["--map", "200x200", "--jobs", "2", "--dry-run"], "in each of 2 workers"),
    "map-soft": (["--map", "120x120", "--dry-run"], "a 120x120 map pair needs"),
    "robot": (["--robot", "wall-e", "--dry-run"], "argument --robot"),
    "noise": (["--noise", "-1", "--dry-run"], "--noise: -1.0 must be"),
    "test-minutes": (["--test-minutes", "nan", "--dry-run"], "--test-minutes: nan"),
    "grid-folder": (["--grid", "{in}", "--dry-run"], "is a folder"),
    "grid-invalid": (["--grid", "{in}/bad.toml", "--dry-run"], "not valid TOML"),
    "grid-unknown-key": (["--grid", "{in}/unknown.toml", "--dry-run"], "unknown key"),
    "grid-value": (["--grid", "{in}/value.toml", "--dry-run"], "value.toml': minutes: -1"),
    "grid-seeds": (["--grid", "{in}/seeds.toml", "--dry-run"], "seeds.toml': seeds"),
}


def _snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """Every path under ``folder`` -> (size, mtime in ns)."""
    return {str(p.relative_to(folder)): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in sorted(folder.rglob("*"))}


def _inputs(folder: Path) -> None:
    (folder / "afile").write_text("not a folder\n")
    (folder / "empty").mkdir()
    (folder / "junk").mkdir()
    (folder / "junk" / "README.txt").write_text("my notes\n")
    (folder / "damaged").mkdir()
    (folder / "damaged" / f"cell-{'ab' * 32}.parquet").write_bytes(b"PAR1 half a file")
    for name, text in GRIDS.items():
        (folder / name).write_text(text)


def _run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "eval.cli", "sweep", "--quiet", *argv],
                          cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    base = tmp_path_factory.mktemp("sweep-errors")
    shared = base / "in"
    shared.mkdir()
    _inputs(shared)
    before = _snapshot(shared)
    cwds = {name: base / "cwd" / name for name in CASES}
    for cwd in cwds.values():
        cwd.mkdir(parents=True)

    def one(name: str):
        argv = [a.replace("{in}", str(shared)) for a in CASES[name][0]]
        return name, _run(argv, cwds[name])

    with ThreadPoolExecutor(4) as pool:
        out = dict(pool.map(one, CASES))
    return out, cwds, before, _snapshot(shared)


def test_there_are_enough_cases():
    assert len(CASES) >= 15


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_is_one_line_exit_2_and_leaves_nothing(results, name):
    out, cwds, before, after = results
    result = out[name]
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.returncode == 2, result.stderr
    assert len(lines) == 1 and lines[0].startswith("nao-pointing: error:"), result.stderr
    assert "Traceback" not in result.stderr and result.stdout == ""
    assert CASES[name][1] in lines[0]
    assert list(cwds[name].iterdir()) == []  # no store, report or temporary made
    assert after == before  # the shared inputs are untouched


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_a_store_that_cannot_be_written_is_refused_before_computing(tmp_path):
    store = tmp_path / "ro"
    store.mkdir()
    store.chmod(0o500)
    try:
        result = _run(["--store", str(store), *TINY], tmp_path)
    finally:
        store.chmod(0o700)
    assert result.returncode == 2 and "cannot be written" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and list(store.iterdir()) == []
