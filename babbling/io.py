"""Datasets as Parquet files, with their provenance in the file metadata.

Columns are the flat per-frame columns of :data:`babbling.frames.COLUMNS`
plus ``detected``. The file's key-value metadata holds (all values UTF-8
strings, JSON where noted):

``nao_pointing.kind``
    ``"babbling_dataset"``: marks the file as ours.
``nao_pointing.schema_version``
    :data:`SCHEMA_VERSION`; a reader refuses any other.
``nao_pointing.package_version``
    The ``nao-pointing`` version that wrote the file.
``nao_pointing.source``, ``.seed``, ``.minutes``, ``.config``, ``.strategy``
    JSON: where the data came from and how to make it again.

Writes go to a temporary file in the target's folder which is then renamed
over the target (``os.replace``), so an interrupted save leaves the old file,
or none, never half a file.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from importlib import metadata as importlib_metadata
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from babbling.config import BabblingConfig
from babbling.dataset import BabblingDataset
from babbling.errors import (
    BabblingError,
    CorruptFileError,
    DataError,
    DatasetFileError,
    ForeignFileError,
    SchemaVersionError,
)
from babbling.frames import COLUMNS, DETECTED_COLUMN, Frames
from babbling.strategies import strategy_from_dict

#: Version of the column layout and metadata; bump on any incompatible change.
SCHEMA_VERSION = 1
KIND = "babbling_dataset"
PREFIX = "nao_pointing."
META_KEYS = ("kind", "schema_version", "package_version", "source", "seed", "minutes",
             "config", "strategy")


def package_version() -> str:
    """The installed ``nao-pointing`` version (``"unknown"`` when not installed)."""
    try:
        return importlib_metadata.version("nao-pointing")
    except importlib_metadata.PackageNotFoundError:
        return "unknown"


def _schema() -> pa.Schema:
    fields = []
    for name, cols in COLUMNS.items():
        kind = pa.int8() if name == "status" else pa.float64()
        fields.extend(pa.field(c, kind, nullable=False) for c in cols)
    fields.append(pa.field(DETECTED_COLUMN, pa.bool_(), nullable=False))
    return pa.schema(fields)


def save(dataset: BabblingDataset, path: str | Path) -> Path:
    """Write ``dataset`` to ``path`` (Parquet), atomically.

    Returns
    -------
    Path
        The path written.

    Raises
    ------
    DatasetFileError
        If the folder does not exist or cannot be written.
    """
    if not isinstance(dataset, BabblingDataset):
        raise DataError(f"save needs a BabblingDataset, got {type(dataset).__name__}")
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise DatasetFileError(f"folder {str(folder)!r} does not exist; create it first")
    meta = {k: json.dumps(v) for k, v in dataset.metadata().items()}
    meta.update(kind=KIND, schema_version=str(SCHEMA_VERSION), package_version=package_version())
    schema = _schema().with_metadata({PREFIX + k: v for k, v in meta.items()})
    table = pa.Table.from_pydict(dataset.frames.columns(), schema=schema)
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise DatasetFileError(f"cannot write in {str(folder)!r}: {exc}") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            pq.write_table(table, fh, compression="zstd")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise DatasetFileError(f"cannot write {str(path)!r}: {exc}") from None
        raise
    return path


def read_metadata(path: str | Path) -> dict:
    """The ``nao_pointing.*`` metadata of a dataset file, checked (values decoded).

    Raises
    ------
    DatasetFileError, CorruptFileError, ForeignFileError, SchemaVersionError
    """
    return _read_schema(Path(path))[1]


def _read_schema(path: Path) -> tuple[pa.Schema, dict]:
    if not path.is_file():
        raise DatasetFileError(f"dataset file {str(path)!r} does not exist or is not a file")
    try:
        schema = pq.read_schema(path)
    except (pa.ArrowException, OSError) as exc:
        raise CorruptFileError(
            f"{str(path)!r} is not readable Parquet (truncated or damaged?): {exc}"
        ) from None
    raw = {k.decode(): v.decode() for k, v in (schema.metadata or {}).items()}
    if raw.get(PREFIX + "kind") != KIND:
        raise ForeignFileError(
            f"{str(path)!r} is Parquet but not a babbling dataset (no {PREFIX}kind = {KIND!r} "
            "in its metadata); make datasets with babbling.babble or BabblingDataset.from_csv"
        )
    version = raw.get(PREFIX + "schema_version")
    if version != str(SCHEMA_VERSION):
        raise SchemaVersionError(
            f"{str(path)!r} has schema version {version}, this package reads version "
            f"{SCHEMA_VERSION} (written by nao-pointing "
            f"{raw.get(PREFIX + 'package_version', '?')}); regenerate it with this version"
        )
    missing = [k for k in META_KEYS if PREFIX + k not in raw]
    if missing:
        raise ForeignFileError(f"{str(path)!r} lacks metadata keys {missing}")
    meta = {"kind": KIND, "schema_version": SCHEMA_VERSION,
            "package_version": raw[PREFIX + "package_version"]}
    try:
        for key in ("source", "seed", "minutes", "config", "strategy"):
            meta[key] = json.loads(raw[PREFIX + key])
    except json.JSONDecodeError as exc:
        raise CorruptFileError(f"{str(path)!r} has unreadable metadata: {exc}") from None
    return schema, meta


def load(path: str | Path) -> BabblingDataset:
    """Read a dataset written by :func:`save`, checking what it holds.

    Raises
    ------
    DatasetFileError
        If the file does not exist.
    CorruptFileError
        If it is truncated or damaged (not readable Parquet, or its data do not
        decode).
    ForeignFileError
        If it is Parquet but not ours (metadata or columns missing).
    SchemaVersionError
        If it was written with another schema version.
    """
    path = Path(path)
    schema, meta = _read_schema(path)
    expected = _schema()
    if schema.remove_metadata() != expected:
        wanted = set(expected.names)
        have = set(schema.names)
        raise ForeignFileError(
            f"{str(path)!r} does not have the babbling columns: missing "
            f"{sorted(wanted - have)}, unexpected {sorted(have - wanted)} (or other types)"
        )
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as exc:
        raise CorruptFileError(f"{str(path)!r} is damaged: {exc}") from None
    columns = {name: table.column(name).to_numpy() for name in table.column_names}
    try:
        frames = Frames.from_columns(columns)
        if not np.array_equal(columns[DETECTED_COLUMN], frames.detected):
            raise DataError("column 'detected' disagrees with 'status'")
        config = None if meta["config"] is None else BabblingConfig.from_dict(meta["config"])
        strategy = None if meta["strategy"] is None else strategy_from_dict(meta["strategy"])
        return BabblingDataset(frames, config=config, strategy=strategy, seed=meta["seed"],
                               minutes=meta["minutes"], source=meta["source"])
    except BabblingError as exc:
        raise CorruptFileError(f"{str(path)!r} holds invalid data: {exc}") from None
