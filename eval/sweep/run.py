"""Running a sweep: the grid's cells that are not in the store yet, on an engine, in chunks.

:func:`run_sweep` plans the tasks (:func:`plan_chunks`: neighbours that share
a training session go together), hands them to the engine and writes each
row to the store as it comes back, so an interrupted sweep resumes where it
stopped. It holds the store's lock while it runs; alone on the store, it
first removes the temporaries a killed run left (:func:`eval.sweep.contents.cleaned`).
Cells whose files are damaged are run again; what it removes, repairs or
passes over is said once, as a :class:`~eval.sweep.contents.StoreWarning`.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from eval.progress import Progress, status
from eval.sweep.cell import run_cells, session_key
from eval.sweep.contents import StoreWarning, cleaned, described, scan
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
        The results folder (created if missing). Temporaries of killed runs
        are removed and damaged cell files of the grid replaced; entries
        that are not the store's are left (each said in a
        :class:`~eval.sweep.contents.StoreWarning`).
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
    store.create()
    engine = JoblibEngine(1) if engine is None else engine
    cells = grid.cells()
    with cleaned(store.path) as n_removed:
        contents = scan(store.path)
        _say_what_is_wrong(store, contents, n_removed)
        done = contents.cells
        todo = [c for c in cells if c.key not in done]
        n_skipped = len(cells) - len(todo)
        status(f"sweep: {len(cells)} cells, {n_skipped} already in {store.path}, {len(todo)} "
               f"to run ({engine.describe()})", enabled=progress)
        n_run = 0
        if todo:
            with engine, Progress(len(todo), "sweep", enabled=progress) as bar:
                chunks = plan_chunks(todo, engine.concurrency)
                for rows in engine.map_unordered(run_cells, chunks):
                    for row in rows:
                        store.write(row)
                        n_run += 1
                        bar.update()
                        if on_cell is not None:
                            on_cell(row)
    return SweepResult(tuple(c.key for c in cells), n_skipped, n_run,
                       time.perf_counter() - t0, store)


def _say_what_is_wrong(store: ResultsStore, contents, n_removed: int) -> None:
    """One :class:`StoreWarning` for each kind of trouble the store had."""
    where = str(store.path)
    if n_removed:
        warnings.warn(StoreWarning(f"removed {n_removed} stale temporary file(s) of an "
                                   f"interrupted sweep from the store {where!r}"), stacklevel=3)
    if contents.damaged:
        warnings.warn(StoreWarning(
            f"{len(contents.damaged)} damaged cell file(s) in the store {where!r}, run again "
            f"(and replaced) if they are in this grid: {described(contents.damaged)}"),
            stacklevel=3)
    if contents.junk:
        warnings.warn(StoreWarning(
            f"the store {where!r} holds {len(contents.junk)} entries that are not its own, "
            f"left as they are: {described(contents.junk)}"), stacklevel=3)
