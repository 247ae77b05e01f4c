"""The dataset file format: Parquet columns named from the body's joints, provenance in metadata.

Columns are the flat per-frame columns of :meth:`babbling.frames.BodyLayout.columns`
(``cmd_<joint>_rad``, ``meas_<joint>_rad`` for the arm, ``true_<joint>_rad``,
``meas_<joint>_rad`` for the head, ...) plus ``detected``. The file's
key-value metadata holds (all values UTF-8 strings, JSON where noted):

``nao_pointing.kind``
    ``"babbling_dataset"``: marks the file as ours.
``nao_pointing.schema_version``
    :data:`SCHEMA_VERSION`; older versions are migrated on reading
    (:data:`MIGRATIONS`), newer ones refused.
``nao_pointing.package_version``
    The ``nao-pointing`` version that wrote the file.
``nao_pointing.body``, ``.arm_joints``, ``.head_joints``
    JSON: the body's registry name and joint names (schema 2).
``nao_pointing.source``, ``.seed``, ``.minutes``, ``.config``, ``.strategy``
    JSON: where the data came from and how to make it again.
``nao_pointing.self_collision_skipped`` (optional)
    JSON int: the targets the arm-collision protection skipped; written only
    when it is not None, read as None from files without it (older files,
    sessions with the protection off).

Optional columns: the rendered observer's detector fields
(:data:`babbling.detector_fields.COLUMNS`), all of them or none.

Schema 1 (the first release) stored the Nao only and had no body keys: its
files read as the Nao's (:func:`_from_v1`). Writes are atomic
(:func:`nao_kin.files.atomic_write`): an interrupted save leaves the old file,
or none, never half a file.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from babbling.detector_fields import COLUMNS as DETECTOR_COLUMNS
from babbling.errors import (
    BabblingError,
    CorruptFileError,
    DatasetFileError,
    ForeignFileError,
    SchemaVersionError,
)
from babbling.frames import DETECTED_COLUMN, NAO_LAYOUT, BodyLayout
from nao_kin.files import atomic_write, package_version

#: Version of the column layout and metadata; bump on any incompatible change
#: and add the step from the previous one to :data:`MIGRATIONS`.
SCHEMA_VERSION = 2
KIND = "babbling_dataset"
PREFIX = "nao_pointing."
#: The provenance keys (JSON values), as :meth:`BabblingDataset.metadata` gives them.
PROVENANCE_KEYS = ("source", "seed", "minutes", "config", "strategy")
#: The body keys (JSON values) of schema 2.
BODY_KEYS = ("body", "arm_joints", "head_joints")
#: Optional keys (JSON values), absent from files written before them or when None:
#: ``self_collision_skipped``, the targets the arm-collision protection skipped
#: (:attr:`BabblingDataset.self_collision_skipped`); read as None when absent.
OPTIONAL_KEYS = ("self_collision_skipped",)
#: Every required metadata key of the current schema.
META_KEYS = ("kind", "schema_version", "package_version") + BODY_KEYS + PROVENANCE_KEYS


def _from_v1(raw: dict[str, str]) -> dict[str, str]:
    """Schema 1 -> 2: the file is the Nao's (the only body of the first release)."""
    return {**raw, **{PREFIX + k: json.dumps(v) for k, v in layout_metadata(NAO_LAYOUT).items()}}


#: ``version -> step`` turning the raw metadata of that version into the next one's
#: (the columns did not change: schema 1's are schema 2's for the Nao).
MIGRATIONS: dict[int, Callable[[dict[str, str]], dict[str, str]]] = {1: _from_v1}


def layout_metadata(layout: BodyLayout) -> dict:
    """The body keys' values for ``layout`` (before JSON encoding)."""
    return {"body": layout.name, "arm_joints": list(layout.arm_joints),
            "head_joints": list(layout.head_joints)}


def arrow_schema(layout: BodyLayout, detector: bool = False) -> pa.Schema:
    """The Parquet columns of a dataset of ``layout`` (no metadata).

    ``detector``: with the rendered observer's optional columns
    (:data:`babbling.detector_fields.COLUMNS`, float64, NaN where nothing was found).
    """
    fields = []
    for name, cols in layout.columns().items():
        kind = pa.int8() if name == "status" else pa.float64()
        fields.extend(pa.field(c, kind, nullable=False) for c in cols)
    fields.append(pa.field(DETECTED_COLUMN, pa.bool_(), nullable=False))
    if detector:
        fields.extend(pa.field(c, pa.float64(), nullable=False) for c in DETECTOR_COLUMNS)
    return pa.schema(fields)


def write(path: str | Path, columns: dict[str, np.ndarray], layout: BodyLayout,
          provenance: dict) -> Path:
    """Write the flat ``columns`` of a dataset of ``layout`` with its ``provenance``, atomically.

    Raises
    ------
    DatasetFileError
        If the folder does not exist or cannot be written.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise DatasetFileError(f"folder {str(folder)!r} does not exist; create it first")
    values = {**layout_metadata(layout), **{k: provenance[k] for k in PROVENANCE_KEYS}}
    values.update({k: provenance[k] for k in OPTIONAL_KEYS if provenance.get(k) is not None})
    meta = {k: json.dumps(v) for k, v in values.items()}
    meta.update(kind=KIND, schema_version=str(SCHEMA_VERSION), package_version=package_version())
    schema = arrow_schema(layout, DETECTOR_COLUMNS[0] in columns).with_metadata(
        {PREFIX + k: v for k, v in meta.items()})
    table = pa.Table.from_pydict(columns, schema=schema)
    try:
        return atomic_write(path, lambda f: pq.write_table(table, f, compression="zstd"))
    except OSError as exc:
        raise DatasetFileError(f"cannot write {str(path)!r}: {exc}") from None


#: The first (and last) bytes of every Parquet file.
PARQUET_MAGIC = b"PAR1"


def read_metadata(path: str | Path) -> dict:
    """The ``nao_pointing.*`` metadata of a dataset file, checked, decoded and migrated.

    Returns
    -------
    dict
        Every key of :data:`META_KEYS`; ``schema_version`` is the file's, the
        others as the current schema has them (``layout`` too, a
        :class:`BodyLayout`).

    Raises
    ------
    DatasetFileError, CorruptFileError, ForeignFileError, SchemaVersionError
    """
    return _read_schema(Path(path))[1]


def _read_schema(path: Path) -> tuple[pa.Schema, dict]:
    if not path.is_file():
        raise DatasetFileError(f"dataset file {str(path)!r} does not exist or is not a file")
    try:
        with open(path, "rb") as f:
            head = f.read(len(PARQUET_MAGIC))
    except OSError as exc:
        raise DatasetFileError(f"cannot read {str(path)!r}: {exc.strerror or exc}") from None
    if head != PARQUET_MAGIC:
        raise ForeignFileError(
            f"{str(path)!r} is not a Parquet dataset (it does not start as Parquet does); "
            "make one with nao-pointing babble (babbling.babble), or import a CSV log with "
            "nao-pointing import-log (BabblingDataset.from_csv)"
        )
    try:
        schema = pq.read_schema(path)
    except (pa.ArrowException, OSError) as exc:
        raise CorruptFileError(
            f"{str(path)!r} starts as Parquet but is not readable (truncated or damaged?): {exc}"
        ) from None
    raw = {k.decode(): v.decode() for k, v in (schema.metadata or {}).items()}
    if raw.get(PREFIX + "kind") != KIND:
        raise ForeignFileError(
            f"{str(path)!r} is Parquet but not a babbling dataset (no {PREFIX}kind = {KIND!r} "
            "in its metadata); make datasets with babbling.babble or BabblingDataset.from_csv"
        )
    text = raw.get(PREFIX + "schema_version")
    version = int(text) if text is not None and text.isdigit() else None
    if version is None or not (min(MIGRATIONS) <= version <= SCHEMA_VERSION):
        raise SchemaVersionError(
            f"{str(path)!r} has schema version {text}, this package reads versions "
            f"{min(MIGRATIONS)} to {SCHEMA_VERSION} (written by nao-pointing "
            f"{raw.get(PREFIX + 'package_version', '?')}); regenerate it with this version"
        )
    for step in range(version, SCHEMA_VERSION):
        raw = MIGRATIONS[step](raw)
    missing = [k for k in META_KEYS if PREFIX + k not in raw]
    if missing:
        raise ForeignFileError(f"{str(path)!r} lacks metadata keys {missing}")
    meta = {"kind": KIND, "schema_version": version,
            "package_version": raw[PREFIX + "package_version"]}
    try:
        for key in BODY_KEYS + PROVENANCE_KEYS:
            meta[key] = json.loads(raw[PREFIX + key])
        for key in OPTIONAL_KEYS:
            meta[key] = json.loads(raw[PREFIX + key]) if PREFIX + key in raw else None
        skipped = meta["self_collision_skipped"]
        if skipped is not None and (type(skipped) is not int or skipped < 0):
            raise CorruptFileError(f"{str(path)!r} has self_collision_skipped {skipped!r}; "
                                   "expected a count >= 0")
        meta["layout"] = BodyLayout(meta["body"], meta["arm_joints"], meta["head_joints"])
    except json.JSONDecodeError as exc:
        raise CorruptFileError(f"{str(path)!r} has unreadable metadata: {exc}") from None
    except BabblingError as exc:
        raise CorruptFileError(f"{str(path)!r} names its body wrongly: {exc}") from None
    return schema, meta


def read(path: str | Path) -> tuple[dict[str, np.ndarray], dict]:
    """The flat columns and the metadata (:func:`read_metadata`) of a dataset file.

    Raises
    ------
    DatasetFileError
        If the file does not exist.
    CorruptFileError
        If it is truncated or damaged (not readable Parquet, or its metadata
        do not decode).
    ForeignFileError
        If it is Parquet but not ours (metadata or columns missing).
    SchemaVersionError
        If it was written with a schema version this package does not read.
    """
    path = Path(path)
    schema, meta = _read_schema(path)
    expected = arrow_schema(meta["layout"], DETECTOR_COLUMNS[0] in schema.names)
    if schema.remove_metadata() != expected:
        wanted, have = set(expected.names), set(schema.names)
        raise ForeignFileError(
            f"{str(path)!r} does not have the babbling columns of body "
            f"{meta['layout'].name!r}: missing {sorted(wanted - have)}, unexpected "
            f"{sorted(have - wanted)} (or other types)"
        )
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as exc:
        raise CorruptFileError(f"{str(path)!r} is damaged: {exc}") from None
    return {name: table.column(name).to_numpy() for name in table.column_names}, meta
