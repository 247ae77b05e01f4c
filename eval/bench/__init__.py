"""Benchmarks: each hot path timed beside the obvious alternative, in the same run.

Every module of this package (except those starting with ``_``) exposes

- ``NAME``: a short name used by ``nao-pointing bench --only``;
- ``run(quick: bool) -> list[BenchRow]``: times our path and its alternative on
  the same data and returns one row per comparison. ``quick`` shrinks the sizes
  so that the tests can exercise the code path in a second or two.

``NAME`` is a string literal: :func:`names` reads it from the source, so
that ``nao-pointing bench --help`` lists the entries without importing them
(and their numpy, numba, Pinocchio).

Timed assertions never go in tests; the goals are printed beside the figures.
"""

from __future__ import annotations

import ast
import importlib
import pkgutil
from pathlib import Path
from types import ModuleType

from eval.bench._core import BenchRow, best_time_s, format_table

__all__ = ["BenchRow", "best_time_s", "format_table", "modules", "names", "run_all"]


def _literal_name(path: Path) -> str:
    """The string a module's top-level ``NAME = "..."`` assigns, read from its source."""
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if (isinstance(node, ast.Assign) and [getattr(t, "id", None) for t in node.targets]
                == ["NAME"] and isinstance(node.value, ast.Constant)):
            return str(node.value.value)
    raise LookupError(f"{path} assigns no NAME = \"...\" string")


def names() -> dict[str, str]:
    """Each benchmark's ``NAME`` -> its module's name, in file-name order; nothing imported."""
    found = sorted(info.name for info in pkgutil.iter_modules(__path__)
                   if not info.name.startswith("_"))
    return {_literal_name(Path(__path__[0]) / f"{module}.py"): module for module in found}


def modules() -> dict[str, ModuleType]:
    """The benchmark modules by their ``NAME``, in file-name order."""
    return {name: importlib.import_module(f"{__name__}.{module}")
            for name, module in names().items()}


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
