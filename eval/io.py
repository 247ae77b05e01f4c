"""Atomic file writes for the reports, through :func:`nao_kin.files.atomic_write`.

Readers see the old file or the new one, never half of one (a temporary file
beside the target, flushed to disk, renamed over it); files get the mode the
process umask gives. A file-system error becomes an :class:`~eval.errors.EvalFileError`
naming the path.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import IO

from eval.errors import EvalFileError
from nao_kin import files


def atomic_write(path: str | Path, write: Callable[[IO[bytes]], None]) -> Path:
    """Write ``path`` through ``write(file)`` (a binary file) all or nothing.

    Raises
    ------
    EvalFileError
        If the file cannot be written (a missing or read-only folder, a full
        disk); the message names the path. ``path`` is then as it was.
    """
    path = Path(path)
    try:
        return files.atomic_write(path, write)
    except OSError as exc:
        hint = ("; create the folder first" if not path.parent.is_dir() else "")
        raise EvalFileError(f"cannot write {str(path)!r}: {exc.strerror or exc}{hint}") from exc


def write_text(path: str | Path, text: str) -> Path:
    """Atomically write UTF-8 text (see :func:`atomic_write`)."""
    return atomic_write(path, lambda f: f.write(text.encode("utf-8")))


def write_json(path: str | Path, data: object) -> Path:
    """Atomically write JSON (indented, NaN written as null; see :func:`atomic_write`)."""
    return write_text(path, json.dumps(_nan_to_none(data), indent=2, sort_keys=False) + "\n")


def _nan_to_none(value: object) -> object:
    if isinstance(value, float) and value != value:
        return None
    if isinstance(value, dict):
        return {k: _nan_to_none(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_nan_to_none(v) for v in value]
    return value


__all__ = ["atomic_write", "write_json", "write_text"]
