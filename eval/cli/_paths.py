"""Output files checked before a command computes anything (train, babble, import-log).

:func:`check_out_file` refuses, in one line naming the flag, an output that
could only fail after the work (its folder missing, a file where the folder
should be, a folder that cannot be written) or that would replace something
that is not ours (an existing file of another kind) unless ``--force``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from eval.errors import EvalInputError


def check_out_file(out: str, *, flag: str = "--out", what: str,
                   ours: Callable[[Path], bool], force: bool,
                   force_flag: str | None = "--force") -> Path:
    """The output file, refused before any computing if it cannot be written or is not ours.

    Parameters
    ----------
    out : str
        The path as the user typed it.
    flag : str
        The flag, for the message.
    what : str
        What the command writes, e.g. ``"a model written by nao-pointing train"``.
    ours : callable
        Path -> whether an existing file is one of ``what`` (it may be replaced).
    force : bool
        Replace an existing file that is not ours.
    force_flag : str or None
        The flag that sets ``force`` (None: the command has none).

    Raises
    ------
    EvalInputError
        If ``out`` is a folder, its folder is missing or is a file, the folder
        cannot be written, or ``out`` is an existing file that is not ``what``
        (without ``force``).
    """
    from nao_kin.files import temporary_path

    path = Path(out)
    shown = f"{flag} {out!r}"
    if path.is_dir():
        raise EvalInputError(f"{shown} is a folder; name a file")
    parent = path.parent
    if not parent.exists():
        raise EvalInputError(f"{shown}: the folder {str(parent)!r} does not exist")
    if not parent.is_dir():
        raise EvalInputError(f"{shown}: {str(parent)!r} is a file, not a folder")
    if path.exists() and not path.is_file():
        raise EvalInputError(f"{shown} exists and is not a regular file")
    if path.exists() and not force and not ours(path):
        lift = f", or pass {force_flag} to replace it" if force_flag else ""
        raise EvalInputError(f"{shown} exists and is not {what}; name another file{lift}")
    probe = temporary_path(path)
    try:  # os.access says yes to root everywhere, even in /proc: try for real
        fd = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except OSError as exc:
        raise EvalInputError(f"{shown}: cannot write in the folder {str(parent)!r} "
                             f"({exc.strerror or exc})") from None
    os.close(fd)
    os.unlink(probe)
    return path


def is_dataset_file(path: Path) -> bool:
    """Whether ``path`` is a babbling dataset (its metadata read and checked)."""
    from babbling.errors import BabblingError
    from babbling.schema import read_metadata

    try:
        read_metadata(path)
    except BabblingError:
        return False
    return True


def is_model_file(path: Path) -> bool:
    """Whether ``path`` is a model file of ``som`` (its metadata read, no array loaded)."""
    from som._format import is_model_file as check

    return check(path)


def require_detections(data, path: str, purpose: str, flag: str = "--dataset") -> None:
    """Refuse a dataset without a detected frame (nothing ``purpose``: "to train on")."""
    if data.n_detections == 0:
        raise EvalInputError(f"{flag} {path!r} has no detected frames (the camera never saw "
                             f"the marker in its {data.n_frames:,} frames); nothing {purpose}")


__all__ = ["check_out_file", "is_dataset_file", "is_model_file", "require_detections"]
