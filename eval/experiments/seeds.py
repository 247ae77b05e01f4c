"""The seeds of a run over seeds: the default list, read from text and written back.

Light (no numpy): the command line prints the default from here before any
experiment is imported; :mod:`eval.experiments.seed_run` runs the seeds.
"""

from __future__ import annotations

import numbers
import re

from eval.errors import EvalInputError

#: The seeds of a default run: 0 to 9.
DEFAULT_SEEDS: tuple[int, ...] = tuple(range(10))
_SEED_ITEM = re.compile(r"^(\d+)(?:-(\d+))?$")


def parse_seeds(value: object, name: str = "seeds") -> tuple[int, ...]:
    """Seeds from ``"0-9"``, ``"0,3,5"``, ``"7"`` (or ``"0-2,5"``), an int or a sequence of ints.

    Returns them sorted. Raises :class:`~eval.errors.EvalInputError` (naming
    ``name``) for an empty list, a negative or non-integer seed, a range
    whose end is below its start, or a seed given twice.
    """
    if isinstance(value, bool):
        raise EvalInputError(f"{name}: seeds are integers >= 0, got {value!r}")
    if isinstance(value, numbers.Integral):
        items: list = [int(value)]
    elif isinstance(value, str):
        items = []
        for part in (p.strip() for p in value.split(",")):
            m = _SEED_ITEM.match(part)
            if not m:
                raise EvalInputError(f"{name}: {part!r} is not a seed or a range; write e.g. "
                                     "0-9, 0,3,5 or 7 (integers >= 0)")
            lo, hi = int(m.group(1)), int(m.group(2) or m.group(1))
            if hi < lo:
                raise EvalInputError(f"{name}: the range {part!r} ends below its start")
            items += range(lo, hi + 1)
    elif isinstance(value, (list, tuple, range)):
        items = list(value)
    else:
        raise EvalInputError(f"{name}: seeds are e.g. 0-9, 0,3,5 or 7, got {value!r}")
    if not items:
        raise EvalInputError(f"{name}: give at least one seed")
    for s in items:
        if isinstance(s, bool) or not isinstance(s, numbers.Integral) or s < 0:
            raise EvalInputError(f"{name}: seeds are integers >= 0, got {s!r}")
    twice = sorted({int(s) for s in items if items.count(s) > 1})
    if twice:
        raise EvalInputError(f"{name}: seed(s) {twice} given twice")
    return tuple(sorted(int(s) for s in items))


def seeds_text(seeds: tuple[int, ...]) -> str:
    """The shortest spelling :func:`parse_seeds` reads back: ``"0-9"``, ``"0,3,5"``, ``"0-2,5"``."""
    parts, start = [], 0
    for k in range(1, len(seeds) + 1):
        if k == len(seeds) or seeds[k] != seeds[k - 1] + 1:
            lo, hi = seeds[start], seeds[k - 1]
            parts.append(str(lo) if lo == hi else (f"{lo},{hi}" if hi == lo + 1 else
                                                   f"{lo}-{hi}"))
            start = k
    return ",".join(parts)


__all__ = ["DEFAULT_SEEDS", "parse_seeds", "seeds_text"]
