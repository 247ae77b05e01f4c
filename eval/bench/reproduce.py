"""``reproduce`` stage by stage: one seed and the default, warm and cold; 2 workers against 1.

Each run is a fresh process (:mod:`eval.bench._reproduce_run`) timing the
stages of the real job (imports, numba compilation, babbling, training,
evaluation, pointing experiment, figures, writing), so that a regression
shows where it is. Warm runs use the numba cache as it is (filled first by
an untimed run); cold runs a new empty ``NUMBA_CACHE_DIR``. The cold
one-seed run also gives the compile time per kernel (numba's
``numba:compile`` events; a kernel's time includes the kernels it compiles
in turn). The obvious alternative: the default run on one worker against
two; and each total against the issue's goal.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from eval.bench._core import BenchRow

NAME = "reproduce"
#: The issue's goals, seconds (warm: numba cache filled; cold: empty).
GOAL_ONE_SEED_S = 2.0
GOAL_DEFAULT_S = 8.0
GOAL_COLD_S = 25.0
GOAL_RATIO = 1.7
#: Kernels listed in the table (all are in ``--json``).
TOP_KERNELS = 8


def _repo_root() -> str:
    import eval

    return str(Path(eval.__file__).resolve().parents[1])


def timed_run(seeds: str, jobs: int, *, cold: bool = False, quick: bool = False) -> dict:
    """One ``reproduce`` in a fresh process: its stages (s), its total and process wall (s).

    ``cold``: a new empty numba cache (``NUMBA_CACHE_DIR``), removed afterwards.
    """
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (_repo_root(), env.get("PYTHONPATH")) if p)
    with tempfile.TemporaryDirectory(prefix="bench-reproduce-") as tmp:
        if cold:
            env["NUMBA_CACHE_DIR"] = str(Path(tmp) / "numba-cache")
        cmd = [sys.executable, "-m", "eval.bench._reproduce_run", "--seeds", seeds,
               "--jobs", str(jobs), "--out", str(Path(tmp) / "report")]
        t0 = time.perf_counter()
        done = subprocess.run(cmd + (["--quick"] if quick else []), env=env,
                              capture_output=True, text=True, check=False)
        wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"the timed reproduce run failed ({' '.join(cmd)}):\n"
                           f"{done.stderr[-3000:]}")
    out = json.loads(done.stdout.strip().splitlines()[-1])
    out["process_wall_s"] = wall
    out["cold"] = cold
    return out


def kernel_times(run: dict, top: int | None = None) -> list[dict]:
    """The run's compiled kernels, slowest first, signatures of a kernel summed."""
    by: dict[str, dict] = {}
    for e in run["compiled"]:
        k = by.setdefault(e["kernel"], {"kernel": e["kernel"], "seconds": 0.0, "signatures": 0})
        k["seconds"] += e["seconds"]
        k["signatures"] += 1
    out = sorted(by.values(), key=lambda k: -k["seconds"])
    return out if top is None else out[:top]


def stage_table(runs: dict[str, dict]) -> str:
    """The stages (rows) of each run (columns), seconds; the total and the goal beneath."""
    from eval.bench._reproduce_run import STAGES

    names = list(runs)
    header = ["stage (s)", *names]
    lines = [header]
    for stage in STAGES:
        lines.append([stage, *(f"{runs[n]['stages_s'][stage]:.2f}" for n in names)])
    lines.append(["total (process wall)", *(f"{runs[n]['process_wall_s']:.2f}" for n in names)])
    lines.append(["goal", *(runs[n].get("goal", "") for n in names)])
    widths = [max(len(row[i]) for row in lines) for i in range(len(header))]
    text = ["  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in
                      enumerate(zip(row, widths, strict=True))) for row in lines]
    text.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(text)


def kernel_table(kernels: list[dict]) -> str:
    """The slowest kernels to compile, one a line."""
    return "\n".join(f"  {k['seconds']:6.2f} s  {k['signatures']} sig.  {k['kernel']}"
                     for k in kernels)


def run(quick: bool = False) -> list[BenchRow]:
    """Time the runs; ``quick``: one tiny warm one-seed run (every stage, a few seconds)."""
    if quick:
        runs = {"1 seed, warm (quick config)": timed_run("0", 1, quick=True)}
        one = cold = runs["1 seed, warm (quick config)"]
        default2 = default1 = None
    else:
        timed_run("0", 1)  # fills the numba cache if it is empty: the warm runs are warm
        one = timed_run("0", 1)
        cold = timed_run("0", 1, cold=True)
        default2 = timed_run("0-9", 2)
        default1 = timed_run("0-9", 1)
        default_cold = timed_run("0-9", 2, cold=True)
        one["goal"] = f"<= {GOAL_ONE_SEED_S:g} s"
        default2["goal"] = f"<= {GOAL_DEFAULT_S:g} s"
        default_cold["goal"] = f"<= {GOAL_COLD_S:g} s"
        runs = {"1 seed, warm": one, "1 seed, cold": cold,
                "default, warm, 2 workers": default2, "default, warm, 1 worker": default1,
                "default, cold, 2 workers": default_cold}
    kernels = kernel_times(cold)
    notes = ("reproduce, stage by stage (fresh process each; numba compilation is the "
             "compiling only, cache loading counts in the stage that loads):\n"
             + stage_table(runs)
             + f"\n\nslowest kernels to compile, cold cache ({len(cold['compiled'])} "
             f"signatures, {sum(k['seconds'] for k in kernels):.2f} s in all; a kernel's "
             "time includes the kernels it compiles):\n" + kernel_table(kernels[:TOP_KERNELS]))
    extra = {"runs": runs, "kernels_cold": kernels}
    t_one = one["process_wall_s"]
    rows = [BenchRow(
        name="reproduce, 1 seed, warm", unit="runs", ours="nao-pointing reproduce path",
        ours_per_s=1.0 / t_one, baseline=f"the goal, {GOAL_ONE_SEED_S:g} s",
        baseline_per_s=1.0 / GOAL_ONE_SEED_S, goal=f"<= {GOAL_ONE_SEED_S:g} s",
        goal_met=bool(t_one <= GOAL_ONE_SEED_S and not quick), extra=extra, notes=notes)]
    if default2 is not None:
        t2, t1 = default2["process_wall_s"], default1["process_wall_s"]
        t_cold = runs["default, cold, 2 workers"]["process_wall_s"]
        rows.append(BenchRow(
            name="reproduce, default (10 seeds)", unit="runs", ours="2 workers (loky)",
            ours_per_s=1.0 / t2, baseline="1 worker", baseline_per_s=1.0 / t1,
            goal=f">= {GOAL_RATIO}x, warm <= {GOAL_DEFAULT_S:g} s, cold <= {GOAL_COLD_S:g} s",
            goal_met=bool(t1 / t2 >= GOAL_RATIO and t2 <= GOAL_DEFAULT_S
                          and t_cold <= GOAL_COLD_S),
            extra={"warm_2_workers_s": t2, "warm_1_worker_s": t1, "cold_2_workers_s": t_cold}))
    return rows
