"""What a results store folder holds, its lock, and the leftovers of killed runs.

A store folder should hold only:

- finished cells, ``cell-<key>.parquet`` (:data:`eval.sweep.store.CELL_FILE`);
- temporaries of cell writes in progress, ``.cell-<key>.parquet.<hex>.tmp``
  (:func:`nao_kin.files.atomic_write`); a run killed half-way leaves one;
- report folders written by :class:`eval.io.ResultFolder` (they hold a
  ``MANIFEST.json``; ``_report/`` by default) and their temporaries
  ``.NAME.tmp-<hex>`` / ``.NAME.old-<hex>``;
- the lock file :data:`LOCK_NAME`.

:func:`scan` sorts what is there into those and two more kinds: **damaged**
cell files (a cell's name, but not a readable Parquet file of that cell) and
**junk** (anything else), each with the reason. Every sweep holds the store's
lock (``flock``, shared) while it runs; a sweep that gets it exclusively is
alone, so every temporary is a leftover of a killed run and it removes them
(:func:`cleaned`). The kernel drops a killed process's lock, so ``kill -9``
never leaves the store locked.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import shutil
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pyarrow.parquet as pq

from eval.errors import EvalFileError
from eval.io import MANIFEST

#: The lock file every sweep holds (shared) while it runs on the store.
LOCK_NAME = ".lock"
CELL_FILE = re.compile(r"^cell-([0-9a-f]{64})\.parquet$")
_CELL_TMP = re.compile(r"^\.cell-[0-9a-f]{64}\.parquet\.[0-9a-f]+\.tmp$")
_FOLDER_TMP = re.compile(r"^\.(?P<name>.+)\.(?P<kind>tmp|old)-[0-9a-f]+$")


class StoreWarning(UserWarning):
    """Something in a store that a sweep passes over or repairs (said once, one line)."""


@dataclass
class StoreContents:
    """The entries of a store folder, sorted by kind (see the module's docstring).

    Attributes
    ----------
    cells : set of str
        Keys of the readable cell files.
    temporaries : list of Path
        Our temporary files and folders (writes in progress, or left by a killed run).
    damaged : dict of Path to str
        Cell files that cannot be read as the cell their name says -> why.
    junk : dict of Path to str
        Entries that are not the store's -> why.
    """

    cells: set[str] = field(default_factory=set)
    temporaries: list[Path] = field(default_factory=list)
    damaged: dict[Path, str] = field(default_factory=dict)
    junk: dict[Path, str] = field(default_factory=dict)


def described(entries: dict[Path, str], most: int = 3) -> str:
    """``"a.txt (why), b (why) and 4 more"``: the first ``most`` entries with their reasons."""
    items = [f"{p.name} ({why})" for p, why in sorted(entries.items())]
    more = f" and {len(items) - most} more" if len(items) > most else ""
    return ", ".join(items[:most]) + more


def cell_damage(path: Path, key: str) -> str | None:
    """Why the cell file ``path`` of ``key`` is not usable, or None if it is.

    Reads the Parquet footer only: one row, and the cell's JSON in its
    metadata hashing to ``key``.
    """
    try:
        meta = pq.read_metadata(path)
    except Exception as exc:  # pyarrow's errors for a truncated or foreign file vary
        return f"not a readable Parquet file: {type(exc).__name__}"
    if meta.num_rows != 1:
        return f"{meta.num_rows} rows, not 1"
    cell = (meta.metadata or {}).get(b"cell")
    if cell is not None and hashlib.sha256(cell).hexdigest() != key:
        return "its cell's JSON does not hash to its name"
    return None


def _kind(entry: Path) -> tuple[str, str | None]:
    """``(kind, reason)`` of one top-level entry of a store."""
    name = entry.name
    if name == LOCK_NAME and entry.is_file():
        return "ours", None
    if (m := CELL_FILE.match(name)) and entry.is_file() and not entry.is_symlink():
        why = cell_damage(entry, m.group(1))
        return ("damaged", why) if why else ("cell", m.group(1))
    if _CELL_TMP.match(name) and entry.is_file():
        return "temporary", None
    if entry.is_dir() and not entry.is_symlink():
        if (m := _FOLDER_TMP.match(name)) and not name.startswith(".cell-"):
            # an old report beside a report in place is left over; one alone is the report
            alone = m["kind"] == "old" and not (entry.parent / m["name"]).exists()
            return ("ours", None) if alone else ("temporary", None)
        if (entry / MANIFEST).is_file():
            return "ours", None
        return "junk", f"a folder without {MANIFEST}"
    if entry.is_symlink():
        return "junk", "a symbolic link"
    return "junk", "not a cell file cell-<64 hex digits>.parquet"


def scan(folder: str | Path) -> StoreContents:
    """Sort the entries of the store ``folder`` (missing: nothing) by kind."""
    out = StoreContents()
    folder = Path(folder)
    if not folder.is_dir():
        return out
    try:
        entries = sorted(folder.iterdir())
    except OSError as exc:
        raise EvalFileError(f"cannot read the store {str(folder)!r}: "
                            f"{exc.strerror or exc}") from exc
    for entry in entries:
        kind, what = _kind(entry)
        if kind == "cell":
            out.cells.add(what)
        elif kind == "temporary":
            out.temporaries.append(entry)
        elif kind == "damaged":
            out.damaged[entry] = what
        elif kind == "junk":
            out.junk[entry] = what
    return out


@contextlib.contextmanager
def cleaned(folder: str | Path) -> Iterator[int]:
    """Hold the store's lock for a run, removing stale temporaries first if alone.

    Yields the number of temporaries removed (0 when another sweep holds the
    lock: its temporaries may be writes in progress, and are left alone).
    Where ``fcntl`` is missing (Windows) nothing is locked and nothing removed.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover
        yield 0
        return
    path = Path(folder) / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError as exc:
        raise EvalFileError(f"cannot write into the store {str(folder)!r}: "
                            f"{exc.strerror or exc}") from exc
    try:
        removed = 0
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            pass
        else:
            for tmp in scan(folder).temporaries:
                with contextlib.suppress(OSError):
                    shutil.rmtree(tmp) if tmp.is_dir() else tmp.unlink()
                    removed += 1
        fcntl.flock(fd, fcntl.LOCK_SH)
        yield removed
    finally:
        os.close(fd)


__all__ = ["CELL_FILE", "LOCK_NAME", "StoreContents", "StoreWarning", "cell_damage", "cleaned",
           "described", "scan"]
