"""Sweep grids: parsing (command line and TOML), validation, cells and their keys."""

import hashlib
import os
import re
import subprocess
import sys

import pytest

from eval.cli import main
from eval.errors import EvalInputError
from eval.sweep.grid import SWEEP_VERSION, Cell, SweepGrid, parse_axis

PAPER_CELL = Cell(map="15x15", minutes=40.0, fraction=1.0, strategy="random_targets",
                  readout="winner", noise_px=0.3, seed=0, iterations=20000, test_minutes=10.0,
                  test_strategy="random_targets")


def test_cli_style_axes_are_canonicalized():
    g = SweepGrid(maps="5x5, 15X15", minutes="1,4,16,40", seeds="0-2,5", fractions="0.1,1")
    assert g.maps == ("5x5", "15x15")
    assert g.minutes == (1.0, 4.0, 16.0, 40.0)
    assert all(isinstance(v, float) for v in g.minutes)
    assert g.seeds == (0, 1, 2, 5)
    assert g.fractions == (0.1, 1.0)
    assert len(g) == 2 * 4 * 4 * 2 == len(g.cells())


def test_defaults_keep_the_papers_model():
    g = SweepGrid()
    assert g.iterations == (20000,) and g.readouts == ("winner",)
    assert g.strategies == ("random_targets",) and g.maps == ("5x5", "15x15")
    assert g.test_minutes == 10.0


def test_duplicates_collapse_after_canonicalization():
    assert parse_axis("minutes", [1, 1.0, "1"]) == (1.0,)
    assert parse_axis("seeds", "0-2,1") == (0, 1, 2)


@pytest.mark.parametrize(("axis", "value", "match"), [
    ("maps", "5by5", "ROWSxCOLS"),
    ("maps", "0x5", r"1\.\.200"),
    ("minutes", "0", r"\(0, 1440\]"),
    ("minutes", "ten", "not a number"),
    ("fractions", "1.5", r"\(0, 1\]"),
    ("seeds", "-1", "integer >= 0"),
    ("seeds", "5-2", "empty"),
    ("seeds", "1.5", "not an integer"),
    ("iterations", "0", ">= 1"),
    ("strategies", "babble", "not one of"),
    ("readouts", "mean", "not one of"),
    ("noise_px", "-0.1", r"\[0, 100\]"),
    ("minutes", "", "at least one"),
])
def test_invalid_values_say_what_to_fix(axis, value, match):
    with pytest.raises(EvalInputError, match=match):
        SweepGrid(**{axis: value})


def test_unknown_axis_and_test_strategy():
    with pytest.raises(EvalInputError, match="unknown sweep axis"):
        parse_axis("sizes", "5x5")
    with pytest.raises(EvalInputError, match="test_strategy"):
        SweepGrid(test_strategy="nope")


def test_toml_grid(tmp_path):
    path = tmp_path / "grid.toml"
    path.write_text('maps = ["5x5", "10x10"]\nminutes = [1, 4]\nseeds = "0-3"\n'
                    'readouts = ["winner", "weighted"]\nnoise_px = 0.5\ntest_minutes = 2\n'
                    'test_strategy = "uniform"\n')
    g = SweepGrid.from_toml(path)
    assert g.maps == ("5x5", "10x10") and g.seeds == (0, 1, 2, 3) and g.noise_px == (0.5,)
    assert {c.test_strategy for c in g.cells()} == {"uniform"}
    assert SweepGrid.from_mapping(g.to_dict()) == g


@pytest.mark.parametrize(("text", "match"), [
    ('sizes = ["5x5"]\n', r"unknown key\(s\) \['sizes'\]; valid keys"),
    ("maps = [5x5\n", "not valid TOML"),
    ('minutes = [-1]\n', "minutes"),
])
def test_bad_toml_files(tmp_path, text, match):
    path = tmp_path / "grid.toml"
    path.write_text(text)
    with pytest.raises(EvalInputError, match=match):
        SweepGrid.from_toml(path)
    with pytest.raises(EvalInputError, match="does not exist"):
        SweepGrid.from_toml(tmp_path / "missing.toml")


def test_cells_each_strategy_tested_on_its_own_sessions_by_default():
    cells = SweepGrid(strategies="uniform,random_walk", maps="5x5").cells()
    assert [(c.strategy, c.test_strategy) for c in cells] == [
        ("uniform", "uniform"), ("random_walk", "random_walk")]


def test_keys_are_the_sha256_of_canonical_json():
    assert PAPER_CELL.key == hashlib.sha256(PAPER_CELL.canonical_json().encode()).hexdigest()
    assert f'"sweep_version":{SWEEP_VERSION}' in PAPER_CELL.canonical_json()
    # Pinned: a change of the canonical form would orphan every stored row.
    assert PAPER_CELL.key == "82fdbf7f1e4252f495b75a64e70b4d5856256650c322971c27181e78c5bbe55c"


def test_keys_do_not_depend_on_spelling_or_process():
    a = SweepGrid(maps="15x15", minutes="40", seeds="0").cells()[0]
    b = SweepGrid(maps=["15X15"], minutes=[40.0], seeds=[0]).cells()[0]
    assert a.key == b.key
    code = ("from eval.sweep.grid import SweepGrid; "
            "print(SweepGrid(maps='15x15', minutes=40).cells()[0].key)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={**os.environ, "PYTHONHASHSEED": "123"})
    assert out.stdout.strip() == a.key


def test_keys_differ_for_every_axis():
    g = SweepGrid(maps="3x3,4x4", minutes="1,2", fractions="0.5,1", readouts="winner,weighted",
                  noise_px="0.3,1", seeds="0,1", iterations="100,200",
                  strategies="uniform,random_walk")
    keys = [c.key for c in g.cells()]
    assert len(keys) == len(set(keys)) == 2**8


@pytest.mark.parametrize(("argv", "match"), [
    (["--map", "5by5"], "ROWSxCOLS"),
    (["--seeds", "a"], "seeds"),
    (["--jobs", "2", "--dask-local", "2"], "choose one engine"),
    (["--jobs", "0"], r"--jobs: expected a number of processes >= 1"),
    (["--grid", "missing.toml"], "does not exist"),
])
def test_cli_input_errors_exit_2(tmp_path, capsys, argv, match):
    try:
        code = main(["sweep", "--store", str(tmp_path / "s"), "--dry-run", "--quiet", *argv])
    except SystemExit as exc:  # the parser's own errors (a flag's type)
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("nao-pointing: error:") and len(err.strip().splitlines()) == 1
    assert re.search(match, err)


def test_map_sizes_in_any_spelling_are_one_label():
    g = SweepGrid(maps=["5", 15, (7, 9), "5x5"])
    assert g.maps == ("5x5", "15x15", "7x9")
    assert [c.size.label for c in g.cells()] == ["5x5", "15x15", "7x9"]


def test_old_maps_flag_is_an_alias_with_a_warning(tmp_path, capsys):
    argv = ["sweep", "--store", str(tmp_path / "s"), "--dry-run", "--seeds", "0-1"]
    assert main([*argv, "--maps", "5x5,7"]) == 0
    old = capsys.readouterr()
    assert main([*argv, "--map", "5x5,7"]) == 0
    new = capsys.readouterr()
    assert old.out == new.out and old.out.startswith("4 cells")
    assert "--maps is deprecated" in old.err and "use --map" in old.err
    assert "deprecated" not in new.err


def test_cli_flags_override_the_toml_file(tmp_path, capsys):
    path = tmp_path / "grid.toml"
    path.write_text('maps = ["5x5", "10x10"]\nminutes = [1, 4]\nseeds = [0, 1]\n')
    assert main(["sweep", "--grid", str(path), "--seeds", "0-4", "--store",
                 str(tmp_path / "s"), "--dry-run"]) == 0
    assert capsys.readouterr().out.startswith("20 cells, 0 in")


@pytest.mark.parametrize(("n_seeds", "n_workers"), [(1, 1), (5, 2), (2, 16)])
def test_tasks_keep_order_share_sessions_and_feed_every_worker(n_seeds, n_workers):
    from eval.sweep import MAX_CHUNK, plan_chunks
    from eval.sweep.cell import session_key

    cells = SweepGrid(maps="5x5,10x10,15x15", minutes="1,4", readouts="winner,weighted",
                      seeds=f"0-{n_seeds - 1}").cells()
    chunks = plan_chunks(cells, n_workers)
    assert [c for chunk in chunks for c in chunk] == cells
    assert all(len({session_key(c) for c in chunk}) == 1 for chunk in chunks)
    assert max(len(chunk) for chunk in chunks) <= MAX_CHUNK
    assert len(chunks) >= min(len(cells), 4 * n_workers)
