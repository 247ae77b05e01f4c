"""eval.workers.share_tasks (one queue over this process and loky workers) and the warm-up parts."""

from __future__ import annotations

import os
import sys

import cloudpickle  # joblib's own dependency, the pickler of its loky workers
import pytest
from numba.core.dispatcher import Dispatcher

from eval.bench._reproduce_run import quick_config
from eval.experiments.seed_run import run_seed
from eval.experiments.warm_up import PARTS, warm_up
from eval.workers import share_tasks

# the workers unpickle this module's functions: by value, since pytest imports it under a
# name (--import-mode=importlib) that a worker cannot import
cloudpickle.register_pickle_by_value(sys.modules[__name__])


def _square_and_pid(x: int) -> tuple[int, int]:
    if x < 0:
        raise ValueError(f"negative item {x}")
    return x * x, os.getpid()


def test_results_in_order_over_this_process_and_a_worker():
    seen = []
    out = share_tasks(_square_and_pid, range(12), 2, own=3,
                      on_result=lambda item, result: seen.append(item))
    assert [r[0] for r in out] == [x * x for x in range(12)]
    assert out[3][1] == os.getpid()  # the own item ran here
    assert {pid for _, pid in out} - {os.getpid()}  # and some in a worker
    assert sorted(seen) == list(range(12))


def _stamp(item: tuple) -> tuple[float, float]:
    import time

    t0 = time.monotonic()
    time.sleep(item[1])
    return t0, time.monotonic()


def test_the_first_items_finish_before_the_others_start():
    items = [("a", 0.3), ("b", 0.0), ("c", 0.0), ("d", 0.0), ("e", 0.0)]
    out = share_tasks(_stamp, items, 2, own=3, first=2)
    assert min(t0 for t0, _ in out[2:]) >= max(t1 for _, t1 in out[:2])


def test_one_job_runs_here_in_order():
    seen = []
    out = share_tasks(_square_and_pid, [2, 1, 3], 1, on_result=lambda i, r: seen.append(i))
    assert out == [(4, os.getpid()), (1, os.getpid()), (9, os.getpid())] and seen == [2, 1, 3]


def test_a_failing_task_raises_here():
    with pytest.raises(ValueError, match="negative item -5"):
        share_tasks(_square_and_pid, [1, 2, 3, -5, 4, 5], 2, own=0)


def _overloads() -> dict[str, int]:
    """Signatures held by every numba kernel of the packages (compiled or loaded from the cache)."""
    out = {}
    for name, module in list(sys.modules.items()):
        if name.split(".")[0] in ("babbling", "nao_kin", "som"):
            for attr, value in vars(module).items():
                if isinstance(value, Dispatcher):
                    out[f"{name}.{attr}"] = len(value.overloads)
    return out


def test_the_warm_up_parts_cover_a_seeds_kernels():
    """After every part, a seed of the same config needs no kernel signature more."""
    cfg = quick_config()
    assert [warm_up(part, cfg) for part in PARTS] == list(PARTS)
    before = _overloads()
    run_seed(cfg, 0)
    after = _overloads()
    assert sum(before.values()) >= 8
    assert {k: n for k, n in after.items() if n != before.get(k, 0)} == {}


def test_a_task_ended_before_its_callback_is_attached(monkeypatch):
    """The executor hands back futures already done: their callbacks run at once, in the
    feeding thread, under its lock (this hung share_tasks once)."""
    import threading

    from joblib.externals import loky

    real = loky.ProcessPoolExecutor

    class Finished:  # a pool whose futures have ended when submit returns
        def __init__(self, **kwargs):
            self.executor = real(**kwargs)

        def submit(self, *args):
            future = self.executor.submit(*args)
            future.exception()  # waits for the end
            return future

        def shutdown(self, **kwargs):
            self.executor.shutdown(**kwargs)

    monkeypatch.setattr(loky, "ProcessPoolExecutor", Finished)
    out = {}
    runner = threading.Thread(
        target=lambda: out.setdefault("r", share_tasks(_square_and_pid, list(range(20)), 2)),
        daemon=True)
    runner.start()
    runner.join(120)
    assert not runner.is_alive(), "share_tasks hung"
    assert [r for r, _ in out["r"]] == [k * k for k in range(20)]


def test_joblib_parallel_works_after_share_tasks():
    """share_tasks' pool is its own: joblib's reusable one is left as joblib expects it."""
    from joblib import Parallel, delayed

    share_tasks(_square_and_pid, [1, 2, 3], 2)
    assert Parallel(n_jobs=2, backend="loky")(delayed(abs)(x) for x in (-1, -2)) == [1, 2]


def test_a_refused_task_raises_here_not_hangs(monkeypatch):
    """A pool that refuses a later task (e.g. broken by a task that failed to unpickle in a
    worker) raises in this process instead of leaving it waiting (this hung CI once)."""
    import threading

    from joblib.externals import loky
    from joblib.externals.loky.process_executor import BrokenProcessPool

    real = loky.ProcessPoolExecutor

    class Refusing:  # takes the first task, refuses the others
        def __init__(self, **kwargs):
            self.executor, self.n = real(**kwargs), 0

        def submit(self, *args):
            self.n += 1
            if self.n > 1:
                raise BrokenProcessPool("refused")
            return self.executor.submit(*args)

        def shutdown(self, **kwargs):
            self.executor.shutdown(**kwargs)

    monkeypatch.setattr(loky, "ProcessPoolExecutor", Refusing)
    out = {}

    def run():
        try:
            # the worker's quick first task ends while this process sleeps on the second
            share_tasks(_stamp, [("a", 0.0), ("b", 0.5), ("c", 0.5), ("d", 0.5)], 2)
        except BrokenProcessPool as error:
            out["error"] = error

    runner = threading.Thread(target=run, daemon=True)
    runner.start()
    runner.join(120)
    assert not runner.is_alive(), "share_tasks hung"
    assert "refused" in str(out.get("error"))
