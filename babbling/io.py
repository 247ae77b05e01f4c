"""Datasets as files, as functions: :func:`save`, :func:`load`, :func:`read_metadata`.

The same as :meth:`BabblingDataset.save` and :meth:`BabblingDataset.load`; the
format (columns, metadata, schema versions and their migration) is
:mod:`babbling.schema`'s.
"""

from __future__ import annotations

from pathlib import Path

from babbling.dataset import BabblingDataset
from babbling.errors import DataError
from babbling.schema import SCHEMA_VERSION, read_metadata


def save(dataset: BabblingDataset, path: str | Path) -> Path:
    """Write ``dataset`` to ``path`` (Parquet), atomically; see :meth:`BabblingDataset.save`."""
    if not isinstance(dataset, BabblingDataset):
        raise DataError(f"save needs a BabblingDataset, got {type(dataset).__name__}")
    return dataset.save(path)


def load(path: str | Path) -> BabblingDataset:
    """Read a dataset file; see :meth:`BabblingDataset.load`."""
    return BabblingDataset.load(path)


__all__ = ["SCHEMA_VERSION", "load", "read_metadata", "save"]
