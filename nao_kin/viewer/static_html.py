"""Static scenes: one self-contained HTML file, written atomically, and read back.

meshcat's static export inlines its JavaScript and the scene's commands
(msgpack, base64-encoded in ``data:`` URLs), so the file opens offline in any
browser. :func:`save_html` writes it with :func:`nao_kin.files.atomic_write`
(a temporary file beside it, renamed into place, with the umask's mode): an
interrupted write leaves the old file or none, never half a page.
:func:`check_target` refuses, before any drawing, a path that names a file
this viewer did not write (:func:`is_viewer_page`) unless forced.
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

#: How much of a file :func:`is_viewer_page` reads, bytes (the generator mark is in the head).
HEAD_BYTES = 4096
#: How much of an older page (no generator mark) is searched for the legend, bytes.
MAX_PAGE_BYTES = 16 << 20
#: The legend's element id: pages of earlier versions (without the generator mark) carry it.
_LEGEND_MARK = b'"nao-legend"'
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


def is_viewer_page(path: str | os.PathLike) -> bool:
    """Whether ``path`` is a page this viewer wrote (its generator mark, or its legend)."""
    from nao_kin.viewer.recorder import GENERATOR

    try:
        with open(path, "rb") as f:
            head = f.read(HEAD_BYTES)
            if f'<meta name="generator" content="{GENERATOR}'.encode() in head:
                return True
            page = head + f.read(MAX_PAGE_BYTES)
    except OSError:
        return False
    return b"MeshCat.Viewer" in page and _LEGEND_MARK in page


def check_target(path: str | os.PathLike, force: bool = False, flag: str = "force") -> Path:
    """Check, before drawing, that a static page may be written at ``path``.

    Accepted: a new file in an existing folder, a page this viewer wrote
    (:func:`is_viewer_page`), and with ``force`` any other file.

    Raises
    ------
    ViewerError
        If the folder is missing, ``path`` is a folder or a symbolic link, or
        it names a file of another kind and ``force`` is False (the message
        names ``flag``, e.g. ``--force``).
    """
    path = Path(path)
    if not path.parent.is_dir():
        raise ViewerError(f"folder {str(path.parent)!r} does not exist; create it first")
    if path.is_symlink() or (path.exists() and not path.is_file()):
        raise ViewerError(f"{str(path)!r} is not a plain file; name an HTML file to write")
    if path.exists() and not force and not is_viewer_page(path):
        raise ViewerError(f"{str(path)!r} exists and is not a page of this viewer; choose "
                          f"another file, or pass {flag} to replace it")
    return path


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
