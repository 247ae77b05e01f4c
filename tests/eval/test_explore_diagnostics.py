"""What exploration runs show beyond their curves (eval.experiments.explore_diagnostics),
the model-FK competence ablation and the ablation comparison (eval.experiments.explore_why)."""

import dataclasses

import numpy as np
import pytest

from babbling.errors import ConfigError
from babbling.explore.coverage import occupied_voxels
from babbling.explore.run import ExploreConfig, explore
from babbling.explore.sensorimotor.nearest import NearestNeighbour
from eval.errors import EvalInputError
from eval.experiments import explore_diagnostics as diag
from eval.experiments import explore_why as why
from eval.experiments.explore import run_arrays
from nao_kin.bodies import get_body

LP = ExploreConfig(budget=1500, interest="learning_progress", checkpoints=5, n_eval_targets=30)


@pytest.fixture(scope="module")
def nao():
    return get_body("nao")


@pytest.fixture(scope="module")
def lp_unit(nao):
    return run_arrays(explore(nao, LP, seed=2))


def synthetic_unit(errors_m: np.ndarray, checkpoints: int, seed: int = 0) -> dict:
    """A run of one region (the unit box) holding every goal, its interest as the model's."""
    rng = np.random.default_rng(seed)
    n = errors_m.size
    executions = np.linspace(0, n, checkpoints + 1).astype(np.int64)
    comps = -errors_m
    interest = [abs(comps[e - 25:e].mean() - comps[e - 50:e - 25].mean()) if e >= 50 else 0.0
                for e in executions]
    k = len(executions)
    return {"goal_m": rng.random((n, 3)), "error_m": errors_m, "executions": executions,
            "region_checkpoint": np.arange(k), "region_low_m": np.zeros((k, 3)),
            "region_high_m": np.ones((k, 3)), "region_interest": np.array(interest),
            "region_n_attempts": executions.copy(),
            "meta": {"seed": 0, "config": {"interest": "learning_progress"}}}


def test_regions_tile_the_goals_and_their_windows_give_the_stored_progress(lp_unit):
    windows = diag.region_windows(lp_unit, 50)
    assert len(windows) > 10  # the regions split within the budget
    for interest, comps in windows:
        assert comps.shape == (50,)
        assert abs(comps[25:].mean() - comps[:25].mean()) == pytest.approx(interest, abs=1e-12)
    broken = {**lp_unit, "region_n_attempts": lp_unit["region_n_attempts"] + 1}
    with pytest.raises(EvalInputError, match="do not tile"):
        diag.region_windows(broken, 50)


def test_progress_of_noise_is_near_its_permutations_and_of_a_trend_above():
    rng = np.random.default_rng(4)
    noise = synthetic_unit(0.05 + 0.02 * rng.standard_normal(20_000), 200)
    ratio = diag.progress_null_ratio(noise, 50)
    assert 0.85 < ratio < 1.15
    assert diag.window_figures(diag.region_windows(noise, 50))[1] == pytest.approx(0.02, rel=0.1)
    n = 20_000
    trend = synthetic_unit(np.linspace(0.3, 0.0, n) + 1e-4 * rng.standard_normal(n), 200)
    assert diag.progress_null_ratio(trend, 50) > 3.0
    assert diag.progress_null_ratio(noise, 50, seed=1) == diag.progress_null_ratio(noise, 50,
                                                                                   seed=1)


def test_cell_cv_is_small_for_uniform_goals_and_large_for_piled_up_ones():
    rng = np.random.default_rng(0)
    targets = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
    uniform = {"goal_m": rng.random((64_000, 3)), "eval_targets_m": targets}
    piled = {"goal_m": 0.1 * rng.random((64_000, 3)), "eval_targets_m": targets}
    assert diag.goal_cell_cv(uniform) < 0.05
    assert diag.goal_cell_cv(piled) > 5.0
    assert np.isnan(diag.goal_cell_cv({"goal_m": np.full((5, 3), np.nan),
                                       "eval_targets_m": targets}))


def test_target_gaps_and_voxels_per_seen(lp_unit):
    seen = lp_unit["outcome_m"][lp_unit["detected"]]
    brute = np.min(np.linalg.norm(lp_unit["eval_targets_m"][:, None] - seen[None], axis=2),
                   axis=1)
    np.testing.assert_allclose(diag.target_gaps_m(lp_unit), brute, rtol=0, atol=1e-12)
    assert diag.voxels_per_seen(lp_unit) == pytest.approx(
        occupied_voxels(lp_unit["outcome_m"]) / len(seen))
    assert -1.0 <= diag.gap_error_rho(lp_unit) <= 1.0


def test_diagnostics_rows_share_keys_and_say_only_the_ratio_test(nao, lp_unit):
    rg = run_arrays(explore(nao, dataclasses.replace(LP, interest="random_goal"), seed=2))
    lp3 = run_arrays(explore(nao, LP, seed=3))
    units = {("nao", "learning_progress", 2): lp_unit, ("nao", "learning_progress", 3): lp3,
             ("nao", "random_goal", 2): rg, ("nao", "random_goal", 3): rg}
    runs = diag.per_run(units)
    rows = diag.diagnostics(runs, ["nao"], ["random_goal", "learning_progress"], [2, 3])
    assert rows[0].keys() == rows[1].keys()
    assert rows[0]["sentence"] == "" and np.isnan(rows[0]["progress_null_ratio"])
    lp = rows[1]
    ratios = [diag.run_diagnostics(u)["progress_null_ratio"] for u in (lp_unit, lp3)]
    assert lp["progress_null_ratio"] == pytest.approx(np.mean(ratios))
    tests = diag.figure_tests(runs, ["nao"], ["random_goal", "learning_progress"], [2, 3])
    assert [t["measure"] for t in tests] == list(diag.TESTED_FIGURES)
    seen = tests[0]
    assert seen["tested_mean"] == pytest.approx(100 * np.mean([runs[("nao", "learning_progress",
                                                                      s)]["seen_share"]
                                                                for s in (2, 3)]))
    assert "share of attempts seen" in seen["sentence"]
    if lp["ratio_p"] >= diag.ALPHA:
        assert "not significantly different" in lp["sentence"]
    else:
        assert ("more" if lp["progress_null_ratio"] > 1 else "less") + " progress" in \
            lp["sentence"]


def test_model_fk_competence_is_the_noise_free_error_of_the_models_posture(nao):
    cfg = ExploreConfig(budget=250, interest="learning_progress", competence="model_fk",
                        arm_encoder_noise_rad=0.0, checkpoints=2, n_eval_targets=5)
    run = explore(nao, cfg, seed=1)
    replay = NearestNeighbour(nao)
    for i in range(cfg.budget):
        q = replay.inverse(run.goal_m[i])
        if q is not None:
            q = nao.check_arm(np.asarray(q), clip=True)
            expected = np.linalg.norm(nao.marker_position(q) - run.goal_m[i])
            assert run.error_m[i] == pytest.approx(expected, abs=1e-12)
        if run.detected[i]:  # the model still learns from the camera only
            replay.add(run.q_rad[i], run.outcome_m[i])
    assert np.isfinite(run.error_m).all()  # no failure error: nothing was told of the camera
    with pytest.raises(ConfigError, match="competence"):
        ExploreConfig(competence="oracle")


def test_the_ablations_run_on_a_tiny_budget():
    rows = why.compare("nao", range(2), 120, ("default", "model_fk"))
    assert [r["condition"] for r in rows] == ["default", "model_fk"]
    # random goals ignore competence: the model-FK condition leaves their runs as they were
    assert rows[0]["rg_reach_mm"] == rows[1]["rg_reach_mm"]
    assert "| model_fk |" in why.table(rows)
    assert why.condition_config("model_fk", "random_goal", 40).competence == "camera"
    assert why.condition_config("window_200", "learning_progress", 40).interest_params == (
        ("window", 200), ("max_points_per_region", 400))
    with pytest.raises(EvalInputError, match="unknown condition"):
        why.condition_config("no_such", "random_goal", 40)


def test_p_values_never_print_as_the_significance_level():
    from eval.experiments.explore_summary import format_p

    assert format_p(0.04996) == "0.04996" and format_p(0.12) == "0.12"
    assert float(format_p(0.0499)) < 0.05 < float(format_p(0.0504))
