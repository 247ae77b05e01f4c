"""What a sweep would take: the plan's memory, the workers' maps, the store's disk.

Measured on this project's machine (Linux, CPython 3.11; ``docs/sweep.md``):

- the plan (the cells, their keys, the tasks) takes about 0.55 KiB a cell:
  :data:`PLAN_BYTES_PER_CELL` rounds it up to 1 KiB, so the soft bound of
  :func:`eval.bounds.check_memory` (1 GiB) is about a million cells;
- a cell's training peaks at about 3 copies of the Hebbian links
  (``n_units**2`` float64 each), :func:`cell_bytes`, in every worker at once;
- a worker process holds about 320 MiB before its first cell
  (:data:`WORKER_BYTES`, bound by the machine's memory only);
- a cell file is about 12 KB on disk (:data:`CELL_FILE_BYTES`).
"""

from __future__ import annotations

import math
import os
import shutil
from pathlib import Path

from eval.bounds import check_memory, format_bytes
from eval.errors import EvalInputError
from som import MapSize

#: Memory of the plan per cell, bytes (measured 0.55 KiB; rounded up).
PLAN_BYTES_PER_CELL = 1024
#: Memory of an idle worker process, bytes (measured 310-330 MiB).
WORKER_BYTES = 352 * 1024 * 1024
#: Disk space of one cell file, bytes (measured 11.7 KiB; rounded up).
CELL_FILE_BYTES = 12 * 1024
#: Peak copies of the n_units x n_units float64 links while a cell trains (measured 3.0).
_LINK_COPIES = 3


def cell_bytes(map_label: str) -> int:
    """Peak memory of one cell with maps of ``map_label`` (``"ROWSxCOLS"``), bytes."""
    n_units = MapSize.parse(map_label).n_units
    return _LINK_COPIES * 8 * n_units * n_units


def check_plan(n_cells: int, what: str, *, force: bool, force_flag: str = "--force") -> None:
    """Refuse a plan of ``n_cells`` cells past the memory bounds (``--force``: the soft one).

    Parameters
    ----------
    n_cells : int
        Cells of the grid (an upper bound is fine).
    what : str
        The request as the user gave it, e.g. ``"--seeds 0-99999999 (x 2 grid points)"``.
    """
    check_memory(f"{what}: a plan of {n_cells:,} cells", n_cells * PLAN_BYTES_PER_CELL,
                 force=force, force_flag=force_flag)


def check_workers(n_workers: int, maps: tuple[str, ...], engine: str = "", *, force: bool,
                  force_flag: str = "--force") -> None:
    """Refuse ``n_workers`` workers whose largest maps (or themselves) do not fit.

    The maps' peak (:func:`cell_bytes` of the largest, in every worker at
    once) is held to the soft bound; the workers with it to the machine's
    memory, with or without ``force``. ``engine`` is the flag that asked for
    the workers (e.g. ``"--jobs 4"``), for the message.
    """
    largest = max(maps, key=lambda m: MapSize.parse(m).n_units)
    peak = cell_bytes(largest)
    where = f" in each of {n_workers} workers ({engine})" if n_workers > 1 else ""
    check_memory(f"a {largest} map pair{where}", n_workers * peak, force=force,
                 force_flag=force_flag)
    check_memory(f"{n_workers} worker process{'es' if n_workers > 1 else ''} with "
                 f"{largest} maps{f' ({engine})' if engine else ''}",
                 n_workers * (WORKER_BYTES + peak), force=True)


def check_disk(n_cells: int, folder: str | Path, *, force: bool, force_flag: str = "--force",
               flag: str = "--store") -> None:
    """Refuse to write ``n_cells`` cell files where the disk has no room for them.

    Raises
    ------
    EvalInputError
        Unless ``force``, if the free space of the disk holding ``folder``
        (or its nearest existing ancestor) is below the files' estimate.
    """
    absolute = Path(os.path.abspath(folder))
    path = next(p for p in (absolute, *absolute.parents) if p.exists())
    need = n_cells * CELL_FILE_BYTES
    free = shutil.disk_usage(path).free
    if need > free and not force:
        raise EvalInputError(
            f"{flag} {str(folder)!r}: {n_cells:,} cell files need about {format_bytes(need)}, "
            f"the disk has {format_bytes(free)} free; ask for fewer cells, or pass {force_flag} "
            "to run until it is full")


def plan_text(n_cells: int, n_todo: int, concurrency: int) -> str:
    """``"~1.2 MiB of disk, 30 s to 3 min of compute on 2 workers"``: a dry run's estimate.

    A cell takes 30-170 ms on this project's machine (``docs/sweep.md``).
    """
    low, high = (n_todo * s / max(concurrency, 1) for s in (0.03, 0.17))

    def span(seconds: float) -> str:
        for unit, size in (("d", 86400), ("h", 3600), ("min", 60)):
            if seconds >= size:
                return f"{seconds / size:.2g} {unit}"
        return f"{math.ceil(seconds)} s"

    spans = span(low) if span(low) == span(high) else f"{span(low)} to {span(high)}"
    return (f"about {format_bytes(n_cells * PLAN_BYTES_PER_CELL)} of memory to plan, "
            f"{format_bytes(n_todo * CELL_FILE_BYTES)} of disk and {spans} "
            f"on {concurrency} worker{'s' if concurrency != 1 else ''} to run")


__all__ = ["CELL_FILE_BYTES", "PLAN_BYTES_PER_CELL", "WORKER_BYTES",
           "cell_bytes", "check_disk", "check_plan", "check_workers", "plan_text"]
