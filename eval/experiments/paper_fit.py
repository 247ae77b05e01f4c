"""The fit of the ``paper-fit`` preset: babbling settings that make Table 1 match the paper.

A grid search (:func:`fit_paper`) over at most three preset fields, each
over a physically plausible range (:data:`FIT_GRID`: the babbling joint
speed and the workspace scale, which move Table 1 most, and the end spread,
which moves the 5x5 map more than the 15x15; see ``docs/sensitivity.md``).
Every grid point runs Table 1 on the fit seeds (:data:`FIT_SEEDS`,
100-104); its objective is the largest relative deviation of the six cells'
mean quantization error from the paper's mean (:func:`objective`, ties
broken by the sum of squares). The best point is then judged, and only
judged, on other seeds (:data:`JUDGE_SEEDS`, 0-9): each cell's mean within
:data:`TOLERANCE` (15%) of the paper's.

The result, with its provenance (seeds, objective, grid, every point's
objective, the judgement), is what :func:`write_fit` writes to
:data:`~eval.experiments.presets.PAPER_FIT_FILE`, which
:func:`~eval.experiments.presets.get_preset` reads (``nao-pointing
sensitivity --fit``).
"""

from __future__ import annotations

import itertools
import math
from datetime import datetime, timezone
from pathlib import Path

import eval.experiments.paper as paper
from eval.errors import EvalInputError
from eval.experiments import defaults
from eval.experiments.presets import BOUNDS, DEFAULT, PAPER_FIT_FILE, PAPER_FIT_VERSION
from eval.experiments.sensitivity import Protocol, run_presets, seed_list, summarize
from eval.io import write_json
from nao_kin.files import package_version

#: The seeds the fit runs on, and the seeds it is judged on (disjoint).
FIT_SEEDS = defaults.FIT_SEEDS
JUDGE_SEEDS = defaults.JUDGE_SEEDS
#: A cell matches when its mean is within this share of the paper's mean.
TOLERANCE = 0.15
#: The measure fitted: Table 1's (the paper's quantization error).
MEASURE = "quantization_mm"
#: The fitted fields and their grids, each over a physically plausible range. Speed:
#: 0.1-0.3 rad/s, a slow babble (the default is 0.5; the motors allow about 7), where the
#: sensitivity runs put the paper's 1% cells. Workspace: 1-1.6 times the body's babbling
#: ranges about their centres (clipped to the joint limits, which the largest scales reach).
#: End spread: 0.1 (the default) to 0.7 (the hold phase's, no annealing of the spread).
FIT_GRID: dict[str, tuple[float, ...]] = {
    "max_speed_rad_s": (0.1, 0.15, 0.2, 0.3),
    "workspace_scale": (1.0, 1.2, 1.4, 1.6),
    "sigma_end": (0.1, 0.2, 0.35, 0.5, 0.7),
}
#: At most this many fields are fitted.
MAX_FIELDS = 3


def paper_target() -> dict[tuple[str, float], float]:
    """The paper's Table 1 means, keyed ``(map label, fraction)`` (mm)."""
    return {(size.label, fraction): mean for (size, fraction), (mean, _) in paper.TABLE1.items()}


def relative_errors(rows: list[dict], target: dict) -> dict[tuple[str, float], float]:
    """Each cell's ``mean / target - 1`` of :data:`MEASURE` (``rows``: :func:`summarize`'s)."""
    means = {(r["map"], r["fraction"]): r[f"{MEASURE}_mean"] for r in rows}
    missing = sorted(set(target) - set(means))
    if missing:
        raise EvalInputError(f"the fit's target names cells the runs lack: {missing}")
    return {k: means[k] / target[k] - 1.0 for k in target}


def objective(rows: list[dict], target: dict) -> tuple[float, float]:
    """``(largest |relative error|, sum of squared relative errors)`` over the target's cells."""
    rel = relative_errors(rows, target).values()
    return max(abs(r) for r in rel), math.fsum(r * r for r in rel)


def check_grid(grid: dict) -> dict[str, tuple[float, ...]]:
    """The grid with each field's values validated (known, within :data:`BOUNDS`, sorted).

    Raises
    ------
    EvalInputError
        On an empty grid, more than :data:`MAX_FIELDS` fields, unknown or
        switch fields, or values out of bounds.
    """
    if not grid or len(grid) > MAX_FIELDS:
        raise EvalInputError(f"the fit takes 1 to {MAX_FIELDS} fields, got {sorted(grid)}")
    out = {}
    for name, values in grid.items():
        if name not in BOUNDS:
            raise EvalInputError(f"cannot fit {name!r}; numeric preset fields: {list(BOUNDS)}")
        low, high = BOUNDS[name]
        values = tuple(sorted({float(v) for v in values}))
        if not values or values[0] < low or values[-1] > high:
            raise EvalInputError(f"fit grid {name}: values {values} must lie in "
                                 f"[{low:g}, {high:g}]")
        out[name] = values
    return out


def _judge(rows: list[dict], target: dict, tolerance: float) -> dict:
    rel = relative_errors(rows, target)
    cells = []
    for r in rows:
        key = (r["map"], r["fraction"])
        if key in target:
            cells.append({"map": key[0], "fraction": key[1], "n_seeds": r["n_seeds"],
                          "mean": r[f"{MEASURE}_mean"], "ci_low": r[f"{MEASURE}_ci_low"],
                          "ci_high": r[f"{MEASURE}_ci_high"], "paper": target[key],
                          "relative_error": rel[key], "within": abs(rel[key]) <= tolerance})
    return {"cells": cells, "max_abs_relative_error": max(abs(v) for v in rel.values()),
            "passes": all(c["within"] for c in cells)}


def fit_paper(grid: dict | None = None, *, fit_seeds: object = FIT_SEEDS,
              judge_seeds: object = JUDGE_SEEDS, protocol: Protocol | None = None,
              target: dict | None = None, tolerance: float = TOLERANCE, n_jobs: int = 1,
              progress: bool = True) -> dict:
    """Grid-search the preset fields of ``grid`` to match ``target`` on the fit seeds; judge.

    Parameters
    ----------
    grid : dict, optional
        Field -> values (default :data:`FIT_GRID`); the other fields stay at
        the default preset.
    fit_seeds, judge_seeds : seeds
        Any spelling of :func:`~eval.experiments.sensitivity.seed_list`;
        they must not overlap.
    protocol : Protocol, optional
        Default: the paper's (:class:`~eval.experiments.sensitivity.Protocol`).
    target : dict, optional
        ``(map label, fraction) -> mean`` (default the paper's, :func:`paper_target`).
    tolerance : float
        The judgement's bound on each cell's relative error.
    n_jobs : int
    progress : bool

    Returns
    -------
    dict
        The fit file's content: ``version``, ``values`` (the fitted fields),
        ``rationale`` and ``provenance`` (seeds, objective, grid, every
        point's objective, the judgement on ``judge_seeds``).
    """
    grid = check_grid(FIT_GRID if grid is None else grid)
    protocol = Protocol() if protocol is None else protocol
    fit_seeds, judge_seeds = seed_list(fit_seeds, "fit seeds"), seed_list(judge_seeds,
                                                                          "judge seeds")
    if set(fit_seeds) & set(judge_seeds):
        raise EvalInputError(f"the fit seeds {fit_seeds} and the judge seeds {judge_seeds} "
                             "overlap; the fit must not see the seeds it is judged on")
    target = paper_target() if target is None else dict(target)
    names = list(grid)
    points = [dict(zip(names, combo, strict=True)) for combo in itertools.product(*grid.values())]
    presets = [DEFAULT.replace(**p) for p in points]
    runs = run_presets(presets, fit_seeds, protocol, n_jobs=n_jobs, progress=progress,
                       label="fit")
    scored = [(objective(summarize(cells), target), i) for i, cells in enumerate(runs)]
    (best_max, best_ss), best = min(scored)
    values = points[best]
    judged = run_presets([presets[best]], judge_seeds, protocol, n_jobs=n_jobs,
                         progress=progress, label="judge")[0]
    judgement = _judge(summarize(judged), target, tolerance)
    rationale = {name: f"fitted by `nao-pointing sensitivity --fit`: the grid point of "
                       f"{names} whose Table 1 quantization means on seeds "
                       f"{fit_seeds[0]}-{fit_seeds[-1]} deviate least from the paper's"
                 for name in names}
    return {
        "version": PAPER_FIT_VERSION,
        "values": values,
        "rationale": rationale,
        "provenance": {
            "procedure": "grid search (eval.experiments.paper_fit.fit_paper)",
            "objective": f"largest |mean/paper - 1| of {MEASURE} over the six Table 1 "
                         "cells (ties: sum of squares), means over the fit seeds",
            "fit_seeds": list(fit_seeds), "judge_seeds": list(judge_seeds),
            "grid": {k: list(v) for k, v in grid.items()},
            "bounds": {k: list(BOUNDS[k]) for k in names},
            "protocol": protocol.to_dict(), "target": [[k[0], k[1], v] for k, v in
                                                       target.items()],
            "best": {"max_abs_relative_error": best_max, "sum_squares": best_ss},
            "points": [{**points[i], "max_abs_relative_error": m, "sum_squares": s}
                       for (m, s), i in sorted(scored, key=lambda x: x[1])],
            "judged": {"tolerance": tolerance, **judgement},
            "package_version": package_version(),
            "finished_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        },
    }


def write_fit(result: dict, path: str | Path = PAPER_FIT_FILE) -> Path:
    """Write :func:`fit_paper`'s result where the preset reads it (atomically)."""
    return write_json(Path(path), result)


__all__ = ["FIT_GRID", "FIT_SEEDS", "JUDGE_SEEDS", "MAX_FIELDS", "MEASURE", "TOLERANCE",
           "check_grid", "fit_paper", "objective", "paper_target", "relative_errors",
           "write_fit"]
