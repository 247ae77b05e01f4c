"""Resource bounds: what a run would take in memory, checked before it starts.

A command that is asked for a very large map, a very long session or a very
long seed range should say what it would take and refuse, not die half-way
with a ``MemoryError``. Each estimator of the commands (map pairs, sessions,
test sets, sweep plans) turns its inputs into bytes; :func:`check_memory`
compares them with two bounds:

- the **soft bound**, :data:`SOFT_BOUND_BYTES` (1 GiB): above it a run is
  refused unless the user passes ``--force`` (a 100x100 map pair, 1.5 GiB, is
  something one asks for on purpose);
- the **hard bound**, the machine's physical memory
  (:func:`physical_memory_bytes`): above it a run is refused even with
  ``--force``, since it could only end in a ``MemoryError`` or in swapping.
"""

from __future__ import annotations

import os

from eval.errors import EvalInputError

#: Above this estimate a run needs ``--force`` (1 GiB: a tenth of a small laptop's memory).
SOFT_BOUND_BYTES = 1 << 30

_UNITS = ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB")


def format_bytes(n_bytes: float) -> str:
    """``n_bytes`` in binary units with two significant digits or more: ``"7.3 TiB"``.

    >>> format_bytes(8e12), format_bytes(512), format_bytes(1536 * 1024)
    ('7.3 TiB', '512 B', '1.5 MiB')
    """
    value = float(n_bytes)
    for unit in _UNITS:
        if abs(value) < 1024.0 or unit == _UNITS[-1]:
            break
        value /= 1024.0
    if unit == "B":
        return f"{value:.0f} B"
    return f"{value:.1f} {unit}" if abs(value) < 100 else f"{value:.0f} {unit}"


def physical_memory_bytes() -> int | None:
    """The machine's physical memory in bytes, or None where the system does not say."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return None


def check_memory(what: str, n_bytes: float, *, force: bool = False,
                 force_flag: str | None = "--force") -> None:
    """Refuse a run whose memory estimate is past the soft (without ``force``) or hard bound.

    Parameters
    ----------
    what : str
        The thing estimated, as the user asked for it, starting with the flag
        (e.g. ``"--map 1000x1000: a 1000x1000 map pair"``); the message reads
        ``"{what} needs 7.3 TiB ..."``.
    n_bytes : float
        The estimate, in bytes.
    force : bool
        The user passed ``force_flag``: only the hard bound applies.
    force_flag : str or None
        The flag that lifts the soft bound, named in the message; None where
        the command has none (then the soft bound is hard).

    Raises
    ------
    EvalInputError
        One line: what, the estimate, the bound it passes and what to do.
    """
    physical = physical_memory_bytes()
    if physical is not None and n_bytes > physical:
        raise EvalInputError(
            f"{what} needs {format_bytes(n_bytes)} of memory, more than this machine's "
            f"{format_bytes(physical)}; ask for less")
    if n_bytes > SOFT_BOUND_BYTES and not force:
        lift = f", or pass {force_flag} to run it anyway" if force_flag else ""
        raise EvalInputError(
            f"{what} needs {format_bytes(n_bytes)} of memory, past the "
            f"{format_bytes(SOFT_BOUND_BYTES)} bound; ask for less{lift}")


__all__ = ["SOFT_BOUND_BYTES", "check_memory", "format_bytes", "physical_memory_bytes"]
