"""Sensitivity runs on a tiny grid: reproduce's seeding, determinism, the page, the fit."""

import json
import math

import numpy as np
import pytest

from babbling import babble
from eval.errors import EvalInputError
from eval.experiments.paper_fit import (
    check_grid,
    fit_paper,
    objective,
    paper_target,
    relative_errors,
    write_fit,
)
from eval.experiments.presets import DEFAULT, FIELDS, REALISM_FIELDS, fitted_preset
from eval.experiments.sensitivity import (
    AXES,
    QUICK,
    Protocol,
    mean_ci,
    run_presets,
    run_sensitivity,
    seed_list,
    select_axes,
    summarize,
    table1_cells,
    write_outputs,
)
from eval.experiments.table1 import run_table1
from eval.experiments.training import child_seeds
from eval.report.sensitivity_page import effects
from nao_kin.bodies import get_body
from som import MapSize

TINY = Protocol(train_minutes=1.0, test_minutes=0.5, n_iterations=300,
                maps=(MapSize(3, 3),), fractions=(0.1, 1.0))


def test_every_axis_range_holds_its_default_and_is_ordered():
    for axis in AXES:
        assert axis.default() in axis.values, axis.name
        assert len(set(axis.values)) == len(axis.values) >= 2 and axis.why
        if isinstance(axis.default(), (bool, str)):
            assert axis.values[0] == axis.default(), axis.name
        else:
            assert list(axis.values) == sorted(axis.values), axis.name
    # every preset field is an axis here, or a switch of the realism study
    assert {a.field for a in AXES} == set(FIELDS) - set(REALISM_FIELDS)


def test_select_axes_and_seeds():
    assert select_axes(None) == AXES
    assert [a.name for a in select_axes("noise,speed")] == ["speed", "noise"]
    with pytest.raises(EvalInputError, match="unknown axis.*speed"):
        select_axes("speed,bogus")
    assert seed_list("0-4") == (0, 1, 2, 3, 4) and seed_list("3,1") == (3, 1)
    for bad in ("4-0", "x", "-1"):
        with pytest.raises(EvalInputError, match="--seeds"):
            seed_list(bad)


def test_mean_ci():
    mean, low, high = mean_ci([1.0, 2.0, 3.0, 4.0])
    assert mean == 2.5 and low < mean < high and math.isclose(mean - low, high - mean)
    assert mean_ci([1.0, 2.0, 3.0, 4.0], level=0.5)[1] > low
    assert math.isnan(mean_ci([2.0])[1]) and mean_ci([2.0])[0] == 2.0


def test_default_cells_are_reproduces_table1():
    body = get_body("nao")
    s_train, s_test, s_models, _ = child_seeds(3, 4)
    train = babble(TINY.train_minutes, seed=s_train, body=body)
    test = babble(TINY.test_minutes, seed=s_test, body=body)
    rows, _ = run_table1(body, train, test, maps=TINY.maps, fractions=TINY.fractions,
                         seed=s_models, training=DEFAULT.training(TINY.n_iterations))
    cells = table1_cells(DEFAULT, 3, TINY)
    assert len(cells) == 2
    for cell, row in zip(cells, rows, strict=False):
        assert (cell["map"], cell["fraction"], cell["n_train"]) == (row.map, row.fraction,
                                                                    row.n_train)
        for m in ("quantization_mm", "reach_mm"):
            assert cell[m] == row.metrics[m].mean


def test_parallel_equals_sequential_and_duplicates_run_once():
    presets = [DEFAULT, DEFAULT.replace(max_speed_rad_s=0.2), DEFAULT]
    one = run_presets(presets, (0, 1), TINY, n_jobs=1, progress=False)
    two = run_presets(presets, (0, 1), TINY, n_jobs=2, progress=False)
    assert one == two and one[0] == one[2] and one[0] != one[1]
    assert [c["seed"] for c in one[1]] == [0, 0, 1, 1]


def test_a_setting_changes_the_sessions_it_should():
    slow = table1_cells(DEFAULT.replace(max_speed_rad_s=0.1), 0, TINY)
    base = table1_cells(DEFAULT, 0, TINY)
    lr = table1_cells(DEFAULT.replace(learning_rate_end=0.1), 0, TINY)
    assert [c["n_train"] for c in lr] == [c["n_train"] for c in base]  # same sessions
    assert lr != base and slow != base


def test_tiny_run_writes_csv_figures_and_page(tmp_path):
    axes = select_axes("speed,schedule")
    result = run_sensitivity(axes, "0-1", protocol=TINY, quick_values=True, progress=False)
    assert len(result.rows) == 2 * 2 * 2 and len(result.seed_rows) == 2 * 2 * 2 * 2
    assert [r["is_base"] for r in result.rows if r["axis"] == "schedule"] == [
        True, True, False, False]
    for r in result.rows:
        assert r["n_seeds"] == 2
        assert r["quantization_mm_ci_low"] <= r["quantization_mm_mean"] <= r[
            "quantization_mm_ci_high"]
    files = write_outputs(result, tmp_path, {"command": "test", "wall_s": 1.0, "n_jobs": 1})
    for name in ("sensitivity.csv", "sensitivity_seeds.csv", "sensitivity.json", "README.md",
                 "fig_sensitivity_speed.png", "fig_sensitivity_schedule.png"):
        assert (tmp_path / name).stat().st_size > 0
    text = files["readme"].read_text(encoding="utf-8")
    lines = (tmp_path / "sensitivity.csv").read_text().splitlines()
    assert len(lines) == 1 + len(result.rows) and lines[0].startswith("axis,field,value")
    for axis in ("speed", "schedule"):
        assert f"| {axis} |" in text


def test_other_settings_stay_at_the_base_preset():
    base = DEFAULT.replace(workspace_scale=1.2, max_speed_rad_s=0.3)
    result = run_sensitivity(select_axes("speed"), "0", protocol=TINY, base=base,
                             quick_values=True, progress=False)
    assert result.base is base and not any(r["is_base"] for r in result.rows)
    slow = table1_cells(base.replace(max_speed_rad_s=0.05), 0, TINY)
    assert [c["quantization_mm"] for c in slow] == [
        r["quantization_mm_mean"] for r in result.rows if r["value"] == 0.05]


def _row(axis, value, mean, half, fraction=1.0):
    return {"axis": axis, "value": value, "map": "5x5", "fraction": fraction,
            "q_mean": mean, "q_ci_low": mean - half, "q_ci_high": mean + half}


def test_effects_are_computed_from_the_rows():
    rows = [_row("a", 1, 10.0, 1.0), _row("a", 2, 14.0, 1.0), _row("a", 3, 11.5, 1.0),
            _row("b", 1, 10.0, 2.0), _row("b", 2, 15.0, 2.0)]
    got = {e["axis"]: e for e in effects(rows, ("q",))}
    assert got["a"]["change"] == pytest.approx(4.0)
    assert (got["a"]["at_min"], got["a"]["at_max"]) == (1, 2)
    assert got["a"]["ends_overlap"] is True  # 9-11 and 10.5-12.5
    assert got["b"]["ends_overlap"] is False and got["b"]["change"] == pytest.approx(5.0)
    nan = [_row("c", 1, 1.0, np.nan), _row("c", 2, 2.0, 0.1)]
    assert effects(nan, ("q",))[0]["ends_overlap"] is None


def test_quick_protocol_is_short():
    assert QUICK.train_minutes < Protocol().train_minutes
    assert QUICK.n_iterations < Protocol().n_iterations


def _means(preset, seeds):
    rows = summarize(run_presets([preset], seeds, TINY, progress=False)[0])
    return {(r["map"], r["fraction"]): r["quantization_mm_mean"] for r in rows}


def test_fit_recovers_the_grid_point_that_made_the_target(tmp_path):
    truth = DEFAULT.replace(max_speed_rad_s=0.2, workspace_scale=1.2)
    target = _means(truth, (100, 101))
    grid = {"max_speed_rad_s": (0.1, 0.2, 0.5), "workspace_scale": (1.0, 1.2)}
    result = fit_paper(grid, fit_seeds="100-101", judge_seeds="0", protocol=TINY,
                       target=target, progress=False)
    assert result["values"] == {"max_speed_rad_s": 0.2, "workspace_scale": 1.2}
    prov = result["provenance"]
    assert prov["best"]["max_abs_relative_error"] == 0.0
    assert len(prov["points"]) == 6 and prov["fit_seeds"] == [100, 101]
    assert all(p["max_abs_relative_error"] > 0 for p in prov["points"]
               if (p["max_speed_rad_s"], p["workspace_scale"]) != (0.2, 1.2))
    judged = prov["judged"]
    assert prov["judge_seeds"] == [0] and len(judged["cells"]) == 2
    other = _means(truth, (0,))
    for cell in judged["cells"]:
        assert cell["mean"] == other[(cell["map"], cell["fraction"])]
    path = write_fit(result, tmp_path / "fit.json")
    preset = fitted_preset(path)
    assert (preset.max_speed_rad_s, preset.workspace_scale) == (0.2, 1.2)
    assert preset.provenance == json.loads(path.read_text())["provenance"]


def test_objective_is_the_largest_relative_error():
    target = {("5x5", 0.01): 40.0, ("5x5", 1.0): 20.0}
    rows = [{"map": "5x5", "fraction": 0.01, "quantization_mm_mean": 44.0},
            {"map": "5x5", "fraction": 1.0, "quantization_mm_mean": 19.0}]
    assert relative_errors(rows, target) == pytest.approx({("5x5", 0.01): 0.1,
                                                           ("5x5", 1.0): -0.05})
    assert objective(rows, target) == pytest.approx((0.1, 0.0125))
    with pytest.raises(EvalInputError, match="lack"):
        objective(rows[:1], target)
    assert len(paper_target()) == 6


@pytest.mark.parametrize("grid, match", [
    ({}, "1 to 3"),
    ({"max_speed_rad_s": (1,), "workspace_scale": (1,), "sigma_end": (0.1,),
      "learning_rate_end": (0.01,)}, "1 to 3"),
    ({"speed": (1.0,)}, "cannot fit"),
    ({"standardize": (0, 1)}, "cannot fit"),
    ({"max_speed_rad_s": (0.5, 100.0)}, "must lie in"),
])
def test_bad_grids(grid, match):
    with pytest.raises(EvalInputError, match=match):
        check_grid(grid)


def test_fit_and_judge_seeds_must_not_overlap():
    with pytest.raises(EvalInputError, match="overlap"):
        fit_paper({"max_speed_rad_s": (0.5,)}, fit_seeds="0-4", judge_seeds="4-9",
                  protocol=TINY, progress=False)


def test_presets_that_differ_only_in_their_observation_run_apart():
    import dataclasses

    from eval.experiments.presets import DEFAULT, get_preset
    from eval.experiments.sensitivity import _identity

    rendered = dataclasses.replace(DEFAULT, observation=(("observer", "rendered"),))
    calibrated = get_preset("detector-calibrated")
    assert len({_identity(DEFAULT), _identity(rendered), _identity(calibrated)}) == 3
    assert _identity(DEFAULT) == _identity(DEFAULT.replace())
