"""Why learning progress does (not) beat random goals: the comparison under ablations.

Each **condition** changes one thing of the default exploration
(:class:`babbling.explore.run.ExploreConfig`) for both strategies compared,
``random_goal`` and ``learning_progress`` (:data:`CONDITIONS`):

- ``default``: nothing;
- ``model_fk``: learning progress is told the noise-free error of the
  sensorimotor model's own posture (``competence="model_fk"``, an analysis
  ablation: the competence a perfect observer of the model would measure,
  without exploration noise or camera), so its progress is the model's true
  progress; random goals ignore competence, so their runs equal ``default``'s;
- ``noise_0.05``: exploration noise 0.05 rad instead of 0.15 (both);
- ``window_200``: learning progress's window 200 and split threshold 400
  (four times Explauto's defaults: half-window means of 100 attempts);
- ``wide_camera``: a camera that sees nearly every attempt (view angle
  limit 89 degrees, depth 0.02-5 m, no base dropout; both).

:func:`compare` runs every condition on the same seeds and reports, per
condition, both strategies' final reach error and coverage with the paired
tests of learning progress against random goals, and the runs' diagnostics
(:mod:`eval.experiments.explore_diagnostics`). Measured results are in
docs/explore.md.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np

from eval.experiments import explore_diagnostics as diagnostics
from eval.experiments import explore_summary as summary
from eval.experiments.explore import run_arrays

#: The strategies compared.
STRATEGIES = ("random_goal", "learning_progress")
#: The view-angle limit of ``wide_camera`` (rad): 89 degrees, just short of grazing.
WIDE_VIEW_ANGLE_RAD = math.radians(89.0)


def _wide_camera() -> dict:
    from babbling.config import ObservationConfig

    return {"observation": ObservationConfig(max_view_angle_rad=WIDE_VIEW_ANGLE_RAD,
                                             depth_min_m=0.02, depth_max_m=5.0,
                                             dropout_base=0.0)}


#: Condition name -> (changes for every strategy, changes for learning progress only).
CONDITIONS = {
    "default": (dict, dict),
    "model_fk": (dict, lambda: {"competence": "model_fk"}),
    "noise_0.05": (lambda: {"exploration_noise_rad": 0.05}, dict),
    "window_200": (dict, lambda: {"interest_params": (("window", 200),
                                                      ("max_points_per_region", 400))}),
    "wide_camera": (_wide_camera, dict),
}


def condition_config(condition: str, strategy: str, budget: int):
    """The :class:`ExploreConfig` of ``strategy`` under ``condition``."""
    from babbling.explore.run import ExploreConfig
    from eval.errors import EvalInputError

    if condition not in CONDITIONS:
        raise EvalInputError(f"unknown condition {condition!r}; choose one of "
                             f"{', '.join(CONDITIONS)}")
    both, progress_only = CONDITIONS[condition]
    fields = both()
    if strategy == "learning_progress":
        fields.update(progress_only())
    return replace(ExploreConfig(budget=budget, interest=strategy), **fields)


def compare(body_name: str = "nao", seeds=range(5), budget: int = 20_000,
            conditions=tuple(CONDITIONS)) -> list[dict]:
    """Every condition's comparison of learning progress with random goals.

    Returns
    -------
    list of dict
        One row per condition: ``condition, n_seeds``; per strategy ``s``
        (``rg``, ``lp``) ``s_reach_mm``, ``s_coverage`` (means over seeds)
        and the diagnostics' means ``s_seen_share``, ``s_goal_cell_cv``,
        ``s_outcome_cell_cv``, ``s_target_gap_mm``, ``s_coverage_coarse``;
        ``lp_progress_null_ratio`` with its 95% CI ``lp_ratio_ci`` (None: one seed);
        the paired tests ``reach_t, reach_p, coverage_t, coverage_p``
        (learning progress against random goals).
    """
    from babbling.explore.run import explore
    from nao_kin.bodies import get_body

    body, seeds = get_body(body_name), list(seeds)
    rows, done = [], {}
    for condition in conditions:
        units = {}
        for strategy in STRATEGIES:
            config = condition_config(condition, strategy, budget)
            key = json.dumps(config.to_dict(), sort_keys=True, default=str)
            if key not in done:  # a condition may leave a strategy as another left it
                done[key] = [run_arrays(explore(body, config, seed)) for seed in seeds]
            units.update({(body_name, strategy, s): u for s, u in zip(seeds, done[key],
                                                                     strict=True)})
        rows.append(_row(condition, units, body_name, seeds))
    return rows


def _row(condition: str, units: dict, body_name: str, seeds: list) -> dict:
    """One condition's row from its runs (the report's summaries and tests, per body)."""
    per = {d["strategy"]: d for d in diagnostics.diagnostics(diagnostics.per_run(units),
                                                             [body_name], STRATEGIES, seeds)}
    row: dict = {"condition": condition, "n_seeds": len(seeds)}
    for short, strategy in (("rg", "random_goal"), ("lp", "learning_progress")):
        for name, measure in (("reach_mm", "reach_error_mm"), ("coverage", "coverage_voxels")):
            values = summary.final_values(units, body_name, strategy, seeds, measure)
            row[f"{short}_{name}"] = float(np.mean(values))
        for key in ("seen_share", "goal_cell_cv", "outcome_cell_cv", "target_gap_mm",
                    "coverage_coarse"):
            row[f"{short}_{key}"] = per[strategy][key]
    lp = per["learning_progress"]
    row["lp_progress_null_ratio"] = lp["progress_null_ratio"]
    low, high = lp["progress_null_ratio_ci_low"], lp["progress_null_ratio_ci_high"]
    row["lp_ratio_ci"] = (low, high) if math.isfinite(low) else None
    tests = {t["measure"]: t for t in summary.tests(units, [body_name], STRATEGIES, seeds)
             if t["baseline"] == "random_goal"}
    for name, measure in (("reach", "reach_error_mm"), ("coverage", "coverage_voxels")):
        row[f"{name}_t"], row[f"{name}_p"] = tests[measure]["t"], tests[measure]["p"]
    return row


def table(rows: list[dict]) -> str:
    """Markdown of :func:`compare`'s rows (the docs' table)."""
    def p(v):
        return "n/a" if v is None else f"{v:.2g}"

    lines = ["| condition | reach error (mm) RG / LP | p | coverage RG / LP | p | seen RG / LP "
             "| goal cell CV RG / LP | target gap (mm) RG / LP | LP progress / permuted |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in rows:
        ci = r["lp_ratio_ci"]
        ratio = f"{r['lp_progress_null_ratio']:.2f}" + ("" if ci is None else
                                                        f" [{ci[0]:.2f}, {ci[1]:.2f}]")
        lines.append(
            f"| {r['condition']} | {r['rg_reach_mm']:.2f} / {r['lp_reach_mm']:.2f} | "
            f"{p(r['reach_p'])} | {r['rg_coverage']:,.0f} / {r['lp_coverage']:,.0f} | "
            f"{p(r['coverage_p'])} | {r['rg_seen_share']:.3f} / {r['lp_seen_share']:.3f} | "
            f"{r['rg_goal_cell_cv']:.2f} / {r['lp_goal_cell_cv']:.2f} | "
            f"{r['rg_target_gap_mm']:.1f} / {r['lp_target_gap_mm']:.1f} | {ratio} |")
    return "\n".join(lines)


__all__ = ["CONDITIONS", "STRATEGIES", "WIDE_VIEW_ANGLE_RAD", "compare", "condition_config",
           "table"]
