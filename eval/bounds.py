"""Resource bounds: what a run would take in memory, checked before it starts.

A command that is asked for a very large map, a very long session or a very
long seed range should say what it would take and refuse, not die half-way
with a ``MemoryError``. Each estimator of the commands (map pairs, sessions,
test sets, sweep plans) turns its inputs into bytes; :func:`check_memory`
compares them with two bounds:

- the **soft bound**, :data:`SOFT_BOUND_BYTES` (1 GiB): above it a run is
  refused unless the user passes ``--force`` (a 100x100 map pair, 1.5 GiB, is
  something one asks for on purpose);
- the **hard bound**, the machine's physical memory
  (:func:`physical_memory_bytes`): above it a run is refused even with
  ``--force``, since it could only end in a ``MemoryError`` or in swapping.

The estimators (formulae and numbers in docs/limits.md):

- :func:`map_pair_bytes`: two maps of ``R*C`` units (their weights, float64)
  and the Hebbian links of :class:`som.HebbianAssociation`, ``raw_links_``
  and ``links_``, each ``(R*C)**2`` float64, plus the per-iteration arrays
  of training (:data:`BYTES_PER_ITERATION`);
- :func:`session_bytes`: a babbling session of ``minutes`` at the frame rate:
  :data:`SESSION_COPIES` copies of one frame's columns (the frames, the draws
  and kinematics they are computed from, the table written or read);
- :func:`workers_bytes`: the seeds run at once (worker processes) times one
  seed's estimate plus a worker's own memory (:data:`WORKER_BASE_BYTES`).
"""

from __future__ import annotations

import math
import os

from eval.errors import EvalInputError

#: Above this estimate a run needs ``--force`` (1 GiB: a tenth of a small laptop's memory).
SOFT_BOUND_BYTES = 1 << 30

#: Bytes of one float64 value.
FLOAT_BYTES = 8
#: Training's arrays per online iteration: the sample draws (int64) of a map and of the
#: links, and a map's two schedule values (learning rate, spread; float64).
BYTES_PER_ITERATION = 32
#: Copies of a session's frame columns alive at once: the frames, the draws and
#: kinematics computed on the way, and the Parquet table (measured: 2.1 on the Nao).
SESSION_COPIES = 3
#: A worker process before its task: Python, numpy, numba and the kinematics imported
#: (measured: about 100 MiB resident for a joblib/loky worker).
WORKER_BASE_BYTES = 150 << 20
#: The frame rate of a session when its configuration does not say (babbling's default, Hz).
FRAME_RATE_HZ = 30.0

_UNITS = ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB")


def format_bytes(n_bytes: float) -> str:
    """``n_bytes`` in binary units with two significant digits or more: ``"7.3 TiB"``.

    >>> format_bytes(8e12), format_bytes(512), format_bytes(1536 * 1024)
    ('7.3 TiB', '512 B', '1.5 MiB')
    """
    value = float(n_bytes)
    for unit in _UNITS:
        if abs(value) < 1024.0 or unit == _UNITS[-1]:
            break
        value /= 1024.0
    if unit == "B":
        return f"{value:.0f} B"
    return f"{value:.1f} {unit}" if abs(value) < 100 else f"{value:.0f} {unit}"


def physical_memory_bytes() -> int | None:
    """The machine's physical memory in bytes, or None where the system does not say."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return None


def check_memory(what: str, n_bytes: float, *, force: bool = False,
                 force_flag: str | None = "--force") -> None:
    """Refuse a run whose memory estimate is past the soft (without ``force``) or hard bound.

    Parameters
    ----------
    what : str
        The thing estimated, as the user asked for it, starting with the flag
        (e.g. ``"--map 1000x1000: a 1000x1000 map pair"``); the message reads
        ``"{what} needs 7.3 TiB ..."``.
    n_bytes : float
        The estimate, in bytes.
    force : bool
        The user passed ``force_flag``: only the hard bound applies.
    force_flag : str or None
        The flag that lifts the soft bound, named in the message; None where
        the command has none (then the soft bound is hard).

    Raises
    ------
    EvalInputError
        One line: what, the estimate, the bound it passes and what to do.
    """
    physical = physical_memory_bytes()
    if physical is not None and n_bytes > physical:
        raise EvalInputError(
            f"{what} needs {format_bytes(n_bytes)} of memory, more than this machine's "
            f"{format_bytes(physical)}; ask for less")
    if n_bytes > SOFT_BOUND_BYTES and not force:
        lift = f", or pass {force_flag} to run it anyway" if force_flag else ""
        raise EvalInputError(
            f"{what} needs {format_bytes(n_bytes)} of memory, past the "
            f"{format_bytes(SOFT_BOUND_BYTES)} bound; ask for less{lift}")


def map_pair_bytes(rows: int, cols: int, n_in: int = 3, n_out: int = 4,
                   n_iterations: int = 0) -> int:
    """Memory of a trained pair of ``rows x cols`` maps with their Hebbian links, bytes.

    Parameters
    ----------
    rows, cols : int
        Both maps' size.
    n_in, n_out : int
        The input map's and the output map's dimensions (3 marker coordinates;
        the body's arm joints).
    n_iterations : int
        Online iterations (their draws and schedules, :data:`BYTES_PER_ITERATION` each).

    Returns
    -------
    int
        ``8 * (R*C * (n_in + n_out) + 2 * (R*C)**2) + 32 * n_iterations``.

    >>> format_bytes(map_pair_bytes(100, 100))
    '1.5 GiB'
    """
    units = int(rows) * int(cols)
    return (FLOAT_BYTES * (units * (int(n_in) + int(n_out)) + 2 * units * units)
            + BYTES_PER_ITERATION * int(n_iterations))


def frame_bytes(n_arm: int, n_head: int) -> int:
    """Bytes of one frame's columns (:class:`babbling.frames.Frames`) of a body.

    Time, depth (float64) and status (int8); commanded and measured arm
    joints; true and measured head joints; hand, true and estimated marker
    (3 each); the image point (2).
    """
    floats = 1 + 2 * int(n_arm) + 2 * int(n_head) + 3 * 3 + 2 + 1
    return FLOAT_BYTES * floats + 1


def session_bytes(minutes: float, n_arm: int, n_head: int,
                  frame_rate_hz: float = FRAME_RATE_HZ) -> int:
    """Memory of a babbling session of ``minutes`` of a body, bytes.

    ``SESSION_COPIES * frames * frame_bytes`` with ``frames = minutes * 60 *
    frame_rate_hz`` (at least one).

    >>> format_bytes(session_bytes(1440, 4, 2))
    '1.5 GiB'
    """
    frames = max(1, math.ceil(float(minutes) * 60.0 * float(frame_rate_hz)))
    return SESSION_COPIES * frames * frame_bytes(n_arm, n_head)


def workers_bytes(per_task_bytes: float, n_tasks: int | None, jobs: int | None) -> float:
    """Memory of ``n_tasks`` tasks (seeds) run by ``jobs`` worker processes, bytes.

    ``workers * (WORKER_BASE_BYTES + per_task_bytes)`` with ``workers =
    min(jobs, n_tasks)``: ``jobs`` None or -1 is every core, ``n_tasks``
    None is "more tasks than workers".
    """
    cores = os.cpu_count() or 1
    workers = cores if jobs is None or jobs < 0 else int(jobs)
    if n_tasks is not None:
        workers = min(workers, int(n_tasks))
    return float(WORKER_BASE_BYTES + per_task_bytes) * max(1, workers)


__all__ = ["BYTES_PER_ITERATION", "FLOAT_BYTES", "FRAME_RATE_HZ", "SESSION_COPIES",
           "SOFT_BOUND_BYTES", "WORKER_BASE_BYTES", "check_memory", "format_bytes", "frame_bytes",
           "map_pair_bytes",
           "physical_memory_bytes", "session_bytes", "workers_bytes"]
