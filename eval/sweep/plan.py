"""A sweep's grid from a TOML file and flags, each value checked under the name the user gave.

The command line gives some axes as flags and the rest come from ``--grid``
(a TOML file) or the defaults. :func:`grid_from_sources` checks each value
as the user spelled it (``--noise: ...``, ``grid.toml: minutes: ...``), counts
the cells without expanding a seed range (:func:`eval.sweep.grid.axis_length`)
and holds the count to the memory bounds (:func:`eval.sweep.bounds.check_plan`)
before building the :class:`~eval.sweep.grid.SweepGrid`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path

from eval.errors import EvalInputError
from eval.sweep.bounds import check_plan
from eval.sweep.grid import (
    AXES,
    SweepGrid,
    axis_length,
    check_strategy,
    check_test_minutes,
    read_toml,
)


def grid_from_sources(grid_file: str | Path | None, given: Mapping[str, tuple[object, str]], *,
                      force: bool = False, force_flag: str = "--force") -> SweepGrid:
    """The grid of a TOML file (optional) with some fields replaced, checked and bounded.

    Parameters
    ----------
    grid_file : str, Path or None
        The ``--grid`` file.
    given : mapping
        Field -> ``(value, name)``: the values given as flags (they replace the
        file's) and the flag that gave each, named in messages.
    force : bool
        Lift the soft memory bound on the plan (``force_flag``).

    Raises
    ------
    EvalInputError
        On a bad file, key or value (named as the user gave it), or a plan
        past the memory bounds.
    """
    names = [f.name for f in dataclasses.fields(SweepGrid)]
    raw: dict[str, tuple[object, str]] = {}
    if grid_file is not None:
        data = read_toml(grid_file)
        unknown = sorted(set(data) - set(names))
        if unknown:
            raise EvalInputError(f"--grid {str(grid_file)!r}: unknown key(s) {unknown}; valid "
                                 f"keys: {names}")
        raw = {key: (value, f"--grid {str(grid_file)!r}: {key}") for key, value in data.items()}
    raw.update(given)
    default = SweepGrid.__dataclass_fields__
    counts = {}
    for name in AXES:
        value, shown = raw.get(name, (default[name].default, name))
        counts[shown] = axis_length(name, value, shown)
    if "test_minutes" in raw:
        check_test_minutes(*raw["test_minutes"])
    if raw.get("test_strategy", (None,))[0] is not None:
        check_strategy(*raw["test_strategy"])
    n_cells = math.prod(counts.values())
    varying = [f"{n:,} {shown}" for shown, n in counts.items() if n > 1]
    what = f"the grid ({' x '.join(varying)})" if varying else "the grid"
    check_plan(n_cells, what, force=force, force_flag=force_flag)
    return SweepGrid(**{key: value for key, (value, _) in raw.items()})


__all__ = ["grid_from_sources"]
