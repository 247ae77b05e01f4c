"""The paper-fit procedure on a tiny problem: it finds a known grid point; its inputs validated."""

import json

import pytest

from eval.errors import EvalInputError
from eval.experiments.paper_fit import (
    check_grid,
    fit_paper,
    objective,
    paper_target,
    relative_errors,
    write_fit,
)
from eval.experiments.presets import DEFAULT, fitted_preset
from eval.experiments.sensitivity import Protocol, run_presets, summarize
from som import MapSize

TINY = Protocol(train_minutes=1.0, test_minutes=0.5, n_iterations=300,
                maps=(MapSize(3, 3),), fractions=(0.1, 1.0))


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
