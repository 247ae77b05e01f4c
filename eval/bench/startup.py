"""Start-up: ``nao-pointing --help`` in a new process beside the eager imports it avoids.

Ours: ``python -m eval.cli --help``, which builds the whole parser (every
sub-command) from light modules and imports no numpy, numba, Pinocchio,
pyarrow or matplotlib. The alternative: the same process made eager, every
public name of every package resolved (the imports ``--help`` cost before the
packages' exports were made lazy) before the parser is built. Each is a new
interpreter on this source tree; the best of the repeats counts.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from eval.bench._core import BenchRow

NAME = "startup"
#: The goal of ``nao-pointing --help``, seconds (issue 15).
GOAL_S = 0.3
#: The packages whose every export the eager alternative imports.
PACKAGES = ("nao_kin", "nao_kin.bodies", "babbling", "som", "eval.experiments", "eval.report",
            "eval.sweep")
HELP = ("-m", "eval.cli", "--help")
EAGER = ("-c", "import importlib, sys\n"
         f"for p in {PACKAGES!r}:\n"
         "    m = importlib.import_module(p)\n"
         "    [getattr(m, n) for n in m.__all__]\n"
         "sys.argv = ['nao-pointing', '--help']\n"
         "from eval.cli import main\n"
         "main()\n")


def _run_s(args: tuple[str, ...]) -> float:
    """The wall-clock time of ``python ARGS`` in a new process on this source tree, seconds."""
    root = str(Path(__file__).resolve().parents[2])
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (root, os.environ.get("PYTHONPATH")) if p))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *args], env=env, cwd=root, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def run(quick: bool = False) -> list[BenchRow]:
    """Time ``--help`` and the eager alternative, alternating, best of 5 (``quick``: 1)."""
    times: dict[str, list[float]] = {"ours": [], "eager": []}
    for _ in range(1 if quick else 5):
        times["ours"].append(_run_s(HELP))
        times["eager"].append(_run_s(EAGER))
    ours_s, eager_s = min(times["ours"]), min(times["eager"])
    return [BenchRow(
        name="nao-pointing --help", unit="runs", ours="lazy imports, light defaults",
        ours_per_s=1.0 / ours_s, baseline="every package imported eagerly",
        baseline_per_s=1.0 / eager_s, goal=f"<= {GOAL_S:g} s", goal_met=bool(ours_s <= GOAL_S),
        extra={"ours_s": ours_s, "eager_s": eager_s, "seconds": times},
    )]


__all__ = ["GOAL_S", "NAME", "run"]
