"""The results store: a folder of one-row Parquet files, one per finished cell.

Layout::

    results/
        cell-<key>.parquet        one row: the cell's config and metrics (SCHEMA)
        .cell-<key>.parquet.*.tmp a write in progress (or killed): ignored, safe to delete
        _report/                  learning curves (``--plot``): ignored by readers

``<key>`` is the cell's SHA-256 (:attr:`eval.sweep.grid.Cell.key`). A file is
written to a temporary name in the folder, flushed to disk and renamed into
place (:func:`eval.io.atomic_write`), so it exists complete or not at all: a
sweep killed at any moment loses no finished cell, and the files present are
exactly the cells to skip. Readers that take the whole folder
(``pyarrow.dataset.dataset("results/")``, ``pandas.read_parquet("results/")``)
skip names starting with ``.`` or ``_`` and see one table.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.dataset as ds
import pyarrow.parquet as pq

from eval.errors import EvalError, EvalInputError
from eval.experiments.metrics import METRICS
from eval.experiments.robots import NAO
from eval.io import atomic_write

#: Version of the file layout and schema below (in each file's metadata); 2 added ``robot``
#: (rows of version 1 are the Nao's and read as such).
STORE_SCHEMA_VERSION = 2
_FILE = re.compile(r"^cell-([0-9a-f]{64})\.parquet$")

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


class ResultsStore:
    """A results folder (created if missing).

    Parameters
    ----------
    path : str or Path
        The folder.

    Raises
    ------
    EvalInputError
        If ``path`` exists and is not a folder.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise EvalInputError(f"store {str(self.path)!r} is a file; give a folder")
        self.path.mkdir(parents=True, exist_ok=True)

    def __repr__(self) -> str:
        return f"ResultsStore({str(self.path)!r}, {len(self)} cells)"

    def file_for(self, key: str) -> Path:
        """Where the row of cell ``key`` lives."""
        return self.path / f"cell-{key}.parquet"

    def keys(self) -> set[str]:
        """Keys of the finished cells (temporary and foreign files are ignored)."""
        return {m.group(1) for p in self.path.iterdir() if (m := _FILE.match(p.name))}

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
        table = ds.dataset(files, schema=SCHEMA, format="parquet").to_table().sort_by("key")
        column = SCHEMA.get_field_index("robot")
        return table.set_column(column, "robot", pc.fill_null(table["robot"], NAO))

