"""Table 1 over seeds: every cell's mean over seeds with its CI, and the pooled mean and SD.

Each seed gives a whole Table 1 (:func:`eval.experiments.table1.run_table1`,
its own sessions and models). A cell of the table over seeds, one per
``(map, sample, fraction)`` (:attr:`Table1Row.key`), holds for each metric:

- the mean over seeds of the per-seed means, with its 95% confidence
  interval (t over seeds, :class:`~eval.experiments.stats.SeedMean`; none,
  "not applicable", with one seed): how precisely the runs pin the cell;
- the pooled per-sample mean and SD (every seed's test samples together):
  the paper's form, "mean ± SD" over samples.

``table1.csv`` holds the cells (:data:`CSV_COLUMNS`), ``table1_seeds.csv``
every seed's rows (:data:`SEEDS_CSV_COLUMNS`).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass

import numpy as np

from eval.errors import EvalInputError
from eval.experiments.metrics import METRICS
from eval.experiments.stats import SeedMean, Summary
from eval.experiments.table1 import CSV_COLUMNS as ROW_COLUMNS
from eval.experiments.table1 import FIRST, RowPlace, Table1Row

#: The columns of ``table1.csv``: per metric the mean over seeds with its CI and the pooled
#: per-sample mean and SD; then the paper's mean and SD.
CSV_COLUMNS = (
    ["map", "sample", "fraction", "n_seeds", "n_train_per_seed_mean", "n_test_pooled"]
    + [f"{m}_{s}" for m in METRICS
       for s in ("seed_mean", "seed_sd", "seed_ci95_low", "seed_ci95_high",
                 "pooled_mean", "pooled_sd")]
    + ["ci95_method", "paper_mm_mean", "paper_mm_sd"]
)
#: The columns of ``table1_seeds.csv``: the seed, then a Table 1 row's.
SEEDS_CSV_COLUMNS = ["seed", *ROW_COLUMNS]


@dataclass(frozen=True)
class Table1Cell(RowPlace):
    """One row of Table 1 over seeds.

    Attributes
    ----------
    map, sample, fraction, baseline, paper
        As the rows' (:class:`~eval.experiments.table1.Table1Row`; the IK's
        ``fraction`` None).
    n_seeds : int
    n_train_per_seed_mean : float
        Training detections, mean over seeds (0 for the IK).
    n_test_pooled : int
        Test targets of all seeds together (the pooled samples).
    seed_means : dict of str -> SeedMean or None
        Per metric, the mean over seeds of the per-seed means (None where the
        metric is undefined: the IK's quantization).
    pooled : dict of str -> Summary or None
        Per metric, the mean and SD over every seed's test samples.
    per_seed : dict of str -> ndarray or None
        Per metric, the per-seed means, shape (n_seeds,), seeds in order.
    """

    map: str
    sample: str
    fraction: float | None
    baseline: str | None
    paper: tuple[float, float] | None
    n_seeds: int
    n_train_per_seed_mean: float
    n_test_pooled: int
    seed_means: dict
    pooled: dict
    per_seed: dict

    def to_record(self) -> dict:
        """The ``table1.csv`` row (NaN where a value is not defined or not applicable)."""
        rec: dict = {**self.place_record(), "n_seeds": self.n_seeds,
                     "n_train_per_seed_mean": self.n_train_per_seed_mean,
                     "n_test_pooled": self.n_test_pooled}
        method = ""
        for m in METRICS:
            s, p = self.seed_means[m], self.pooled[m]
            values = ((s.mean, s.sd, s.ci_low, s.ci_high) if s is not None else (None,) * 4)
            for suffix, v in zip(("seed_mean", "seed_sd", "seed_ci95_low", "seed_ci95_high"),
                                 values, strict=True):
                rec[f"{m}_{suffix}"] = math.nan if v is None else v
            rec[f"{m}_pooled_mean"] = math.nan if p is None else p.mean
            rec[f"{m}_pooled_sd"] = math.nan if p is None else p.sd
            method = method or ("" if s is None else s.ci_method)
        rec["ci95_method"] = method
        rec["paper_mm_mean"], rec["paper_mm_sd"] = self.paper or (math.nan, math.nan)
        return rec

    def to_json(self) -> dict:
        """The cell for summary.json (None where not defined)."""
        return {"map": self.map, "sample": self.sample, "fraction": self.fraction,
                "name": self.name, "n_seeds": self.n_seeds,
                "n_train_per_seed_mean": self.n_train_per_seed_mean,
                "n_test_pooled": self.n_test_pooled,
                "seed_mean": {m: None if s is None else s.to_dict()
                              for m, s in self.seed_means.items()},
                "pooled": {m: None if p is None else p.to_dict() for m, p in self.pooled.items()},
                "paper_mm": None if self.paper is None else list(self.paper)}


def aggregate(per_seed: list[list[Table1Row]]) -> list[Table1Cell]:
    """Table 1 over seeds from every seed's rows (seeds in order, the same keys in each).

    Raises
    ------
    EvalInputError
        If there is no seed or two seeds' tables have different rows.
    """
    if not per_seed:
        raise EvalInputError("Table 1 over seeds needs at least one seed's rows")
    keys = [r.key for r in per_seed[0]]
    for rows in per_seed[1:]:
        if [r.key for r in rows] != keys:
            raise EvalInputError("every seed's Table 1 must have the same rows")
    cells = []
    for k, first in enumerate(per_seed[0]):
        rows = [seed_rows[k] for seed_rows in per_seed]
        seed_means, pooled, means = {}, {}, {}
        for m in METRICS:
            if first.metrics[m] is None:
                seed_means[m] = pooled[m] = means[m] = None
                continue
            means[m] = np.array([r.metrics[m].mean for r in rows])
            seed_means[m] = SeedMean.of(means[m])
            pooled[m] = Summary.of(np.concatenate([getattr(r.errors, m) for r in rows]))
        cells.append(Table1Cell(
            first.map, first.sample, first.fraction, first.baseline, first.paper, len(rows),
            math.fsum(r.n_train for r in rows) / len(rows), sum(r.n_test for r in rows),
            seed_means, pooled, means))
    return cells


def _format(value: object) -> object:
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.6g}"
    return value


def _csv(columns: list[str], records: list[dict]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for rec in records:
        writer.writerow({k: _format(v) for k, v in rec.items()})
    return buf.getvalue()


def cells_csv(cells: list[Table1Cell]) -> str:
    """``table1.csv``: the cells with :data:`CSV_COLUMNS` (undefined cells left empty)."""
    return _csv(CSV_COLUMNS, [c.to_record() for c in cells])


def seeds_csv(seeds: list[int], per_seed: list[list[Table1Row]]) -> str:
    """``table1_seeds.csv``: every seed's rows with :data:`SEEDS_CSV_COLUMNS`."""
    return _csv(SEEDS_CSV_COLUMNS, [{"seed": seed, **r.to_record()}
                                    for seed, rows in zip(seeds, per_seed, strict=True)
                                    for r in rows])


def find(cells: list[Table1Cell], label: str, fraction: float, sample: str = FIRST
         ) -> Table1Cell:
    """The cell of map ``label`` on ``fraction`` of the session taken as ``sample``."""
    for c in cells:
        if c.map == label and c.fraction == fraction and c.sample == sample:
            return c
    raise EvalInputError(f"Table 1 has no cell {label} {sample} {fraction:g}")


__all__ = ["CSV_COLUMNS", "SEEDS_CSV_COLUMNS", "Table1Cell", "aggregate", "cells_csv", "find",
           "seeds_csv"]
