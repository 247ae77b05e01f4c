"""argparse ``type=`` functions shared by the commands: each value is checked while parsing.

A function here raises :class:`argparse.ArgumentTypeError`; the parser then
says ``argument --flag: MESSAGE`` (one line, exit status 2), before any
computing or any folder is created. The bounds are the library's own
(sessions of at most :data:`MAX_MINUTES`, map sides of at most
:data:`som.MAX_SIDE`) and those of docs/limits.md (seeds, seed counts).
"""

from __future__ import annotations

import argparse
import math
import os
import re
from collections import Counter
from collections.abc import Callable

#: The largest seed (numpy's SeedSequence takes any integer >= 0; seeds stay 32-bit so
#: that every file and table holds them exactly).
MAX_SEED = 2**32 - 1
#: The most seeds one command line may list (each seed is a full run).
MAX_SEEDS = 10_000
#: The longest session, minutes (babbling's bound: a day).
MAX_MINUTES = 24 * 60.0
#: The most online iterations of a model (20,000 is the paper's).
MAX_ITERATIONS = 10**9
#: The most frames a pointing experiment logs (1,400 is the paper's).
MAX_POINTING_FRAMES = 10**6

_RANGE = re.compile(r"^\s*(\d+)\s*(?:-\s*(\d+))?\s*$")


def _fail(text: str) -> argparse.ArgumentTypeError:
    return argparse.ArgumentTypeError(text)


def integer(text: str, *, minimum: int, maximum: int, what: str) -> int:
    """``text`` as an int in ``[minimum, maximum]``, else an ``ArgumentTypeError`` saying so."""
    try:
        value = int(text.strip())
    except ValueError:
        raise _fail(f"{what} is an integer in {minimum}..{maximum}, got {text!r}") from None
    if not minimum <= value <= maximum:
        raise _fail(f"{what} is an integer in {minimum}..{maximum}, got {value}")
    return value


def seed(text: str) -> int:
    """A seed: an integer in ``0..MAX_SEED``."""
    return integer(text, minimum=0, maximum=MAX_SEED, what="a seed")


def seeds(text: str) -> tuple[int, ...]:
    """Seeds ``0-9``, ``0,3,5`` or ``7``: sorted, in ``0..MAX_SEED``, at most :data:`MAX_SEEDS`.

    The count is checked before any range is expanded, so that ``0-99999999``
    costs nothing.
    """
    found: list[int] = []
    n_seeds = 0
    for part in text.split(","):
        m = _RANGE.match(part)
        if not m:
            raise _fail(f"{part.strip()!r} is not a seed or a range; write e.g. 0-9, 0,3,5 "
                        f"or 7 (integers in 0..{MAX_SEED})")
        lo, hi = int(m.group(1)), int(m.group(2) or m.group(1))
        if hi > MAX_SEED:
            raise _fail(f"seeds are integers in 0..{MAX_SEED}, got {hi}")
        if hi < lo:
            raise _fail(f"the range {part.strip()!r} ends below its start")
        n_seeds += hi - lo + 1
        if n_seeds > MAX_SEEDS:
            raise _fail(f"{text!r} lists more than {MAX_SEEDS:,} seeds (each is a full run); "
                        "ask for fewer")
        found += range(lo, hi + 1)
    twice = sorted(s for s, n in Counter(found).items() if n > 1)
    if twice:
        raise _fail(f"seed(s) {twice} given twice")
    return tuple(sorted(found))


def number(text: str, *, low: float, high: float, what: str, open_low: bool = True) -> float:
    """``text`` as a finite float in ``(low, high]`` (``[low, high]`` with ``open_low=False``)."""
    bracket = "(" if open_low else "["
    span = f"{bracket}{low:g}, {high:g}]"
    try:
        value = float(text.strip())
    except ValueError:
        raise _fail(f"{what} is a number in {span}, got {text!r}") from None
    inside = (value > low if open_low else value >= low) and value <= high
    if not math.isfinite(value) or not inside:
        raise _fail(f"{what} is a number in {span}, got {text.strip()}")
    return value


def minutes(text: str) -> float:
    """A session length in minutes: a number in ``(0, MAX_MINUTES]``."""
    return number(text, low=0.0, high=MAX_MINUTES, what="a session length in minutes")


def fraction(text: str) -> float:
    """A fraction of the data: a number in ``(0, 1]``."""
    return number(text, low=0.0, high=1.0, what="a fraction")


def count(minimum: int = 1, maximum: int = MAX_ITERATIONS, what: str = "a count") \
        -> Callable[[str], int]:
    """A ``type`` for an integer in ``[minimum, maximum]`` (iterations, frames)."""

    def parse(text: str) -> int:
        return integer(text, minimum=minimum, maximum=maximum, what=what)

    parse.__name__ = "count"
    return parse


def jobs(all_cores: str | None = None) -> Callable[[str], int]:
    """A ``type`` for worker processes: an integer in ``1..1024``, or ``all_cores`` (e.g. -1)."""

    def parse(text: str) -> int:
        if all_cores is not None and text.strip() == all_cores:
            return int(all_cores)
        also = f" (or {all_cores}: every core)" if all_cores is not None else ""
        try:
            return integer(text, minimum=1, maximum=1024, what="the number of worker processes")
        except argparse.ArgumentTypeError as exc:
            raise _fail(f"{exc}{also}") from None

    parse.__name__ = "jobs"
    return parse


_SIZE = re.compile(r"^\s*(\d+)\s*(?:[xX]\s*(\d+))?\s*$")


def _too_large(text: str) -> argparse.ArgumentTypeError | None:
    """For a size past :data:`som.MAX_SIDE`, the error saying what its pair would take."""
    from eval.bounds import format_bytes, map_pair_bytes
    from som import MAX_SIDE

    m = _SIZE.match(text)
    if not m:
        return None
    rows = int(m.group(1))
    cols = int(m.group(2) or m.group(1))
    if max(rows, cols) <= MAX_SIDE or min(rows, cols) < 1:
        return None
    return _fail(f"a {rows}x{cols} map pair needs {format_bytes(map_pair_bytes(rows, cols))} "
                 f"of memory; each side is at most {MAX_SIDE} (docs/limits.md)")


def map_size(text: str):
    """One map size ``ROWSxCOLS`` or a side (:meth:`som.MapSize.parse`)."""
    from eval.errors import EvalInputError
    from eval.experiments.training import map_size as parse

    try:
        return parse(text, "map size")
    except EvalInputError as exc:
        raise _too_large(text) or _fail(str(exc).removeprefix("map size: ")) from None


def map_sizes(text: str):
    """Map sizes ``SIZE[,SIZE...]`` (duplicates dropped, order kept)."""
    from eval.errors import EvalInputError
    from eval.experiments.training import comma_list

    try:
        items = comma_list(text, "map sizes")
    except EvalInputError:
        raise _fail(f"expected one or more map sizes separated by commas, got {text!r}") \
            from None
    return tuple(dict.fromkeys(map_size(item) for item in items))


def names(choices, what: str, *, none_ok: bool = False) -> Callable[[str], tuple[str, ...]]:
    """A ``type`` for ``NAME[,NAME...]`` among ``choices`` (``''`` for none with ``none_ok``)."""
    from eval.cli._options import comma_choices

    parse_list = comma_choices(choices, what)

    def parse(text: str) -> tuple[str, ...]:
        if none_ok and not text.strip():
            return ()
        return tuple(parse_list(text))

    parse.__name__ = "names"
    return parse


def input_file(text: str) -> str:
    """An existing, readable file (not a folder)."""
    if not text.strip():
        raise _fail("expected a file name, got ''")
    if not os.path.exists(text):
        raise _fail(f"no file {text!r}")
    if os.path.isdir(text):
        raise _fail(f"{text!r} is a folder, not a file")
    if not os.access(text, os.R_OK):
        raise _fail(f"{text!r} cannot be read (permission denied)")
    return text


def out_name(text: str) -> str:
    """A non-empty output name (file or folder; checked further before the run)."""
    if not text.strip():
        raise _fail("expected a path, got ''")
    return text


__all__ = ["MAX_ITERATIONS", "MAX_MINUTES", "MAX_POINTING_FRAMES", "MAX_SEED", "MAX_SEEDS",
           "count", "fraction", "input_file", "integer", "jobs", "map_size", "map_sizes",
           "minutes", "names", "number", "out_name", "seed", "seeds"]
