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
import queue
import threading
from collections import deque
from collections.abc import Callable, Iterable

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


#: The thread-count variables a worker is started with (as joblib's loky backend does).
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
               "VECLIB_MAXIMUM_THREADS", "NUMBA_NUM_THREADS", "NUMEXPR_NUM_THREADS")
#: Seconds an idle worker waits for the next call before it ends (joblib's default).
IDLE_TIMEOUT_S = 300


def share_tasks(fn: Callable, items: Iterable, n_jobs: int, *,
                own: int | None = None, first: int = 0,
                on_result: Callable | None = None) -> list:
    """``[fn(item) for item in items]`` over this process and ``n_jobs - 1`` loky workers.

    One queue of tasks, in order: whoever is free (this process between its
    own tasks, or a worker, fed as soon as its last task returns) takes the
    next. This process is one of the ``n_jobs``: it pays no start-up, and
    what it computes is not pickled. ``own``, if given, is the index of an
    item this process runs itself (not a worker), as soon as the items
    before it have been taken. The ``first`` items all finish before any
    later one starts (a worker free early waits). Each worker is given
    ``cpu_count // n_jobs`` threads (:data:`THREAD_VARS`) and ends with this
    process (:func:`watched`).

    Parameters
    ----------
    fn : callable
        Picklable (a module-level function); ``fn(item)`` for every item.
    items : iterable
        Picklable items.
    n_jobs : int
        Processes, this one included; 1 runs everything here, in order.
    on_result : callable, optional
        Called in this process with ``(item, result)`` as each result
        arrives (progress), between this process's own tasks.

    Returns
    -------
    list
        The results, in the order of ``items``.
    """
    items = list(items)
    if n_jobs <= 1 or len(items) <= 1:
        out = []
        for item in items:
            out.append(fn(item))
            if on_result is not None:
                on_result(item, out[-1])
        return out
    # a pool of its own, shut down at the end: not the reusable one that joblib.Parallel
    # shares process-wide (whose workers other users may have ended or reconfigured)
    from joblib.externals.loky import ProcessPoolExecutor

    threads = str(max(1, (os.cpu_count() or 1) // n_jobs))
    executor = ProcessPoolExecutor(max_workers=n_jobs - 1, timeout=IDLE_TIMEOUT_S,
                                   env={name: threads for name in THREAD_VARS})
    todo = deque(range(len(items)))
    mine = own
    if mine is not None:
        todo.remove(mine)
    arrived: queue.Queue = queue.Queue()
    # reentrant: a task that has already ended when feed() attaches its callback runs done()
    # at once, in feed()'s thread, which holds the lock
    lock = threading.RLock()
    state = {"idle": n_jobs - 1, "unfinished": first, "stop": False}
    me = os.getpid()

    def may_start(k: int) -> bool:
        return k < first or state["unfinished"] == 0

    def feed() -> None:  # tasks for the free workers (called under the lock)
        while state["idle"] and todo and may_start(todo[0]) and not state["stop"]:
            k = todo.popleft()
            state["idle"] -= 1
            executor.submit(watched, fn, me, items[k]).add_done_callback(
                lambda future, k=k: done(k, future))

    def finished(k: int) -> None:  # called under the lock
        state["unfinished"] -= k < first
        feed()

    def done(k: int, future) -> None:  # in the executor's thread
        try:
            with lock:
                state["idle"] += 1
                finished(k)
        except BaseException as error:  # a submit refused (a broken pool): raised in drain()
            arrived.put((-1, error))
        arrived.put((k, future))

    def take_own() -> int | None:  # the next task of this process, None when there is none
        nonlocal mine
        while True:
            with lock:
                if mine is not None and (not todo or todo[0] > mine) and may_start(mine):
                    k, mine = mine, None
                    return k
                if todo and may_start(todo[0]) and (mine is None or todo[0] < mine):
                    return todo.popleft()
                if not todo and mine is None:
                    return None
            drain(block=True)  # the first items run in the workers: wait for one

    results: dict[int, object] = {}

    def collect(k: int, result: object) -> None:
        results[k] = result
        if on_result is not None:
            on_result(items[k], result)

    def drain(block: bool) -> None:
        while True:
            try:
                k, future = arrived.get(block=block)
            except queue.Empty:
                return
            if k < 0:
                raise future  # the pool refused a task (an exception in done())
            collect(k, future.result())  # a worker's exception is raised here
            if block:
                return

    try:
        with lock:
            feed()
        while (k := take_own()) is not None:
            collect(k, fn(items[k]))
            with lock:
                finished(k)
            drain(block=False)
        while len(results) < len(items):
            drain(block=True)
    finally:
        with lock:
            state["stop"] = True
        # on an error the workers still running are ended, not waited for
        executor.shutdown(wait=len(results) == len(items), kill_workers=len(results) < len(items))
    return [results[k] for k in range(len(items))]


__all__ = ["IDLE_TIMEOUT_S", "ORPHAN_EXIT", "POLL_S", "THREAD_VARS", "share_tasks",
           "watch_parent", "watched"]
