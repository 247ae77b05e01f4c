"""Writing a static scene: one self-contained HTML file, replaced atomically.

meshcat's static export inlines its JavaScript and the scene's commands, so
the file opens offline in any browser. It is written to a temporary file in
the same folder and renamed into place: an interrupted write leaves the old
file or none, never half a page.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from nao_kin.errors import ViewerError


def save_html(path: str | os.PathLike, html: str) -> Path:
    """Write ``html`` to ``path`` (UTF-8) atomically; returns the path.

    Raises
    ------
    ViewerError
        If the folder does not exist or cannot be written.
    """
    path = Path(path)
    if not path.parent.is_dir():
        raise ViewerError(f"folder {str(path.parent)!r} does not exist; create it first")
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(html)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        _unlink_quietly(tmp)
        raise ViewerError(f"cannot write {str(path)!r}: {exc}") from None
    except BaseException:
        _unlink_quietly(tmp)
        raise
    return path


def _unlink_quietly(path: str | None) -> None:
    if path is not None:
        with contextlib.suppress(OSError):
            os.unlink(path)
