"""What an exploration run shows beyond its curves: where its goals went, is its progress signal.

Computed from a run's stored arrays (a unit of
:func:`eval.experiments.explore.load_unit`), per run:

- ``seen_share``: the share of its attempts the camera saw;
- ``goal_cell_cv``: how unevenly its goals fell over the evaluated
  workspace: the goals inside the evaluation targets' bounding box are
  counted in a ``GOAL_CELLS``-per-side grid of it, and the coefficient of
  variation of the counts (SD / mean) is given: near 0 for uniform goals
  (random goal babbling's), larger the more goals pile up in some cells;
  NaN for a motor strategy;
- ``outcome_cell_cv``: the same for the detected outcomes (every strategy,
  motor babbling too): how unevenly the experience covers the evaluated
  workspace;
- ``target_gap_mm``: the mean, over the evaluation targets, of the distance
  from the target to the nearest detected outcome (mm): what a nearest-
  neighbour model cannot do better than, roughly;
- ``gap_error_rho``: Spearman's rank correlation over the targets between
  that distance and the target's final reach error (positive: targets far
  from every outcome are reached worse);
- ``voxels_per_seen``: the final coverage (occupied 1 cm voxels) over the
  detected outcomes: near 1, nearly every outcome falls in a voxel of its
  own and the coverage counts the outcomes seen rather than the workspace
  reached;
- ``coverage_coarse``: the occupied ``COARSE_VOXEL_M`` voxels;
- ``progress_null_ratio`` (the progress models, ``learning_progress`` and
  ``discretized_progress``): at every checkpoint, each region holding at
  least a full window of attempts has its progress (the interest it was
  chosen by: ``|mean newer half - mean older half|`` of its last ``window``
  competences) set beside the mean progress of the same competences in
  ``N_PERMUTATIONS`` random orders, the progress a region shows when its
  competences have no trend at all; the ratio is the mean progress over the
  mean permuted progress. Near 1 (or below) the regions' progress is what
  noise alone gives; well above 1 it carries a trend;
- ``window_sd_mm`` (the progress models): the mean SD of those windows'
  competences (mm), the scale of the progress measure's noise.

Over seeds (:func:`diagnostics`) each is a mean with its 95% t interval,
and the progress ratio is tested against 1 (a two-sided one-sample t-test
over the seeds, :func:`ratio_sentence` saying only what it showed).
:func:`figure_tests` compares learning progress with each baseline on the
share of attempts seen, the distance from a target to the nearest outcome
and the coarse coverage (paired t-tests, as the curves' final values).
"""

from __future__ import annotations

import math

import numpy as np

from eval.errors import EvalInputError
from eval.experiments import explore_summary
from eval.experiments.explore_summary import format_p
from eval.experiments.stats import PairedTTest, SeedMean

#: The grid of :func:`goal_cell_cv`: cells per side of the targets' box (our choice: 64
#: cells, about 300 goals each in a 20,000-execution run, so uniform goals give a CV
#: near 0.06).
GOAL_CELLS = 4
#: The voxel side of ``coverage_coarse`` (m): 5 cm, coarse enough that a 20,000-execution
#: run on the larger bodies does not fill a voxel per outcome.
COARSE_VOXEL_M = 0.05
#: Random orders per region window of :func:`progress_null_ratio` (our choice: a
#: 20,000-execution run has some 2,000 full windows over its checkpoints, so the permuted
#: mean's relative error is about 1/sqrt(20 x 2,000), under 1%).
N_PERMUTATIONS = 20
#: The interest models whose regions are chosen by the windowed progress.
PROGRESS_MODELS = ("learning_progress", "discretized_progress")
#: The significance level of the ratio's test.
ALPHA = 0.05


def seen_share(unit: dict) -> float:
    """The share of attempts the camera saw."""
    return float(np.mean(np.asarray(unit["detected"], dtype=bool)))


def _cell_cv(points_m: np.ndarray, targets_m: np.ndarray, cells: int) -> float:
    """SD / mean of the counts of ``points_m`` over a ``cells``^3 grid of the targets' box."""
    low, high = targets_m.min(axis=0), targets_m.max(axis=0)
    points_m = points_m[np.isfinite(points_m).all(axis=1)]
    inside = points_m[((points_m >= low) & (points_m <= high)).all(axis=1)]
    if inside.shape[0] == 0:
        return math.nan
    counts, _ = np.histogramdd(inside, bins=cells, range=list(zip(low, high, strict=True)))
    return float(np.std(counts) / np.mean(counts))


def goal_cell_cv(unit: dict, cells: int = GOAL_CELLS) -> float:
    """SD / mean of the goal counts over a ``cells``^3 grid of the targets' box (NaN: no goals)."""
    return _cell_cv(np.asarray(unit["goal_m"], dtype=np.float64),
                    np.asarray(unit["eval_targets_m"], dtype=np.float64), cells)


def outcome_cell_cv(unit: dict, cells: int = GOAL_CELLS) -> float:
    """:func:`goal_cell_cv` of the detected outcomes."""
    outcomes = np.asarray(unit["outcome_m"], dtype=np.float64)
    return _cell_cv(outcomes[np.asarray(unit["detected"], dtype=bool)],
                    np.asarray(unit["eval_targets_m"], dtype=np.float64), cells)


def target_gaps_m(unit: dict) -> np.ndarray:
    """Per evaluation target, the distance to the nearest detected outcome, (n_targets,), m.

    Infinite when nothing was detected.
    """
    from scipy.spatial import cKDTree

    outcomes = np.asarray(unit["outcome_m"], dtype=np.float64)
    outcomes = outcomes[np.asarray(unit["detected"], dtype=bool)]
    targets = np.asarray(unit["eval_targets_m"], dtype=np.float64)
    if outcomes.shape[0] == 0:
        return np.full(targets.shape[0], np.inf)
    return cKDTree(outcomes).query(targets)[0]


def gap_error_rho(unit: dict) -> float:
    """Spearman's rho over targets: distance to the nearest outcome against final reach error."""
    from scipy.stats import spearmanr

    error = np.asarray(unit["reach_error_m"], dtype=np.float64)[-1]
    gap = target_gaps_m(unit)
    if not (np.isfinite(error).all() and np.isfinite(gap).all()) or np.ptp(gap) == 0 \
            or np.ptp(error) == 0:
        return math.nan
    return float(spearmanr(gap, error).statistic)


def voxels_per_seen(unit: dict) -> float:
    """Final 1 cm coverage over the detected outcomes (NaN: none detected)."""
    seen = int(np.sum(np.asarray(unit["detected"], dtype=bool)))
    return math.nan if seen == 0 else float(np.asarray(unit["coverage_voxels"])[-1]) / seen


def region_members(goals_m: np.ndarray, low_m: np.ndarray, high_m: np.ndarray,
                   box_high_m: np.ndarray) -> np.ndarray:
    """Whether each goal lies in the region ``[low, high)`` (closed at the goal box's top).

    The regions tile the box as the progress models file goals: a goal on a
    cut belongs to the upper side, a goal on the box's top face to the region
    touching it. Shape (n,), bool.
    """
    upper = (goals_m < high_m) | ((high_m >= box_high_m) & (goals_m <= high_m))
    return ((goals_m >= low_m) & upper).all(axis=1)


def region_windows(unit: dict, window: int) -> list[tuple[float, np.ndarray]]:
    """Every (checkpoint, region) holding a full window: its interest and last competences.

    Returns
    -------
    list of (float, ndarray of shape (window,))
        The region's stored interest and the competences (``-error_m``) of
        the last ``window`` attempts whose goals fell in it, in time order.

    Raises
    ------
    EvalInputError
        If a region's stored attempt count differs from the goals in it.
    """
    goals = np.asarray(unit["goal_m"], dtype=np.float64)
    competence = -np.asarray(unit["error_m"], dtype=np.float64)
    executions = np.asarray(unit["executions"], dtype=np.int64)
    at = np.asarray(unit["region_checkpoint"], dtype=np.int64)
    low, high = (np.asarray(unit[k], dtype=np.float64) for k in ("region_low_m", "region_high_m"))
    interest = np.asarray(unit["region_interest"], dtype=np.float64)
    n_attempts = np.asarray(unit["region_n_attempts"], dtype=np.int64)
    if at.size == 0:
        return []
    box_high = high.max(axis=0)
    filed = np.flatnonzero(np.isfinite(goals).all(axis=1))
    by_x = filed[np.argsort(goals[filed, 0], kind="stable")]
    x_sorted = goals[by_x, 0]
    out = []
    for j in np.flatnonzero(n_attempts >= window):
        # candidates by the x extent (sorted search), then the exact test, in time order
        lo, hi = np.searchsorted(x_sorted, [low[j, 0], high[j, 0]], side="left")
        hi = np.searchsorted(x_sorted, high[j, 0], side="right")
        near = np.sort(by_x[lo:hi])
        near = near[near < executions[at[j]]]
        members = near[region_members(goals[near], low[j], high[j], box_high)]
        if members.size != n_attempts[j]:
            raise EvalInputError(f"region {j} of the run claims {n_attempts[j]} attempts but "
                                 f"{members.size} goals fall in it: its regions do not tile "
                                 "its goals as the progress models file them")
        out.append((float(interest[j]), competence[members[-window:]]))
    return out


def progress_null_ratio(unit: dict, window: int, n_permutations: int = N_PERMUTATIONS,
                        seed: int = 0) -> float:
    """Mean region progress over the mean progress of its competences permuted (NaN: none).

    Parameters
    ----------
    unit : dict
        A progress model's run.
    window : int
        The model's progress window (even).
    n_permutations : int
        Random orders per region window.
    seed : int
        Seeds the permutations (the same seed, the same ratio).
    """
    return window_figures(region_windows(unit, window), n_permutations, seed)[0]


def window_figures(windows: list[tuple[float, np.ndarray]], n_permutations: int = N_PERMUTATIONS,
                   seed: int = 0) -> tuple[float, float]:
    """``(progress / permuted progress, mean competence SD in a window (m))`` of the windows.

    The SD (ddof 1) sets the scale of the progress measure's noise: the
    standard error of a difference of two half-window means is about
    ``SD * sqrt(4 / window)``. NaN for both when there is no window.
    """
    if not windows:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    comps = np.array([w[1] for w in windows])
    half = comps.shape[1] // 2
    shown = np.array([w[0] for w in windows])
    permuted = rng.permuted(np.repeat(comps[:, None, :], n_permutations, axis=1), axis=2)
    null = np.abs(permuted[..., half:].mean(axis=2) - permuted[..., :half].mean(axis=2))
    mean_null = float(np.mean(null))
    ratio = float(np.mean(shown)) / mean_null if mean_null > 0 else math.nan
    return ratio, float(np.mean(np.std(comps, axis=1, ddof=1)))


def model_window(unit: dict) -> int | None:
    """The progress window of a progress model's run (its parameter or the default); else None."""
    from babbling.explore.interest.learning_progress import WINDOW

    config = unit["meta"]["config"]
    if config["interest"] not in PROGRESS_MODELS:
        return None
    params = dict(tuple(p) for p in config.get("interest_params", ()))
    return int(params.get("window", WINDOW))


def run_diagnostics(unit: dict) -> dict[str, float]:
    """Every per-run figure of the module (NaN where it does not apply)."""
    from babbling.explore.coverage import occupied_voxels

    window = model_window(unit)
    ratio, sd_m = (math.nan, math.nan) if window is None else window_figures(
        region_windows(unit, window), seed=int(unit["meta"]["seed"]))
    gaps = target_gaps_m(unit)
    return {"seen_share": seen_share(unit), "goal_cell_cv": goal_cell_cv(unit),
            "outcome_cell_cv": outcome_cell_cv(unit),
            "target_gap_mm": 1000.0 * float(np.mean(gaps)),
            "gap_error_rho": gap_error_rho(unit), "voxels_per_seen": voxels_per_seen(unit),
            "coverage_coarse": float(occupied_voxels(np.asarray(unit["outcome_m"]),
                                                     COARSE_VOXEL_M)),
            "progress_null_ratio": ratio, "window_sd_mm": 1000.0 * sd_m}


#: The per-run figures, in table order: key -> column heading.
FIGURES = {"seen_share": "attempts seen", "goal_cell_cv": "goal cell CV",
           "outcome_cell_cv": "outcome cell CV",
           "target_gap_mm": "target to nearest outcome (mm)",
           "gap_error_rho": "rho(gap, reach error)",
           "voxels_per_seen": "1 cm voxels per seen outcome",
           "coverage_coarse": "5 cm voxels",
           "progress_null_ratio": "progress / permuted progress",
           "window_sd_mm": "competence SD in a window (mm)"}


def per_run(units: dict) -> dict:
    """:func:`run_diagnostics` of every unit, by the same keys."""
    return {key: run_diagnostics(unit) for key, unit in units.items()}


def diagnostics(runs: dict, bodies, strategies, seeds) -> list[dict]:
    """Per (body, strategy): each figure's mean over seeds with its 95% CI, and the ratio's test.

    Parameters
    ----------
    runs : dict
        ``{(body, strategy, seed): run_diagnostics(unit)}`` (:func:`per_run`).

    Returns
    -------
    list of dict
        Keys ``body, strategy``, per figure ``<key>`` (mean; NaN where it does
        not apply), ``<key>_ci_low``, ``<key>_ci_high`` (NaN with one seed),
        ``ratio_t, ratio_p`` (the ratio's test; None for other models or when
        not testable) and ``sentence`` (the test's; empty for other models).
    """
    rows = []
    for body in bodies:
        for strategy in strategies:
            per = [runs[(body, strategy, s)] for s in seeds]
            row: dict = {"body": body, "strategy": strategy}
            for key in FIGURES:
                values = np.array([d[key] for d in per])
                mean = SeedMean.of(values) if np.isfinite(values).all() else None
                row[key] = math.nan if mean is None else mean.mean
                row[f"{key}_ci_low"] = math.nan if mean is None or not mean.has_ci else mean.ci_low
                row[f"{key}_ci_high"] = (math.nan if mean is None or not mean.has_ci
                                         else mean.ci_high)
            row.update(ratio_t=None, ratio_p=None, sentence="")
            ratios = np.array([d["progress_null_ratio"] for d in per])
            if strategy in PROGRESS_MODELS:
                if len(seeds) >= 2 and np.isfinite(ratios).all() and np.ptp(ratios) > 0:
                    test = PairedTTest.of(ratios, np.ones_like(ratios))
                    row["ratio_t"], row["ratio_p"] = test.t, test.p
                row["sentence"] = ratio_sentence(row, len(seeds))
            rows.append(row)
    return rows


#: The figures tested between learning progress and each baseline (as the curves' measures
#: of :mod:`.explore_summary`): key -> (name, unit, lower is better).
TESTED_FIGURES = {"seen_pct": ("share of attempts seen over the run", "%", False),
                  "target_gap_mm": ("mean distance from a target to the nearest outcome", "mm",
                                    True),
                  "coverage_coarse": ("coverage in 5 cm voxels", "voxels", False)}


def _figure_values(runs: dict, body: str, strategy: str, seeds, key: str) -> np.ndarray:
    if key == "seen_pct":
        return np.array([100.0 * runs[(body, strategy, s)]["seen_share"] for s in seeds])
    return np.array([runs[(body, strategy, s)][key] for s in seeds])


def figure_tests(runs: dict, bodies, strategies, seeds) -> list[dict]:
    """Paired tests of learning progress against each baseline on :data:`TESTED_FIGURES`.

    Rows as :func:`eval.experiments.explore_summary.tests`' (a sentence each).
    """
    return explore_summary.tests(runs, bodies, strategies, seeds, TESTED_FIGURES,
                                 _figure_values)


def ratio_sentence(row: dict, n_seeds: int, alpha: float = ALPHA) -> str:
    """What the ratio's one-sample test showed, and nothing more."""
    who = f"On {row['body']}, the regions of {row['strategy']}"
    ratio = row["progress_null_ratio"]
    value = (f"ratio {ratio:.2f}" if math.isfinite(ratio) else "no ratio: no region held a "
             "full window") + f", mean over {n_seeds} seed(s)"
    if row["ratio_p"] is None:
        return (f"{who}: the progress against its permutations ({value}) could not be tested "
                "(a t-test needs at least 2 seeds with a ratio each and some spread).")
    stats = f"one-sample t-test against 1 over the seeds, t = {row['ratio_t']:.2f}, " \
            f"p = {format_p(row['ratio_p'], alpha)}"
    if row["ratio_p"] >= alpha:
        return (f"{who} show progress not significantly different from that of the same "
                f"competences in random order ({value}; {stats} >= {alpha:g}).")
    how = "more" if row["progress_null_ratio"] > 1 else "less"
    return (f"{who} show {how} progress than the same competences in random order "
            f"({value}; {stats} < {alpha:g}).")


__all__ = ["ALPHA", "COARSE_VOXEL_M", "FIGURES", "GOAL_CELLS", "N_PERMUTATIONS",
           "PROGRESS_MODELS", "TESTED_FIGURES", "diagnostics", "figure_tests", "gap_error_rho",
           "goal_cell_cv", "model_window", "outcome_cell_cv", "per_run", "progress_null_ratio",
           "ratio_sentence", "region_members", "region_windows", "run_diagnostics",
           "seen_share", "target_gaps_m", "voxels_per_seen", "window_figures"]
