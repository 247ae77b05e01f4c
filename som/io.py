"""Saving and loading fitted models: one ``.npz`` file, JSON metadata inside, no pickle.

The file format is :mod:`som._format` (see there). This module is the public
face: :func:`load` reads either kind of model, whichever the file holds; the
other functions are the same as the classes' ``save``/``load`` methods.
Files are written to a temporary file in the target's folder (created with
the umask's mode) and renamed into place, so an interrupted save leaves the
old file or none.

Imports run one way: this module imports :mod:`som.map` and
:mod:`som.hebbian`, which import only :mod:`som._format`.
"""

from __future__ import annotations

from pathlib import Path

from som._format import (
    ASSOCIATION_KIND,
    FORMAT,
    FORMAT_VERSION,
    MAP_KIND,
    package_version,
    read_model,
    restore_association,
    restore_map,
    write_model,
)
from som.hebbian import HebbianAssociation
from som.map import SelfOrganizingMap


def save_map(m: SelfOrganizingMap, path: str | Path) -> Path:
    """Write a fitted :class:`SelfOrganizingMap` (same as ``m.save(path)``)."""
    return m.save(path)


def load_map(path: str | Path) -> SelfOrganizingMap:
    """Read a :class:`SelfOrganizingMap` written by :func:`save_map`."""
    return SelfOrganizingMap.load(path)


def save_association(h: HebbianAssociation, path: str | Path) -> Path:
    """Write a fitted :class:`HebbianAssociation` (same as ``h.save(path)``)."""
    return h.save(path)


def load_association(path: str | Path) -> HebbianAssociation:
    """Read a :class:`HebbianAssociation` written by :func:`save_association`."""
    return HebbianAssociation.load(path)


def load(path: str | Path) -> SelfOrganizingMap | HebbianAssociation:
    """Read either kind of model, whichever the file holds."""
    meta, arrays = read_model(path)
    if meta["kind"] == MAP_KIND:
        return restore_map(SelfOrganizingMap, meta, arrays, path)
    return restore_association(HebbianAssociation, SelfOrganizingMap, meta, arrays, path)


__all__ = [
    "ASSOCIATION_KIND",
    "FORMAT",
    "FORMAT_VERSION",
    "MAP_KIND",
    "load",
    "load_association",
    "load_map",
    "package_version",
    "read_model",
    "save_association",
    "save_map",
    "write_model",
]
