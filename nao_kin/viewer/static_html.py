"""Static scenes: one self-contained HTML file, written atomically, and read back.

meshcat's static export inlines its JavaScript and the scene's commands
(msgpack, base64-encoded in ``data:`` URLs), so the file opens offline in any
browser. :func:`save_html` writes it with :func:`nao_kin.files.atomic_write`
(a temporary file beside it, renamed into place, with the umask's mode): an
interrupted write leaves the old file or none, never half a page.
:func:`scene_commands` decodes the commands again, to check what a file
holds without a browser.
"""

from __future__ import annotations

import base64
import os
import re
from pathlib import Path

from nao_kin.errors import ViewerError
from nao_kin.files import atomic_write

_COMMAND = re.compile(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]*)"\)')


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
    data = html.encode("utf-8")
    try:
        return atomic_write(path, lambda f: f.write(data))
    except OSError as exc:
        raise ViewerError(f"cannot write {str(path)!r}: {exc}") from None


def scene_commands(html: str) -> list[dict]:
    """The meshcat commands of a static page, in the order the page runs them.

    Parameters
    ----------
    html : str
        A page written by :func:`save_html` (or meshcat's ``static_html()``).

    Returns
    -------
    list of dict
        Each a decoded command: ``type`` (``set_object``, ``set_transform``,
        ``set_property``, ``set_animation``, ...), ``path`` and its payload;
        array data stay ``umsgpack.Ext`` (``.data`` holds the bytes).
    """
    import umsgpack  # meshcat's own dependency

    return [umsgpack.unpackb(base64.b64decode(m)) for m in _COMMAND.findall(html)]
