"""Atomic file writes for the reports, and result folders written all or nothing.

Readers see the old file or the new one, never half of one (a temporary file
beside the target, flushed to disk, renamed over it; through
:func:`nao_kin.files.atomic_write`); files get the mode the process umask
gives. A file-system error becomes an :class:`~eval.errors.EvalFileError`
naming the path. A folder of results (``reproduce``, ``study``,
``sensitivity``) is built beside its place and swapped in whole, with a
manifest written last (:class:`ResultFolder`).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import secrets
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import IO

from eval import interrupts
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


#: The manifest's file name in a result folder; written last.
MANIFEST = "MANIFEST.json"
#: The manifest's ``format``: what marks a folder as one of ours.
MANIFEST_FORMAT = "nao-pointing result folder"


def _is_ours(folder: Path) -> bool:
    """Whether ``folder`` holds a manifest written by :class:`ResultFolder`."""
    try:
        data = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and data.get("format") == MANIFEST_FORMAT


def check_output_folder(path: str | Path, force: bool = False) -> Path:
    """Check that a result folder can be (re)written at ``path``, before any computing.

    Accepted: a missing path whose nearest existing ancestor is a writable
    folder, an empty folder, a folder holding our manifest (an earlier run),
    and with ``force`` any other writable folder.

    Returns
    -------
    Path
        ``path`` made absolute.

    Raises
    ------
    EvalFileError
        For an existing file, a path under a file, a folder that cannot be
        written, or a non-empty folder without our manifest (unless ``force``);
        the message names the path and what to do.
    """
    out = Path(os.path.abspath(path))
    shown = str(path)
    if out.parent == out:
        raise EvalFileError(f"cannot write results into the root folder {shown!r}; "
                            "name a folder under it")
    if out.is_symlink():
        raise EvalFileError(f"output folder {shown!r} is a symbolic link; name the folder "
                            "itself")
    if out.exists() and not out.is_dir():
        raise EvalFileError(f"output folder {shown!r} is an existing file; "
                            "name a folder (new or of an earlier run)")
    ancestor = out.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise EvalFileError(f"output folder {shown!r} lies under the file {str(ancestor)!r}; "
                            "name a folder elsewhere")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise EvalFileError(f"cannot write into {str(ancestor)!r} (permission denied), which "
                            f"is to hold the output folder {shown!r}; choose another --out")
    if out.is_dir():
        if not os.access(out, os.W_OK | os.X_OK | os.R_OK):
            raise EvalFileError(f"output folder {shown!r} cannot be written (permission "
                                "denied); choose another --out")
        if any(out.iterdir()) and not _is_ours(out) and not force:
            raise EvalFileError(f"output folder {shown!r} is not empty and holds no {MANIFEST} "
                                "of an earlier run; choose another --out, or pass --force to "
                                "replace it")
    return out


def _manifest(folder: Path, command: str) -> dict:
    """The manifest of ``folder``: every file (sorted, POSIX paths) with size and SHA-256."""
    entries = []
    markers = {folder / m for m in _MARKERS}
    for file in sorted(p for p in folder.rglob("*") if p.is_file() and p not in markers):
        digest = hashlib.sha256()
        with open(file, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
        entries.append({"path": file.relative_to(folder).as_posix(),
                        "bytes": file.stat().st_size, "sha256": digest.hexdigest()})
    return {"format": MANIFEST_FORMAT, "command": command,
            "version": files.package_version(), "files": entries}


#: In a temporary result folder while it is being built (removed once the manifest is in).
INCOMPLETE = ".nao-pointing-incomplete"
#: In a folder of ours that is being deleted (removed last, so a kill leaves it marked).
DISCARD = ".nao-pointing-discard"
_MARKERS = (INCOMPLETE, DISCARD)


def _mark(folder: Path, marker: str) -> None:
    """Write ``marker`` into ``folder``: our format and this process's id."""
    (folder / marker).write_text(json.dumps({"format": MANIFEST_FORMAT, "pid": os.getpid()}),
                                 encoding="utf-8")


def _marker_pid(folder: Path) -> int | None:
    """The process id a marker of ``folder`` names (None: no marker of ours)."""
    for marker in _MARKERS:
        try:
            data = json.loads((folder / marker).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(data, dict) and data.get("format") == MANIFEST_FORMAT:
            pid = data.get("pid")
            return pid if isinstance(pid, int) else 0
    return None


def _alive(pid: int) -> bool:
    """Whether another process ``pid`` runs (a run still building its folder)."""
    if pid <= 0 or pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


def _discard(folder: Path) -> None:
    """Delete a folder of ours, :data:`DISCARD` written first and removed last.

    A kill part-way leaves the folder marked, so the next run still knows it
    for ours (:func:`clean_leftovers`).
    """
    with contextlib.suppress(OSError):
        if not (folder / DISCARD).exists():
            _mark(folder, DISCARD)
    for entry in list(folder.iterdir()) if folder.is_dir() else []:
        if entry.name == DISCARD:
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, ignore_errors=True)
        else:
            with contextlib.suppress(OSError):
                entry.unlink()
    with contextlib.suppress(OSError):
        (folder / DISCARD).unlink()
    with contextlib.suppress(OSError):
        folder.rmdir()


def leftovers(path: str | Path) -> tuple[list[Path], list[Path]]:
    """Folders a killed run left beside the result folder ``path``: temporary and old ones.

    Names ``.NAME.tmp-*`` (a new result being built) and ``.NAME.old-*`` (the
    previous result moved aside), sorted newest first.
    """
    out = Path(os.path.abspath(path))
    if not out.parent.is_dir():
        return [], []

    def named(kind: str) -> list[Path]:
        found = [p for p in out.parent.glob(f".{glob_escape(out.name)}.{kind}-*")
                 if p.is_dir() and not p.is_symlink()]
        return sorted(found, key=lambda p: p.stat().st_mtime, reverse=True)

    return named("tmp"), named("old")


def glob_escape(name: str) -> str:
    """``name`` with glob's special characters taken literally."""
    return "".join(f"[{c}]" if c in "*?[" else c for c in name)


def _ours(folder: Path) -> bool:
    """A leftover of ours: our manifest or marker, or nothing at all; not a live run's."""
    pid = _marker_pid(folder)
    if pid is not None:
        return not _alive(pid)
    try:
        return _is_ours(folder) or not any(folder.iterdir())
    except OSError:
        return False


def clean_leftovers(path: str | Path) -> list[Path]:
    """Undo what a killed run left beside the result folder ``path``; the folders removed.

    If ``path`` is missing and an old result was moved aside (a kill between
    the two renames of the swap), the newest such folder is moved back
    first (and its :data:`DISCARD` mark removed). Then the temporary and old
    folders of ours (:func:`leftovers` that hold our manifest or one of our
    markers, or are empty; not one a running process is building) are
    deleted. Anything else is left alone: a user's files are never deleted.
    """
    out = Path(os.path.abspath(path))
    tmps, olds = leftovers(out)
    if olds and not os.path.lexists(out):
        with contextlib.suppress(OSError):
            os.rename(olds[0], out)
            with contextlib.suppress(OSError):
                (out / DISCARD).unlink()
            olds = olds[1:]
    removed = []
    for folder in tmps + olds:
        if _ours(folder):
            _discard(folder)
            removed.append(folder)
    return removed


class ResultFolder:
    """A folder of results written all or nothing, with a manifest written last.

    Construct it before any computing: it cleans what a killed run left
    (:func:`clean_leftovers`: an old result moved aside is moved back, our
    temporary folders deleted) and checks the path
    (:func:`check_output_folder`). ``with folder as tmp:`` cleans again,
    then gives a fresh temporary folder beside the target
    (``.NAME.tmp-XXXX``, the umask's mode, marked :data:`INCOMPLETE` while
    it is built) to write the files into; on a clean
    exit :data:`MANIFEST` (files, sizes, SHA-256, ``command``, the package
    version) is written into it, the mark removed, the old folder (if any)
    renamed aside (``.NAME.old-XXXX``), the new one renamed into place and
    the old one deleted. On any exception (``KeyboardInterrupt`` included)
    the temporary folder is deleted and the old folder is left as it was.

    Parameters
    ----------
    path : str or Path
        The result folder.
    command : str
        The command line that made the results (for the manifest).
    force : bool
        Replace a non-empty folder that holds no manifest of ours.

    Attributes
    ----------
    path : Path
        The folder, absolute.
    """

    def __init__(self, path: str | Path, command: str, force: bool = False) -> None:
        self.shown = str(path)
        with contextlib.suppress(OSError):
            clean_leftovers(path)
        self.path = check_output_folder(path, force)
        self.command = str(command)
        self.force = bool(force)
        self._tmp: Path | None = None

    def __enter__(self) -> Path:
        with contextlib.suppress(OSError):
            clean_leftovers(self.path)
        check_output_folder(self.shown, self.force)
        try:
            os.makedirs(self.path.parent, exist_ok=True)
            tmp = self.path.with_name(f".{self.path.name}.tmp-{secrets.token_hex(4)}")
            os.mkdir(tmp)
        except OSError as exc:
            raise EvalFileError(f"cannot create the output folder {self.shown!r}: "
                                f"{exc.strerror or exc}") from exc
        try:
            _mark(tmp, INCOMPLETE)
        except BaseException:
            _discard(tmp)
            raise
        self._tmp = tmp
        return tmp

    def __exit__(self, exc_type, exc, tb) -> bool:
        tmp, self._tmp = self._tmp, None
        if exc_type is None:
            try:
                manifest = _manifest(tmp, self.command)
                write_json(tmp / MANIFEST, manifest)
                os.unlink(tmp / INCOMPLETE)
                check_output_folder(self.shown, self.force)
                interrupts.check()  # a Ctrl-C swallowed on the way: the old result stays
                self._swap(tmp)
                return False
            except BaseException:
                _discard(tmp)
                raise
        _discard(tmp)
        return False

    def _swap(self, tmp: Path) -> None:
        """Put ``tmp`` in place of :attr:`path`; the old folder is renamed aside, then deleted."""
        old = None
        try:
            if self.path.exists():
                old = self.path.with_name(f".{self.path.name}.old-{secrets.token_hex(4)}")
                os.rename(self.path, old)
            try:
                os.rename(tmp, self.path)
            except BaseException:
                if old is not None:
                    os.rename(old, self.path)
                raise
        except OSError as exc:
            raise EvalFileError(f"cannot move the results into {self.shown!r}: "
                                f"{exc.strerror or exc}") from exc
        if old is not None:
            _discard(old)


__all__ = ["DISCARD", "INCOMPLETE", "MANIFEST", "MANIFEST_FORMAT", "ResultFolder", "atomic_write",
           "check_output_folder", "clean_leftovers", "leftovers", "write_json", "write_text"]
