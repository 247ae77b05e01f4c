"""Bad command-line inputs of every command: one line, exit status 2, nothing written.

Each case is a subprocess of ``python -m eval.cli`` (the worktree's code, as in
``test_cli_conventions.py``, whose cases are not repeated here). Also: the
argparse types of :mod:`eval.cli._types`, the estimators of
:mod:`eval.bounds`, and ``--flag -VALUE`` reaching the flag's own check.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.csv as pcsv
import pytest

from babbling.dataset import BabblingDataset
from babbling.frames import BodyLayout
from babbling.session import babble
from eval import bounds
from eval.cli import EXIT_USAGE, _types, attach_dash_values, build_parser
from nao_kin.bodies import get_body

ROOT = Path(__file__).resolve().parents[2]


def cli(*argv: str, cwd: Path) -> subprocess.CompletedProcess:
    """``python -m eval.cli ARGV`` in ``cwd`` with the worktree first on the path."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "eval.cli", *argv], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def stderr_lines(result: subprocess.CompletedProcess) -> list[str]:
    return [line for line in result.stderr.splitlines() if line.strip()]

# (name, argv, words the one line must hold). {d} a dataset, {nd} one without detections,
# {t} a text file, {c} a CSV file, {npy} a .npy array, {fp} text named .parquet.
CASES = [
    ("debug-alone", ["--debug"], ["COMMAND"]),
    ("global-flag-value", ["--debug=1", "bench"], ["--debug"]),
    ("babble-minutes-huge", ["babble", "--minutes", "1e6"], ["argument --minutes", "1440"]),
    ("babble-minutes-negative", ["babble", "--minutes", "-0.5"], ["argument --minutes"]),
    ("babble-minutes-nan", ["babble", "--minutes", "nan"], ["argument --minutes"]),
    ("babble-minutes-inf", ["babble", "--minutes", "-inf"], ["argument --minutes"]),
    ("babble-minutes-past-bound", ["babble", "--minutes", "1440"], ["--minutes 1440", "GiB",
                                                                   "--force"]),
    ("babble-seed-negative", ["babble", "--seed", "-1"], ["argument --seed"]),
    ("babble-seed-huge", ["babble", "--seed", "4294967296"], ["argument --seed"]),
    ("babble-seed-float", ["babble", "--seed", "1.5"], ["argument --seed"]),
    ("babble-out-folder", ["babble", "--out", "sub.parquet"], ["--out", "folder"]),
    ("babble-out-under-file", ["babble", "--out", "{t}/x.parquet"], ["--out", "not a folder"]),
    ("babble-out-foreign", ["babble", "--out", "{t}"], ["--out", "not a dataset", "--force"]),
    ("babble-out-empty", ["babble", "--out", ""], ["argument --out"]),
    ("babble-out-proc", ["babble", "--out", "/proc/x.parquet"], ["--out", "cannot write"]),
    ("train-map-negative", ["train", "--dataset", "{d}", "--out", "m.npz", "--map", "-3x5"],
     ["argument --map", "-3x5"]),
    ("train-map-huge", ["train", "--dataset", "{d}", "--out", "m.npz", "--map", "1000x1000"],
     ["argument --map", "TiB"]),
    ("train-map-past-bound", ["train", "--dataset", "{d}", "--out", "m.npz", "--map", "100x100"],
     ["--map 100x100", "1.5 GiB", "--force"]),
    ("train-seed-negative", ["train", "--dataset", "{d}", "--out", "m.npz", "--seed", "-1"],
     ["argument --seed"]),
    ("train-fraction-zero", ["train", "--dataset", "{d}", "--out", "m.npz", "--fraction", "0"],
     ["argument --fraction"]),
    ("train-fraction-nan", ["train", "--dataset", "{d}", "--out", "m.npz", "--fraction", "nan"],
     ["argument --fraction"]),
    ("train-iterations-negative", ["train", "--dataset", "{d}", "--out", "m.npz",
                                   "--iterations", "-5"], ["argument --iterations"]),
    ("train-out-foreign", ["train", "--dataset", "{d}", "--out", "{t}"],
     ["not a model", "--force"]),
    ("train-out-under-file", ["train", "--dataset", "{d}", "--out", "{t}/m.npz"],
     ["not a folder"]),
    ("train-csv-dataset", ["train", "--dataset", "{c}", "--out", "m.npz"],
     ["not a Parquet dataset", "import-log"]),
    ("train-dataset-folder", ["train", "--dataset", ".", "--out", "m.npz"],
     ["argument --dataset", "folder"]),
    ("train-no-detections", ["train", "--dataset", "{nd}", "--out", "m.npz"],
     ["--dataset", "no detected frames"]),
    ("train-robot-mismatch", ["train", "--dataset", "{d}", "--out", "m.npz", "--robot", "pr2"],
     ["--robot"]),
    ("evaluate-ik-no-detections", ["evaluate", "--dataset", "{nd}", "--ik"],
     ["no detected frames"]),
    ("evaluate-text-model", ["evaluate", "--dataset", "{d}", "--model", "{t}"],
     ["not a model written by nao-pointing train"]),
    ("evaluate-npy-model", ["evaluate", "--dataset", "{d}", "--model", "{npy}"],
     ["not a model"]),
    ("evaluate-model-and-ik", ["evaluate", "--dataset", "{d}", "--model", "{t}", "--ik"],
     ["not allowed"]),
    ("evaluate-missing-model", ["evaluate", "--dataset", "{d}", "--model", "absent.npz"],
     ["argument --model", "no file"]),
    ("study-minutes-zero", ["study", "--minutes", "0"], ["argument --minutes"]),
    ("study-map-small", ["study", "--map", "3x3"], ["--map", "5x5"]),
    ("study-bodies-unknown", ["study", "--bodies", "r2d2"], ["argument --bodies", "r2d2"]),
    ("study-iterations-one", ["study", "--iterations", "1"], ["argument --iterations"]),
    ("reproduce-test-minutes-huge", ["reproduce", "--test-minutes", "1e6", "--out", "r"],
     ["argument --test-minutes"]),
    ("reproduce-jobs-zero", ["reproduce", "--jobs", "0", "--out", "r"], ["argument --jobs"]),
    ("reproduce-seeds-huge-range", ["reproduce", "--seeds", "0-99999999", "--out", "r"],
     ["argument --seeds", "10,000"]),
    ("reproduce-one-map", ["reproduce", "--map", "5", "--out", "r"], ["--map", "two"]),
    ("reproduce-preset-unknown", ["reproduce", "--preset", "x", "--out", "r"],
     ["argument --preset"]),
    ("reproduce-train-minutes-past-bound", ["reproduce", "--train-minutes", "1440", "--seeds",
                                            "0-1", "--jobs", "2", "--out", "r"],
     ["--train-minutes 1440", "GiB"]),
    ("sensitivity-jobs-zero", ["sensitivity", "--jobs", "0", "--out", "s"], ["argument --jobs"]),
    ("sensitivity-jobs-too-many", ["sensitivity", "--jobs", "1000", "--out", "s"],
     ["worker process", "GiB"]),
    ("sensitivity-only-unknown", ["sensitivity", "--only", "nope", "--out", "s"],
     ["argument --only"]),
    ("sensitivity-fit-file-foreign", ["sensitivity", "--fit", "--fit-file", "{t}", "--out", "s"],
     ["--fit-file", "not a paper-fit file"]),
    ("bench-json-value", ["bench", "--json=yes"], ["--json"]),
    ("import-log-out-foreign", ["import-log", "{c}", "--out", "{fp}"], ["not a dataset"]),
]


@pytest.fixture(scope="module")
def inputs(tmp_path_factory) -> Path:
    """A dataset, one without detections, and files of other kinds."""
    folder = tmp_path_factory.mktemp("bad-inputs")
    data = babble(0.05, seed=0)
    data.save(folder / "d.parquet")
    body = get_body("nao")
    columns = data.columns()
    names = ["t_s", "marker_est_x_m", "marker_est_y_m", "marker_est_z_m",
             *(f"meas_{j}_rad" for j in data.arm_joints)]
    table = {n: np.asarray(columns[n])[:30] for n in names}
    table["detected"] = np.zeros(30, dtype=np.int64)
    pcsv.write_csv(pa.table(table), folder / "nd.csv")
    BabblingDataset.from_csv(folder / "nd.csv", layout=BodyLayout.of(body),
                             limits_rad=np.column_stack([body.arm_lower, body.arm_upper])
                             ).save(folder / "nd.parquet")
    (folder / "t.txt").write_text("this is neither a dataset nor a model\n")
    (folder / "c.csv").write_text("a,b\n1,2\n")
    (folder / "fp.parquet").write_text("not parquet\n")
    np.save(folder / "a.npy", np.ones(3))
    return folder


def _snapshot(folder: Path) -> dict:
    return {p.relative_to(folder): (p.stat().st_size, p.stat().st_mtime_ns)
            for p in folder.rglob("*")}


@pytest.mark.parametrize(("name", "argv", "words"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_exit_2_nothing_written(tmp_path, inputs, name, argv, words):
    paths = {"d": "d.parquet", "nd": "nd.parquet", "t": "t.txt", "c": "c.csv", "npy": "a.npy",
             "fp": "fp.parquet"}
    argv = [a.format(**{k: str(inputs / v) for k, v in paths.items()}) for a in argv]
    (tmp_path / "sub.parquet").mkdir()
    before, inputs_before = _snapshot(tmp_path), _snapshot(inputs)
    result = cli(*argv, cwd=tmp_path)
    lines = stderr_lines(result)
    assert (result.returncode, len(lines)) == (EXIT_USAGE, 1), result.stderr
    assert lines[0].startswith("nao-pointing: error:") and "Traceback" not in result.stderr
    for word in words:
        assert word in lines[0], lines[0]
    assert "allow_pickle" not in lines[0] and "damaged" not in lines[0]
    assert _snapshot(tmp_path) == before
    assert _snapshot(inputs) == inputs_before


# ----------------------------------------------------------------- --flag -VALUE
@pytest.mark.parametrize(("argv", "joined"), [
    (["train", "--map", "-3x5"], ["train", "--map=-3x5"]),
    (["babble", "--min", "-1e6", "--quiet"], ["babble", "--min=-1e6", "--quiet"]),
    (["train", "--out", "--map", "5"], ["train", "--out", "--map", "5"]),  # a flag stays one
    (["--debug", "reproduce", "--jobs", "-2"], ["--debug", "reproduce", "--jobs=-2"]),
    (["babble", "--quiet", "-x"], ["babble", "--quiet", "-x"]),  # --quiet takes no value
    (["train", "--", "--map", "-3"], ["train", "--", "--map", "-3"]),
    (["babble", "--out", "-"], ["babble", "--out=-"]),  # the same to argparse
])
def test_dash_values_are_joined_to_their_flag(argv, joined):
    assert attach_dash_values(build_parser(), argv) == joined


# ----------------------------------------------------------------- types
@pytest.mark.parametrize(("parse", "good", "bad"), [
    (_types.seed, {"0": 0, " 7 ": 7, str(2**32 - 1): 2**32 - 1}, ["-1", str(2**32), "1.5", ""]),
    (_types.minutes, {"40": 40.0, "1440": 1440.0, "0.01": 0.01},
     ["0", "-1", "1440.5", "nan", "inf", "x"]),
    (_types.fraction, {"1": 1.0, "0.01": 0.01}, ["0", "1.01", "nan", "-0.5"]),
    (_types.count(2, 10, "n"), {"2": 2, "10": 10}, ["1", "11", "2.0", "x"]),
    (_types.jobs("-1"), {"-1": -1, "1": 1, "8": 8}, ["0", "-2", "2000", "x"]),
    (_types.jobs(), {"1": 1}, ["-1", "0"]),
    (_types.seeds, {"0-2,5": (0, 1, 2, 5), "7": (7,), "3,1": (1, 3)},
     ["-1", "5-1", "1,1", "0-99999999", "x", "", str(2**32)]),
])
def test_types_accept_and_refuse(parse, good, bad):
    for text, value in good.items():
        assert parse(text) == value
    for text in bad:
        with pytest.raises(argparse.ArgumentTypeError):
            parse(text)


def test_map_size_types_say_what_a_large_pair_takes():
    assert _types.map_size("5x7").label == "5x7"
    assert [m.label for m in _types.map_sizes("5,15x15,5x5")] == ["5x5", "15x15"]
    with pytest.raises(argparse.ArgumentTypeError, match="1000x1000 map pair needs 14.6 TiB"):
        _types.map_size("1000x1000")
    for bad in ("-3x5", "0", "3y5", ""):
        with pytest.raises(argparse.ArgumentTypeError):
            _types.map_sizes(bad) if bad == "" else _types.map_size(bad)


# ----------------------------------------------------------------- estimators
def test_map_pair_bytes_is_the_formula():
    units = 100 * 100
    assert bounds.map_pair_bytes(100, 100, 3, 4) == 8 * (units * 7 + 2 * units**2)
    assert bounds.map_pair_bytes(5, 5, 3, 4, n_iterations=1000) == \
        bounds.map_pair_bytes(5, 5, 3, 4) + bounds.BYTES_PER_ITERATION * 1000
    assert bounds.format_bytes(bounds.map_pair_bytes(100, 100)) == "1.5 GiB"
    assert bounds.map_pair_bytes(15, 15) < bounds.SOFT_BOUND_BYTES  # the paper's runs pass


def test_frame_bytes_match_a_real_session():
    data = babble(0.02, seed=1)
    columns = data.frames
    measured = sum(np.asarray(getattr(columns, k)).nbytes
                   for k in columns.__dataclass_fields__) / data.n_frames
    assert bounds.frame_bytes(len(data.arm_joints), len(data.head_joints)) == measured


def test_session_and_workers_bytes_grow_as_they_should():
    one = bounds.session_bytes(1, 4, 2)
    assert one == bounds.SESSION_COPIES * 1800 * bounds.frame_bytes(4, 2)
    assert bounds.session_bytes(40, 4, 2) == 40 * one
    assert bounds.session_bytes(1e-9, 4, 2) == bounds.SESSION_COPIES * bounds.frame_bytes(4, 2)
    base = bounds.WORKER_BASE_BYTES
    assert bounds.workers_bytes(100, 3, 8) == 3 * (base + 100)  # no more workers than seeds
    assert bounds.workers_bytes(100, None, 4) == 4 * (base + 100)
    assert math.isclose(bounds.workers_bytes(0, 1, None), base)
