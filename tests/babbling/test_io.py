"""Parquet files: round trip, provenance, and clear errors for damaged or foreign files."""

import json
import os

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import babbling.io as bio
from babbling.dataset import BabblingDataset
from babbling.errors import (
    CorruptFileError,
    DatasetFileError,
    ForeignFileError,
    SchemaVersionError,
)
from babbling.frames import COLUMNS
from babbling.session import babble


@pytest.fixture(scope="module")
def small():
    return babble(1.0, seed=4, strategy="random_walk")


def test_round_trip_is_bit_identical(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    back = BabblingDataset.load(path)
    assert back.fingerprint() == small.fingerprint()
    assert back.config == small.config and back.strategy == small.strategy
    assert back.seed == 4 and back.minutes == 1.0 and back.source == "synthetic"
    assert np.array_equal(back.X, small.X) and np.array_equal(back.Y, small.Y)
    assert np.array_equal(np.isnan(back.frames.uv_px), np.isnan(small.frames.uv_px))


def test_file_layout_and_metadata(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    table = pq.read_table(path)
    flat = [c for cols in COLUMNS.values() for c in cols] + ["detected"]
    assert table.column_names == flat
    assert table.num_rows == small.n_frames
    assert table.column("detected").to_numpy().sum() == small.n_detections
    meta = bio.read_metadata(path)
    assert meta["kind"] == "babbling_dataset"
    assert meta["schema_version"] == bio.SCHEMA_VERSION
    assert meta["package_version"] == bio.package_version() != ""
    assert meta["seed"] == 4 and meta["minutes"] == 1.0
    assert meta["strategy"]["name"] == "random_walk"
    assert meta["config"] == small.config.to_dict()
    raw = pq.read_schema(path).metadata
    assert {k.decode() for k in raw} >= {bio.PREFIX + k for k in bio.META_KEYS}


def test_a_real_log_round_trips(tmp_path):
    rng = np.random.default_rng(0)
    ds = BabblingDataset.from_arrays(rng.uniform(0.05, 0.2, (50, 3)),
                                     rng.uniform([-0.5, 0, 0.6, -1.4], [0.3, 0.6, 1.2, -0.2],
                                                 (50, 4)))
    back = BabblingDataset.load(ds.save(tmp_path / "real.parquet"))
    assert back.source == "real" and back.config is None and back.seed is None
    assert back.fingerprint() == ds.fingerprint()


def test_truncated_file(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    data = path.read_bytes()
    for cut in (len(data) // 2, len(data) - 10, 100):
        bad = tmp_path / f"cut{cut}.parquet"
        bad.write_bytes(data[:cut])
        with pytest.raises(CorruptFileError, match="truncated"):
            BabblingDataset.load(bad)


def test_garbage_and_missing_files(tmp_path):
    junk = tmp_path / "junk.parquet"
    junk.write_bytes(os.urandom(5000))
    with pytest.raises(CorruptFileError):
        BabblingDataset.load(junk)
    with pytest.raises(DatasetFileError, match="does not exist"):
        BabblingDataset.load(tmp_path / "nope.parquet")
    with pytest.raises(DatasetFileError, match="does not exist"):
        babble(0.05).save(tmp_path / "no" / "such" / "dir.parquet")


def test_a_foreign_parquet_file(tmp_path):
    path = tmp_path / "other.parquet"
    pq.write_table(pa.table({"x": [1.0, 2.0], "y": [3.0, 4.0]}), path)
    with pytest.raises(ForeignFileError, match="not a babbling dataset"):
        BabblingDataset.load(path)


def rewrite(path, out, metadata=None, drop=None):
    table = pq.read_table(path)
    meta = dict(table.schema.metadata)
    meta.update(metadata or {})
    if drop:
        table = table.drop_columns([drop])
    pq.write_table(table.replace_schema_metadata(meta), out)
    return out


def test_another_schema_version(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    old = rewrite(path, tmp_path / "v0.parquet", {b"nao_pointing.schema_version": b"0"})
    with pytest.raises(SchemaVersionError, match="schema version 0"):
        BabblingDataset.load(old)


def test_ours_but_a_column_missing(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    bad = rewrite(path, tmp_path / "nocol.parquet", drop="depth_m")
    with pytest.raises(ForeignFileError, match="depth_m"):
        BabblingDataset.load(bad)


def test_ours_but_invalid_metadata(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    bad_cfg = json.dumps({"frame_rate_hz": -1.0})
    bad = rewrite(path, tmp_path / "cfg.parquet", {b"nao_pointing.config": bad_cfg.encode()})
    with pytest.raises(CorruptFileError, match="frame_rate_hz"):
        BabblingDataset.load(bad)
    bad = rewrite(path, tmp_path / "json.parquet", {b"nao_pointing.seed": b"{"})
    with pytest.raises(CorruptFileError, match="metadata"):
        BabblingDataset.load(bad)


class Boom(Exception):
    pass


@pytest.mark.parametrize("error", [Boom, KeyboardInterrupt, OSError])
def test_an_interrupted_save_leaves_the_old_file(small, tmp_path, monkeypatch, error):
    path = small.save(tmp_path / "a.parquet")
    before = path.read_bytes()

    def half_write(table, where, **kw):
        where.write(b"PAR1 partial garbage")
        raise error("interrupted")

    monkeypatch.setattr(bio.pq, "write_table", half_write)
    expected = DatasetFileError if error is OSError else error
    with pytest.raises(expected):
        babble(0.5, seed=9).save(path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.parquet"]


def test_an_interrupted_first_save_leaves_no_file(tmp_path, monkeypatch):
    def half_write(table, where, **kw):
        where.write(b"PAR1")
        raise KeyboardInterrupt

    monkeypatch.setattr(bio.pq, "write_table", half_write)
    with pytest.raises(KeyboardInterrupt):
        babble(0.05).save(tmp_path / "new.parquet")
    assert list(tmp_path.iterdir()) == []


def test_save_overwrites_atomically(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    other = babble(0.5, seed=10)
    other.save(path)
    assert BabblingDataset.load(path).fingerprint() == other.fingerprint()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.parquet"]
