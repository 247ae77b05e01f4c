"""One timed run of ``reproduce``, stage by stage, in a fresh process (``python -m`` this module).

Run as ``python -m eval.bench._reproduce_run --seeds 0 --jobs 1 --out DIR [--quick]``;
prints one JSON object on stdout (:func:`timed_run`'s). The process is
fresh so that the ``imports`` stage is what a new command pays; the numba
cache is whatever ``NUMBA_CACHE_DIR`` says (the bench gives a new empty one
for a cold run).

The stages are timed on the real code path (:func:`eval.experiments.reproduce.reproduce`):
while it runs, the functions each stage calls are wrapped by a clock
(:class:`StageClock`) in the modules that call them, and numba's compile
events (``numba:compile``: a compilation, or on a warm cache the loading
of a compiled kernel) are recorded. A stage's time is its wall time less
the compilation that happened in it; compilation is its own stage. With
several jobs the seeds run in this process and in worker processes, which
the clock does not reach: their stages are one, the seeds' wall time (less
this process's compilation, which stays its own stage).
"""

from __future__ import annotations

import time

T_START_S = time.perf_counter()

import argparse  # noqa: E402
import contextlib  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
from collections import defaultdict  # noqa: E402

#: The stages, in the order of the job (names as the bench prints them).
STAGES = ("imports", "numba compilation", "babbling", "training", "evaluation",
          "pointing experiment", "seeds in workers", "figures", "writing", "other")
#: Where each stage's functions are called: stage -> (module, attribute) pairs.
TIMED = {
    "babbling": (("eval.experiments.seed_run", "babble"),),
    "training": (("eval.experiments.table1", "train_pair"),),
    "evaluation": (("eval.experiments.table1", "model_errors"),
                   ("eval.experiments.table1", "ik_errors")),
    "pointing experiment": (("eval.experiments.seed_run", "run_pointing"),
                            ("eval.experiments.seed_run", "pointing_means")),
    "seeds in workers": (("eval.experiments.reproduce", "run_seeds"),),
    "figures": (("eval.experiments.reproduce_report", "draw_figures"),),
    "writing": (("eval.experiments.reproduce", "write_report"),),
}


def quick_config():
    """A tiny configuration that still runs every stage (for ``run(quick=True)``)."""
    from babbling.person import PersonConfig
    from eval.experiments.reproduce import ReproduceConfig

    return ReproduceConfig(seeds=0, train_minutes=1.0, test_minutes=0.5, maps="3x3,4x4",
                           n_iterations=200, person=PersonConfig(duration_s=5.0, n_frames=20))


def _overlap_s(intervals: list, others: list) -> float:
    return sum(max(0.0, min(b, d) - max(a, c)) for a, b in intervals for c, d in others)


class StageClock:
    """Wall-time intervals per stage, from wrapped functions (outermost calls only).

    Times are ``time.time()``, the clock of numba's event recorder, so that
    the compile events can be matched to the stages they fall in.
    """

    def __init__(self) -> None:
        self.intervals: dict[str, list[tuple[float, float]]] = defaultdict(list)
        self._depth: dict[str, int] = defaultdict(int)

    def wrap(self, stage: str, fn):
        """``fn`` timed into ``stage`` (a call inside another call of the same stage is not)."""

        def timed(*args, **kwargs):
            self._depth[stage] += 1
            t0 = time.time()
            try:
                return fn(*args, **kwargs)
            finally:
                self._depth[stage] -= 1
                if self._depth[stage] == 0:
                    self.intervals[stage].append((t0, time.time()))

        return timed

    @contextlib.contextmanager
    def installed(self):
        """Wrap every function of :data:`TIMED` in its calling module, for the ``with`` block."""
        import importlib

        saved = []
        try:
            for stage, places in TIMED.items():
                for module_name, attr in places:
                    module = importlib.import_module(module_name)
                    fn = getattr(module, attr)  # an AttributeError names a moved function
                    saved.append((module, attr, fn))
                    setattr(module, attr, self.wrap(stage, fn))
            yield self
        finally:
            for module, attr, fn in reversed(saved):
                setattr(module, attr, fn)

    def seconds(self, stage: str) -> float:
        return sum(b - a for a, b in self.intervals.get(stage, ()))


def compile_events(buffer: list) -> list[dict]:
    """The outermost ``numba:compile`` events: kernel, signature, start, end (s)."""
    from numba.core.event import EventStatus

    out, stack = [], []
    for ts, event in buffer:
        if event.status == EventStatus.START:
            stack.append((ts, event))
            continue
        t0, start = stack.pop()
        if stack:
            continue  # compiled inside an outer kernel's compilation: counted there
        data = start.data or {}
        dispatcher = data.get("dispatcher")
        py_func = getattr(dispatcher, "py_func", None)
        name = (f"{py_func.__module__}.{py_func.__qualname__}" if py_func is not None
                else str(dispatcher))
        out.append({"kernel": name, "signature": str(data.get("args", "")),
                    "t0": t0, "t1": ts, "seconds": ts - t0})
    return out


def timed_run(seeds: str, jobs: int, out: str, quick: bool) -> dict:
    """Run ``reproduce`` once and return its stage times (s), total, and compile events."""
    import importlib

    import joblib  # noqa: F401  (imported by the run over seeds)
    from numba.core.event import install_recorder

    from eval.cli.reproduce import freeze_imports  # (and what the command imports)
    from eval.report import figures

    # the module (eval.experiments exports its function under the same name)
    rep = importlib.import_module("eval.experiments.reproduce")
    figures.new_figure((1, 1))  # matplotlib.figure and its Agg canvas imported
    freeze_imports()  # as the command does after its imports
    t_imports = time.perf_counter()
    cfg = quick_config() if quick else rep.ReproduceConfig(seeds=seeds)
    clock = StageClock()
    with install_recorder("numba:compile") as recorder, clock.installed():
        t0 = time.time()
        rep.reproduce(cfg, out, progress=False, jobs=jobs, force=True)
        t1 = time.time()
    events = compile_events(recorder.buffer)
    spans = [(e["t0"], e["t1"]) for e in events]
    stages = {"imports": t_imports - T_START_S,
              "numba compilation": sum(e["seconds"] for e in events)}
    workers = rep.resolve_jobs(jobs, len(cfg.seeds)) > 1
    for stage in ("babbling", "training", "evaluation", "pointing experiment"):
        stages[stage] = 0.0
        if not workers:  # with workers, this process's stages run beside theirs: one stage
            stages[stage] = clock.seconds(stage) - _overlap_s(clock.intervals[stage], spans)
    in_seeds = clock.seconds("seeds in workers")
    stages["seeds in workers"] = 0.0
    if workers:
        stages["seeds in workers"] = in_seeds - _overlap_s(clock.intervals["seeds in workers"],
                                                           spans)
    stages["figures"] = clock.seconds("figures")
    stages["writing"] = clock.seconds("writing") - stages["figures"]
    stages["other"] = (t1 - t0) - sum(v for k, v in stages.items() if k != "imports")
    return {"seeds": seeds if not quick else "0 (quick config)", "jobs": jobs,
            "stages_s": {k: stages[k] for k in STAGES},
            "total_s": t_imports - T_START_S + (t1 - t0),
            "n_seeds": len(cfg.seeds),
            "compiled": [{k: e[k] for k in ("kernel", "signature", "seconds")}
                         for e in events]}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m eval.bench._reproduce_run")
    parser.add_argument("--seeds", default="0")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--out", required=True)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    print(json.dumps(timed_run(args.seeds, args.jobs, args.out, args.quick)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
