"""The benchmark machinery runs end to end (figures are not asserted: no timed tests)."""

import json

import pytest

from eval.bench import BenchRow, format_table, modules, run_all
from eval.cli import main
from eval.errors import EvalInputError


def test_every_benchmark_module_is_well_formed():
    found = modules()
    assert "fk" in found
    for name, module in found.items():
        assert module.NAME == name
        assert callable(module.run)


def test_fk_quick_rows():
    rows = run_all(["fk"], quick=True)
    assert len(rows) == 1
    row = rows[0]
    assert isinstance(row, BenchRow)
    assert row.ours_per_s > 0 and row.baseline_per_s > 0
    assert row.extra["max_abs_diff_m"] <= 1e-12
    table = format_table(rows)
    assert "hand FK" in table and "x" in table


@pytest.mark.parametrize("name", ["babbling", "ik", "occlusion", "render"])
def test_quick_rows_of_other_benchmarks(name):
    if name == "render":
        pytest.importorskip("cv2")
    rows = run_all([name], quick=True)
    assert rows and all(r.ours_per_s > 0 and r.baseline_per_s > 0 for r in rows)


def test_unknown_benchmark_is_a_clear_error():
    with pytest.raises(EvalInputError, match="unknown benchmark"):
        run_all(["nope"])


def test_cli_json(capsys):
    assert main(["bench", "--only", "fk", "--quick", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data[0]["name"] == "hand FK"
    assert data[0]["ratio"] == pytest.approx(data[0]["ours_per_s"] / data[0]["baseline_per_s"])


def test_cli_unknown_benchmark_exit_2(capsys):
    assert main(["bench", "--only", "nope", "--quick"]) == 2
    assert "unknown benchmark" in capsys.readouterr().err
