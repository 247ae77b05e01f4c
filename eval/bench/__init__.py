"""Benchmarks: each hot path timed beside the obvious alternative, in the same run.

Every module of this package (except those starting with ``_``) exposes

- ``NAME``: a short name used by ``nao-pointing bench --only``;
- ``run(quick: bool) -> list[BenchRow]``: times our path and its alternative on
  the same data and returns one row per comparison. ``quick`` shrinks the sizes
  so that the tests can exercise the code path in a second or two.

Timed assertions never go in tests; the goals are printed beside the figures.
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType

from eval.bench._core import BenchRow, best_time_s, format_table

__all__ = ["BenchRow", "best_time_s", "format_table", "modules", "run_all"]


def modules() -> dict[str, ModuleType]:
    """The benchmark modules by their ``NAME``, in file-name order."""
    found: dict[str, ModuleType] = {}
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        found[module.NAME] = module
    return found


def run_all(only: list[str] | None = None, quick: bool = False) -> list[BenchRow]:
    """Run the selected benchmarks (all by default) and collect their rows."""
    from eval.errors import EvalInputError

    available = modules()
    names = list(available) if not only else only
    unknown = [n for n in names if n not in available]
    if unknown:
        raise EvalInputError(
            f"unknown benchmark(s) {unknown}; choose from {sorted(available)}"
        )
    rows: list[BenchRow] = []
    for name in names:
        rows.extend(available[name].run(quick=quick))
    return rows
