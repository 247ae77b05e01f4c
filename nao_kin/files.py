"""Files written all-or-nothing, and the package's version for their metadata.

:func:`atomic_write` is the one atomic writer of ``nao_kin``, ``babbling``
and ``eval`` (``som`` keeps its own so that it stays free of the robot): the
data go to a new temporary file beside the target, created with mode
``0o666`` so that the process umask applies exactly as for any other file
(the umask is never read or changed), are flushed to disk, and the file is
renamed over the target. An interrupted write leaves the old file or none,
and no temporary file behind.
"""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Callable
from importlib import metadata
from pathlib import Path
from typing import IO

#: The distribution whose version files record.
DISTRIBUTION = "nao-pointing"


def package_version() -> str:
    """The installed ``nao-pointing`` version (``"unknown"`` when it is not installed)."""
    try:
        return metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return "unknown"


def temporary_path(path: Path) -> Path:
    """A fresh hidden name beside ``path``: ``.NAME.<random>.tmp``."""
    return path.with_name(f".{path.name}.{secrets.token_hex(6)}.tmp")


def atomic_write(path: str | Path, write: Callable[[IO[bytes]], None]) -> Path:
    """Write ``path`` through ``write(file)`` so that readers see the old file or the new one.

    Parameters
    ----------
    path : str or Path
        The file to write; its folder must exist.
    write : callable
        Called once with a binary file open for writing.

    Returns
    -------
    Path

    Raises
    ------
    OSError
        From the file system (a missing or read-only folder, a full disk);
        callers turn it into their package's error. Any exception leaves
        ``path`` as it was and removes the temporary file.
    """
    path = Path(path)
    tmp = temporary_path(path)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


__all__ = ["DISTRIBUTION", "atomic_write", "package_version", "temporary_path"]
