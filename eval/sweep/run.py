"""Running a sweep: the grid's cells that are not in the store yet, on an engine, in chunks.

:func:`run_sweep` plans the tasks (:func:`plan_chunks`: neighbours that share
a training session go together), hands them to the engine and writes each
row to the store as it comes back, so an interrupted sweep resumes where it
stopped.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from eval.progress import Progress, status
from eval.sweep.cell import run_cells, session_key
from eval.sweep.engine import DaskEngine, JoblibEngine
from eval.sweep.grid import Cell, SweepGrid
from eval.sweep.store import ResultsStore

#: Most cells per task (see :func:`plan_chunks`).
MAX_CHUNK = 8


@dataclass(frozen=True)
class SweepResult:
    """What a sweep did.

    Attributes
    ----------
    keys : tuple of str
        Keys of every cell of the grid, in the grid's order.
    n_skipped : int
        Cells found in the store at the start.
    n_run : int
        Cells run and written by this call.
    elapsed_s : float
        Wall-clock time of the run, the engine's start-up included.
    store : ResultsStore
    """

    keys: tuple[str, ...]
    n_skipped: int
    n_run: int
    elapsed_s: float
    store: ResultsStore

    @property
    def complete(self) -> bool:
        """Whether every cell of the grid is in the store."""
        return self.n_skipped + self.n_run == len(self.keys)


def plan_chunks(cells: list[Cell], n_workers: int) -> list[list[Cell]]:
    """Split cells (in grid order) into tasks of neighbours that share a training session.

    A task holds at most :data:`MAX_CHUNK` cells, and fewer when that leaves
    under four tasks per worker, so the workers stay evenly busy to the end
    while each session is babbled once and the per-task overhead is shared.
    """
    size = max(1, min(MAX_CHUNK, math.ceil(len(cells) / (4 * max(n_workers, 1)))))
    chunks: list[list[Cell]] = []
    for cell in cells:
        last = chunks[-1] if chunks else None
        if last and len(last) < size and session_key(last[-1]) == session_key(cell):
            last.append(cell)
        else:
            chunks.append([cell])
    return chunks


def run_sweep(
    grid: SweepGrid,
    store: str | Path | ResultsStore,
    *,
    engine: JoblibEngine | DaskEngine | None = None,
    progress: bool = True,
    on_cell: Callable[[dict], None] | None = None,
) -> SweepResult:
    """Run the cells of ``grid`` that are not in ``store`` yet, writing each as it finishes.

    Parameters
    ----------
    grid : SweepGrid
    store : str, Path or ResultsStore
        The results folder (created if missing).
    engine : JoblibEngine or DaskEngine, optional
        Where the cells run (default: this process).
    progress : bool
        Draw a progress bar with an ETA on stderr.
    on_cell : callable, optional
        Called with each row after it is written (e.g. to stop early).

    Returns
    -------
    SweepResult

    Raises
    ------
    CellError
        If a cell fails; the cells written before it stay in the store (the
        cells run in the same task, :func:`plan_chunks`, are not written).
    """
    t0 = time.perf_counter()
    store = store if isinstance(store, ResultsStore) else ResultsStore(store)
    engine = JoblibEngine(1) if engine is None else engine
    cells = grid.cells()
    done = store.keys()
    todo = [c for c in cells if c.key not in done]
    n_skipped = len(cells) - len(todo)
    status(f"sweep: {len(cells)} cells, {n_skipped} already in {store.path}, {len(todo)} to run "
           f"({engine.describe()})", enabled=progress)
    n_run = 0
    if todo:
        with engine, Progress(len(todo), "sweep", enabled=progress) as bar:
            for rows in engine.map_unordered(run_cells, plan_chunks(todo, engine.concurrency)):
                for row in rows:
                    store.write(row)
                    n_run += 1
                    bar.update()
                    if on_cell is not None:
                        on_cell(row)
    return SweepResult(tuple(c.key for c in cells), n_skipped, n_run,
                       time.perf_counter() - t0, store)
