"""Worker processes that end with the process that started them.

The local workers of a command (joblib's loky processes of ``reproduce``,
``sensitivity`` and ``sweep``, a Dask ``LocalCluster``'s worker processes)
are children of the command's process. If that process is
killed (``kill -9``, the out-of-memory killer), nothing tells them: loky's
workers finish their task and wait for the next, Dask's retry their lost
scheduler, for tens of seconds. So each local worker runs a daemon thread
(:func:`watch_parent`, started by its first task) that polls
:func:`os.getppid` every :data:`POLL_S` seconds and ends the worker
(``os._exit``) as soon as its parent is no longer the process that started
it: an orphan is adopted by another process (init or a sub-reaper), which
changes its parent's pid at once, even while the dead parent is a zombie.

Why not ``prctl(PR_SET_PDEATHSIG)``: it is Linux only, and fires when the
*thread* that started the worker ends, not its process; loky starts
workers from whichever thread submits the tasks, and keeps them between
calls, so a worker could be killed while its process lives on. A polling
thread needs nothing of the platform and runs between the cells' compiled
kernels (they hold the GIL for milliseconds at most).

Remote Dask workers are not watched: they belong to their cluster, not to a
command.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable

#: How often a worker checks its parent, seconds.
POLL_S = 0.2
#: Exit status of a worker ended because its parent died.
ORPHAN_EXIT = 70

_watching: int | None = None
_lock = threading.Lock()


def _watch(parent_pid: int) -> None:
    event = threading.Event()
    while not event.wait(POLL_S):
        if os.getppid() != parent_pid:
            os._exit(ORPHAN_EXIT)


def watch_parent(parent_pid: int) -> bool:
    """End this process as soon as its parent is no longer ``parent_pid`` (a daemon thread).

    Idempotent: one thread per process. Returns whether this process is
    watched (False when ``parent_pid`` is this process itself: the tasks run
    in the sweep's own process).
    """
    global _watching
    if parent_pid == os.getpid():
        return False
    with _lock:
        if _watching != parent_pid:
            if os.getppid() != parent_pid:  # the parent died before the first task came
                os._exit(ORPHAN_EXIT)
            threading.Thread(target=_watch, args=(parent_pid,), name="nao-pointing-parent-watch",
                             daemon=True).start()
            _watching = parent_pid
    return True


def watched(fn: Callable, parent_pid: int, item: object) -> object:
    """``fn(item)`` in a worker that ends with ``parent_pid`` (:func:`watch_parent`)."""
    watch_parent(parent_pid)
    return fn(item)


__all__ = ["ORPHAN_EXIT", "POLL_S", "watch_parent", "watched"]
