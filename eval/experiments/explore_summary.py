"""The exploration comparison over seeds: curves with 95% CIs, and paired tests at the end.

Per run, a checkpoint's **reach error** is the mean over the evaluation
targets of the run's reach error (mm; undefined while the sensorimotor model
has no sample for some target), its **coverage** the occupied 1 cm voxels.
Per (body, strategy, checkpoint) the curve is the mean over seeds with its
95% t interval (:class:`~eval.experiments.stats.SeedMean`; defined where
every seed is). At the final checkpoint, learning progress is compared with
each baseline on both measures by a two-sided paired t-test over the seeds
(:class:`~eval.experiments.stats.PairedTTest`; the same seed runs every
strategy); the sentence of each test says only what it showed
(:func:`sentence`).
"""

from __future__ import annotations

import math

import numpy as np

from eval.experiments.stats import PairedTTest, SeedMean

#: The strategy tested against the baselines, and the baselines.
TESTED, BASELINES = "learning_progress", ("random_motor", "random_goal")
#: The significance level of the tests (as the claims', eval.experiments.claims.RULES).
ALPHA = 0.05
#: The measures: key -> (name, unit, lower is better).
MEASURES = {"reach_error_mm": ("reach error", "mm", True),
            "coverage_voxels": ("coverage", "voxels", False)}


def run_curves(unit: dict) -> dict[str, np.ndarray]:
    """A run's curves: ``executions`` (k,), ``reach_error_mm`` (k,), ``coverage_voxels`` (k,).

    ``reach_error_mm`` is NaN at a checkpoint where some target has no answer yet.
    """
    err = np.asarray(unit["reach_error_m"], dtype=np.float64)
    ok = np.isfinite(err).all(axis=1)
    mean_mm = np.full(len(err), np.nan)
    mean_mm[ok] = 1000.0 * np.array([math.fsum(row) / len(row) for row in err[ok].tolist()])
    return {"executions": np.asarray(unit["executions"], dtype=np.int64),
            "reach_error_mm": mean_mm,
            "coverage_voxels": np.asarray(unit["coverage_voxels"], dtype=np.float64)}


def _seed_mean(values: np.ndarray) -> SeedMean | None:
    return SeedMean.of(values) if np.isfinite(values).all() else None


def curves(units: dict, bodies, strategies, seeds) -> list[dict]:
    """One row per (body, strategy, checkpoint, measure): the mean over seeds and its CI.

    Parameters
    ----------
    units : dict
        ``{(body, strategy, seed): unit arrays}``
        (:func:`eval.experiments.explore.load_comparison`).

    Returns
    -------
    list of dict
        Keys ``body, strategy, measure, checkpoint, executions, mean, ci_low,
        ci_high, n_seeds`` (``mean`` NaN where a seed has no value; the CI
        NaN with one seed).
    """
    rows = []
    for body in bodies:
        for strategy in strategies:
            per_seed = [run_curves(units[(body, strategy, s)]) for s in seeds]
            executions = per_seed[0]["executions"]
            for measure in MEASURES:
                values = np.array([c[measure] for c in per_seed])  # (n_seeds, k)
                for k, n_exec in enumerate(executions):
                    m = _seed_mean(values[:, k])
                    rows.append({
                        "body": body, "strategy": strategy, "measure": measure,
                        "checkpoint": k, "executions": int(n_exec),
                        "mean": math.nan if m is None else m.mean,
                        "ci_low": math.nan if m is None or not m.has_ci else m.ci_low,
                        "ci_high": math.nan if m is None or not m.has_ci else m.ci_high,
                        "n_seeds": len(seeds)})
    return rows


def final_values(units: dict, body: str, strategy: str, seeds, measure: str) -> np.ndarray:
    """Per seed, ``measure`` at the final checkpoint, shape (n_seeds,)."""
    return np.array([run_curves(units[(body, strategy, s)])[measure][-1] for s in seeds])


def tests(units: dict, bodies, strategies, seeds, measures: dict | None = None,
          values=final_values) -> list[dict]:
    """The paired tests of :data:`TESTED` against each baseline run, per body and measure.

    ``measures`` (default :data:`MEASURES`) names the measures as ``key -> (name,
    unit, lower is better)``; ``values(units, body, strategy, seeds, key)`` gives
    one value per seed (default :func:`final_values`).

    Returns
    -------
    list of dict
        Keys ``body, tested, baseline, measure, n_seeds, tested_mean,
        baseline_mean, difference`` (tested - baseline, over seeds), ``t, df,
        p`` (None where not testable: fewer than 2 seeds, a value missing, or
        no spread) and ``sentence``.
    """
    measures = MEASURES if measures is None else measures
    rows = []
    if TESTED not in strategies:
        return rows
    for body in bodies:
        for baseline in (b for b in BASELINES if b in strategies):
            for measure in measures:
                a = values(units, body, TESTED, seeds, measure)
                b = values(units, body, baseline, seeds, measure)
                row = {"body": body, "tested": TESTED, "baseline": baseline,
                       "measure": measure, "n_seeds": len(seeds),
                       "tested_mean": float(np.mean(a)), "baseline_mean": float(np.mean(b)),
                       "difference": float(np.mean(a - b)), "t": None, "df": None, "p": None}
                d = a - b
                if len(seeds) >= 2 and np.isfinite(d).all() and float(np.ptp(d)) > 0.0:
                    test = PairedTTest.of(a, b)
                    row.update(t=test.t, df=test.df, p=test.p)
                row["sentence"] = sentence(row, measures=measures)
                rows.append(row)
    return rows


def sentence(row: dict, alpha: float = ALPHA, measures: dict | None = None) -> str:
    """What one test showed, and nothing more (no cause, no claim beyond the seeds run)."""
    name, unit, lower_better = (MEASURES if measures is None else measures)[row["measure"]]
    who = f"On {row['body']}, {row['tested']} against {row['baseline']}"
    values = (f"{_num(row['tested_mean'])} vs {_num(row['baseline_mean'])} {unit}, mean over "
              f"{row['n_seeds']} seed(s)")
    if row["p"] is None:
        return (f"{who}: the final {name} ({values}) could not be tested (a paired t-test "
                "needs at least 2 seeds with a value each and some spread in the differences).")
    if row["p"] >= alpha:
        p = format_p(row["p"], alpha)
        return (f"{who}: no significant difference in the final {name} ({values}; paired "
                f"t-test over the seeds, t = {row['t']:.2f}, p = {p} >= {alpha:g}).")
    better = (row["difference"] < 0) == lower_better
    how = ("lower" if row["difference"] < 0 else "higher")
    verdict = "better" if better else "worse"
    return (f"{who}: the final {name} is {how} ({verdict}) with {row['tested']} ({values}; "
            f"paired t-test over the seeds, t = {row['t']:.2f}, p = {format_p(row['p'], alpha)} "
            f"< {alpha:g}).")


def format_p(p: float, alpha: float = ALPHA) -> str:
    """``p`` to two significant digits, or more while fewer would print ``alpha`` itself."""
    for digits in range(2, 8):
        text = f"{p:.{digits}g}"
        if float(text) != alpha or p == alpha:
            return text
    return text


def _num(v: float) -> str:
    return "n/a" if not math.isfinite(v) else f"{v:.1f}"


def region_series(unit: dict) -> dict[str, np.ndarray]:
    """A run's regions over time: per checkpoint their count and each region's interest.

    Returns
    -------
    dict
        ``executions`` (k,), ``n_regions`` (k,), and per region listed
        ``region_executions`` (m,), ``region_interest`` (m,).
    """
    executions = np.asarray(unit["executions"], dtype=np.int64)
    at = np.asarray(unit["region_checkpoint"], dtype=np.int64)
    return {"executions": executions,
            "n_regions": np.bincount(at, minlength=len(executions))[:len(executions)],
            "region_executions": executions[at],
            "region_interest": np.asarray(unit["region_interest"], dtype=np.float64)}


def final_regions(unit: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The final checkpoint's regions: ``low_m``, ``high_m`` (m, 3), m; ``interest`` (m,)."""
    last = len(unit["executions"]) - 1
    pick = np.asarray(unit["region_checkpoint"]) == last
    return (np.asarray(unit["region_low_m"])[pick], np.asarray(unit["region_high_m"])[pick],
            np.asarray(unit["region_interest"])[pick])


__all__ = ["ALPHA", "BASELINES", "MEASURES", "TESTED", "curves", "final_regions", "format_p",
           "final_values", "region_series", "run_curves", "sentence", "tests"]
