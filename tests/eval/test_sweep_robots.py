"""The sweep's robot axis: cells keyed with their body, stored in a column, run on the body."""

import json
import math

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from eval.cli import main
from eval.errors import EvalInputError
from eval.sweep import ResultsStore, SweepGrid, learning_curves, run_cell, run_sweep, to_markdown
from eval.sweep.store import SCHEMA
from nao_kin.bodies import available_bodies

TINY = {"maps": "3x3", "minutes": 0.5, "iterations": 300, "test_minutes": 0.3}


def test_robot_is_part_of_the_key_and_the_nao_keeps_its_old_keys():
    nao, romeo = SweepGrid(robots="nao,romeo", **TINY).cells()
    assert (nao.robot, romeo.robot) == ("nao", "romeo")
    assert nao.key != romeo.key
    assert '"robot":"romeo"' in romeo.canonical_json()
    assert "robot" not in json.loads(nao.canonical_json())  # the keys before the axis
    assert nao.key == SweepGrid(**TINY).cells()[0].key
    assert romeo.to_dict()["robot"] == "romeo" and nao.to_dict()["robot"] == "nao"


def test_robots_axis_is_checked_and_round_trips():
    g = SweepGrid(robots=" talos, nao ,talos", **TINY)
    assert g.robots == ("talos", "nao")
    assert SweepGrid.from_mapping(g.to_dict()) == g
    assert [c.robot for c in g.cells()] == ["talos", "nao"]  # robot outermost
    with pytest.raises(EvalInputError, match="robots: unknown body 'asimo'"):
        SweepGrid(robots="asimo")


def test_cell_runs_on_its_body():
    (cell,) = SweepGrid(robots="pr2", **TINY).cells()
    row = run_cell(cell)
    assert row["robot"] == "pr2" and json.loads(row["config_json"])["robot"] == "pr2"
    assert "robot=pr2" in cell.label()
    assert row["n_train"] > 0 and math.isfinite(row["reach_mm_mean"])
    # a body whose arm reaches several times the Nao's: the same map is coarser there
    (nao_cell,) = SweepGrid(**TINY).cells()
    assert row["quantization_mm_mean"] > run_cell(nao_cell)["quantization_mm_mean"]


def test_robot_column_and_panels(tmp_path):
    store = ResultsStore(tmp_path / "s")
    grid = SweepGrid(robots="nao,tiago", seeds="0,1", **TINY)
    run_sweep(grid, store, progress=False)
    table = store.read()
    assert table.schema.field("robot").type == pa.string()
    assert sorted(table.column("robot").to_pylist()) == ["nao", "nao", "tiago", "tiago"]
    points = learning_curves(table)
    assert [p.config["robot"] for p in points] == ["nao", "tiago"]
    assert to_markdown(points).startswith("| robot | map |")


def test_rows_from_before_the_robot_column_read_as_the_naos(tmp_path):
    store = ResultsStore(tmp_path / "s")
    (cell,) = SweepGrid(**TINY).cells()
    row = run_cell(cell)
    old = SCHEMA.remove(SCHEMA.get_field_index("robot"))
    del row["robot"]
    pq.write_table(pa.Table.from_pylist([row], schema=old), store.file_for(cell.key))
    assert store.read().column("robot").to_pylist() == ["nao"]


def test_cli_robot_flag(tmp_path, capsys):
    argv = ["sweep", "--store", str(tmp_path / "s"), "--dry-run", "--map", "3x3"]
    assert main([*argv, "--robot", "romeo"]) == 0
    assert capsys.readouterr().out.startswith("1 cells, 0 in")
    path = tmp_path / "grid.toml"
    path.write_text(f"robots = {list(available_bodies())!r}\n".replace("'", '"'))
    assert main([*argv, "--grid", str(path)]) == 0
    assert capsys.readouterr().out.startswith(f"{len(available_bodies())} cells")
    assert main([*argv, "--grid", str(path), "--robot", "nao"]) == 0  # the flag wins
    assert capsys.readouterr().out.startswith("1 cells")
