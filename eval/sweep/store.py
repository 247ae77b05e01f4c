"""The results store: a folder of one-row Parquet files, one per finished cell.

Layout::

    results/
        cell-<key>.parquet        one row: the cell's config and metrics (SCHEMA)
        .cell-<key>.parquet.*.tmp a write in progress (or killed): removed by the next sweep
        .lock                     held by every sweep running on the store
        _report/                  learning curves (``--plot``): ignored by readers

``<key>`` is the cell's SHA-256 (:attr:`eval.sweep.grid.Cell.key`). A file is
written to a temporary name in the folder, flushed to disk and renamed into
place (:func:`eval.io.atomic_write`), so it exists complete or not at all: a
sweep killed at any moment loses no finished cell, and the files present are
exactly the cells to skip. Readers that take the whole folder
(``pyarrow.dataset.dataset("results/")``, ``pandas.read_parquet("results/")``)
skip names starting with ``.`` or ``_`` and see one table. What else may be
in the folder, and what is not the store's, is :mod:`eval.sweep.contents`'s.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.dataset as ds
import pyarrow.parquet as pq

from eval.errors import EvalError, EvalFileError, EvalInputError
from eval.experiments.metrics import METRICS
from eval.experiments.robots import NAO
from eval.io import atomic_write
from eval.sweep.contents import CELL_FILE

#: Version of the file layout and schema below (in each file's metadata); 2 added ``robot``
#: (rows of version 1 are the Nao's and read as such).
STORE_SCHEMA_VERSION = 2

_CONFIG = [
    ("key", pa.string()), ("sweep_version", pa.int32()), ("robot", pa.string()),
    ("map", pa.string()), ("rows", pa.int32()), ("cols", pa.int32()),
    ("minutes", pa.float64()), ("fraction", pa.float64()),
    ("strategy", pa.string()), ("readout", pa.string()), ("noise_px", pa.float64()),
    ("seed", pa.int64()), ("iterations", pa.int64()),
    ("test_minutes", pa.float64()), ("test_strategy", pa.string()),
    ("n_train", pa.int64()), ("n_test", pa.int64()),
]
_METRICS = [(f"{m}_{stat}", pa.int64() if stat == "n" else pa.float64())
            for m in METRICS for stat in ("mean", "sd", "n")]
_RUN = [
    ("babble_s", pa.float64()), ("train_s", pa.float64()), ("eval_s", pa.float64()),
    ("cell_s", pa.float64()), ("worker", pa.string()),
    ("finished_utc", pa.timestamp("us", tz="UTC")), ("package_version", pa.string()),
    ("config_json", pa.string()),
]
#: The columns of every row, in order.
SCHEMA = pa.schema(_CONFIG + _METRICS + _RUN)
#: Columns that depend on where and when a cell ran, not on what it is.
RUN_COLUMNS = tuple(name for name, _ in _RUN if name != "config_json")


def check_store_path(path: str | Path, flag: str = "--store") -> Path:
    """The absolute ``path``, once checked that a store can be made or written there.

    Writes nothing. Raises :class:`~eval.errors.EvalInputError`, naming
    ``flag``, if ``path`` is a file, lies under a file, or cannot be written
    (the folder or its nearest existing ancestor).
    """
    out = Path(os.path.abspath(path))
    shown = f"{flag} {str(path)!r}"
    ancestor = next(p for p in (out, *out.parents) if p.exists())  # the root exists
    if not ancestor.is_dir():
        if ancestor == out:
            raise EvalInputError(f"{shown} is a file; give a folder (new, or a store)")
        raise EvalInputError(f"{shown} lies under the file {str(ancestor)!r}; give a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK | os.R_OK):
        where = "" if ancestor == out else f" (in {str(ancestor)!r}, which is to hold it)"
        raise EvalInputError(f"{shown} cannot be written{where}: permission denied; "
                             f"choose another {flag}")
    return out


class ResultsStore:
    """A results folder (created if missing, unless ``create`` is False).

    Parameters
    ----------
    path : str or Path
        The folder.
    create : bool
        Create the folder now if it is missing. Without, a missing store
        reads as empty (for a dry run or a report) until :meth:`write`.

    Raises
    ------
    EvalInputError
        If ``path`` exists and is not a folder.
    """

    def __init__(self, path: str | Path, create: bool = True) -> None:
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise EvalInputError(f"store {str(self.path)!r} is a file; give a folder")
        if create:
            self.create()

    def create(self) -> None:
        """Make the folder (and its parents) if missing.

        Raises
        ------
        EvalFileError
            If it cannot be made; the message names the path.
        """
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise EvalFileError(f"cannot create the store {str(self.path)!r}: "
                                f"{exc.strerror or exc}") from exc

    def __repr__(self) -> str:
        return f"ResultsStore({str(self.path)!r}, {len(self)} cells)"

    def file_for(self, key: str) -> Path:
        """Where the row of cell ``key`` lives."""
        return self.path / f"cell-{key}.parquet"

    def keys(self) -> set[str]:
        """Keys of the cell files, by name (:func:`eval.sweep.contents.scan` also reads them)."""
        if not self.path.is_dir():
            return set()
        return {m.group(1) for p in self.path.iterdir() if (m := CELL_FILE.match(p.name))}

    def __len__(self) -> int:
        return len(self.keys())

    def __contains__(self, key: object) -> bool:
        return isinstance(key, str) and self.file_for(key).is_file()

    def write(self, row: dict) -> Path:
        """Write one cell's row atomically (replacing an earlier row of the same key).

        Raises
        ------
        EvalError
            If the row's columns are not :data:`SCHEMA`'s.
        """
        missing, extra = set(SCHEMA.names) - set(row), set(row) - set(SCHEMA.names)
        if missing or extra:
            raise EvalError(f"a store row needs the columns of SCHEMA; missing {sorted(missing)},"
                            f" unexpected {sorted(extra)}")
        meta = {"store_schema_version": str(STORE_SCHEMA_VERSION),
                "package_version": str(row["package_version"]), "cell": row["config_json"]}
        table = pa.Table.from_pylist([row], schema=SCHEMA.with_metadata(meta))
        if not self.path.is_dir():
            self.create()
        return atomic_write(self.file_for(row["key"]), lambda f: pq.write_table(table, f))

    def read(self, keys: Iterable[str] | None = None) -> pa.Table:
        """The rows of all finished cells, or of those of ``keys`` that are finished.

        Returns
        -------
        pyarrow.Table
            Columns :data:`SCHEMA`, rows sorted by key (empty if none); rows
            written before the ``robot`` column (store schema 1) read as the Nao's.
        """
        done = self.keys() if keys is None else set(keys) & self.keys()
        files = [str(self.file_for(k)) for k in sorted(done)]
        if not files:
            return SCHEMA.empty_table()
        try:
            table = ds.dataset(files, schema=SCHEMA, format="parquet").to_table().sort_by("key")
        except (OSError, pa.ArrowException) as exc:
            raise EvalFileError(f"cannot read the cells of the store {str(self.path)!r}: "
                                f"{exc}") from exc
        column = SCHEMA.get_field_index("robot")
        return table.set_column(column, "robot", pc.fill_null(table["robot"], NAO))

