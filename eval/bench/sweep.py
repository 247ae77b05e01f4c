"""A 100-cell sweep on a Dask LocalCluster: 2 workers against 1, on the same cells.

The grid is a learning-curve study at the paper's settings: map sizes 5x5 to
30x30, 1 to 40 babbling minutes, 5 seeds, 20,000 iterations, 10-minute test
sessions (100 cells). Each cluster is started and warmed up (model built,
compiled kernels loaded) before its sweeps are timed; each sweep writes a
fresh store; the best of the repeats counts. The cold figure is one whole
run on the 2-worker cluster, from starting the cluster to the last row
written, and the two engines' stores must hold the same numbers.
"""

from __future__ import annotations

import tempfile
import time

from eval.bench._core import BenchRow
from eval.sweep import DaskEngine, ResultsStore, SweepGrid, run_sweep
from eval.sweep_store import RUN_COLUMNS

NAME = "sweep"
GOAL_RATIO = 1.7
GOAL_COLD_S = 180.0


def bench_grid(quick: bool = False) -> SweepGrid:
    """The timed grid: 100 cells at the paper's settings (``quick``: 8 tiny cells)."""
    if quick:
        return SweepGrid(maps="3x3,4x4", minutes="0.5,1", seeds="0,1", iterations=2000,
                         test_minutes=0.5)
    return SweepGrid(maps="5x5,10x10,15x15,20x20,30x30", minutes="1,4,16,40", seeds="0-4")


def _sweeps(grid: SweepGrid, n_workers: int, repeat: int) -> tuple[float, float, object]:
    """Cold time of the first sweep, best warm time, and the numbers of the last store."""
    t0 = time.perf_counter()
    best, cold = float("inf"), float("nan")
    with DaskEngine(n_workers=n_workers) as engine:
        t_ready = time.perf_counter()
        for k in range(repeat):
            with tempfile.TemporaryDirectory(prefix="bench-sweep-") as folder:
                result = run_sweep(grid, folder, engine=engine, progress=False)
                numbers = ResultsStore(folder).read().drop_columns(list(RUN_COLUMNS))
            best = min(best, result.elapsed_s)
            if k == 0:
                cold = t_ready - t0 + result.elapsed_s
    return cold, best, numbers


def run(quick: bool = False) -> list[BenchRow]:
    """Time the grid on 1 and on 2 Dask workers."""
    grid = bench_grid(quick)
    repeat = 1 if quick else 2
    cold_1, t_1, numbers_1 = _sweeps(grid, 1, repeat)
    cold_2, t_2, numbers_2 = _sweeps(grid, 2, repeat)
    n = len(grid)
    ratio = t_1 / t_2
    return [
        BenchRow(
            name=f"sweep, {n} cells",
            unit="cells",
            ours="Dask LocalCluster, 2 workers",
            ours_per_s=n / t_2,
            baseline="1 worker, same cells",
            baseline_per_s=n / t_1,
            goal=f">= {GOAL_RATIO}x, cold run <= {GOAL_COLD_S:.0f} s",
            goal_met=bool(ratio >= GOAL_RATIO and cold_2 <= GOAL_COLD_S),
            extra={
                "n_cells": n,
                "warm_s_1_worker": t_1,
                "warm_s_2_workers": t_2,
                "cold_s_1_worker": cold_1,
                "cold_s_2_workers": cold_2,
                "repeats": repeat,
                "same_results": bool(numbers_1.equals(numbers_2)),
                "grid": grid.to_dict(),
            },
        )
    ]
