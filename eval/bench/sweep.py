"""A 100-cell sweep on Dask LocalClusters: 2 workers against 1, on the same cells.

The grid is a learning-curve study at the paper's settings: map sizes 5x5 to
30x30, 1 to 40 babbling minutes, 5 seeds, the paper's iterations, 10-minute test
sessions (100 cells). Both clusters are started and warmed up (model built,
compiled kernels loaded) before any timing; then their sweeps alternate
(1 worker, 2 workers, 1, 2, ...) so that both see the same background load,
each into a fresh store with the workers' session caches emptied, and the
best of the repeats counts. The cold figure is the first 2-worker run from
starting its cluster to the last row written. The stores of the two engines
must hold the same numbers.
"""

from __future__ import annotations

import contextlib
import tempfile
import time

from eval.bench._core import BenchRow
from eval.sweep import DaskEngine, ResultsStore, SweepGrid, run_sweep
from eval.sweep.cell import clear_caches
from eval.sweep.store import RUN_COLUMNS

NAME = "sweep"
GOAL_RATIO = 1.7
GOAL_COLD_S = 180.0


def bench_grid(quick: bool = False) -> SweepGrid:
    """The timed grid: 100 cells at the paper's settings (``quick``: 8 tiny cells)."""
    if quick:
        return SweepGrid(maps="3x3,4x4", minutes="0.5,1", seeds="0,1", iterations=2000,
                         test_minutes=0.5)
    return SweepGrid(maps="5x5,10x10,15x15,20x20,30x30", minutes="1,4,16,40", seeds="0-4")


def _timed_sweep(grid: SweepGrid, engine: DaskEngine):
    """Run the grid into a fresh store on a warm engine: (seconds, numbers table)."""
    engine.client.run(clear_caches)
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as folder:
        result = run_sweep(grid, folder, engine=engine, progress=False)
        numbers = ResultsStore(folder).read().drop_columns(list(RUN_COLUMNS))
    return result.elapsed_s, numbers


def run(quick: bool = False) -> list[BenchRow]:
    """Time the grid on 1 and on 2 Dask workers."""
    grid = bench_grid(quick)
    repeat = 1 if quick else 5
    times: dict[int, list[float]] = {1: [], 2: []}
    numbers = {}
    with contextlib.ExitStack() as stack:
        t0 = time.perf_counter()
        two = stack.enter_context(DaskEngine(n_workers=2))
        startup_s = time.perf_counter() - t0
        one = stack.enter_context(DaskEngine(n_workers=1))
        for _ in range(repeat):
            for n, engine in ((1, one), (2, two)):
                t, numbers[n] = _timed_sweep(grid, engine)
                times[n].append(t)
    t_1, t_2 = min(times[1]), min(times[2])
    cold_2 = startup_s + times[2][0]
    n = len(grid)
    ratio = t_1 / t_2
    return [BenchRow(
        name=f"sweep, {n} cells", unit="cells",
        ours="Dask LocalCluster, 2 workers", ours_per_s=n / t_2,
        baseline="1 worker, same cells", baseline_per_s=n / t_1,
        goal=f">= {GOAL_RATIO}x, cold run <= {GOAL_COLD_S:.0f} s",
        goal_met=bool(ratio >= GOAL_RATIO and cold_2 <= GOAL_COLD_S),
        extra={"n_cells": n, "seconds_1_worker": times[1], "seconds_2_workers": times[2],
               "cluster_start_and_warm_up_s": startup_s, "cold_s_2_workers": cold_2,
               "same_results": bool(numbers[1].equals(numbers[2])),
               "grid": {k: v for k, v in grid.to_dict().items() if v != [1.0]}},
    )]
