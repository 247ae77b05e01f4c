"""Parquet files: round trip, provenance, the schema-1 migration, and clear errors."""

import json
import os
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import babbling.io as bio
import babbling.schema as bschema
from babbling.dataset import BabblingDataset
from babbling.errors import (
    CorruptFileError,
    DataError,
    DatasetFileError,
    ForeignFileError,
    SchemaVersionError,
)
from babbling.frames import NAO_LAYOUT
from babbling.session import babble
from nao_kin.files import package_version

#: A file written by the first release (schema 1): 0.2 minutes, seed 3, the Nao.
SCHEMA1 = Path(__file__).parent / "data" / "dataset_schema1.parquet"
#: Its fingerprint under the first release.
SCHEMA1_FINGERPRINT = "047000ac28bbddc4ef31c3e151e8d3a7a83cba07a07101eb89c292738fdcfa37"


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
    flat = [c for cols in NAO_LAYOUT.columns().values() for c in cols] + ["detected"]
    assert table.column_names == flat
    assert "meas_LElbowRoll_rad" in flat and "true_HeadPitch_rad" in flat
    assert table.num_rows == small.n_frames
    assert table.column("detected").to_numpy().sum() == small.n_detections
    meta = bio.read_metadata(path)
    assert meta["kind"] == "babbling_dataset"
    assert meta["schema_version"] == bio.SCHEMA_VERSION == 2
    assert meta["package_version"] == package_version() != ""
    assert meta["seed"] == 4 and meta["minutes"] == 1.0
    assert meta["strategy"]["name"] == "random_walk"
    assert meta["config"] == small.config.to_dict()
    assert meta["body"] == "nao" and meta["layout"] == NAO_LAYOUT
    assert meta["arm_joints"] == list(NAO_LAYOUT.arm_joints)
    assert meta["head_joints"] == ["HeadYaw", "HeadPitch"]
    raw = pq.read_schema(path).metadata
    assert {k.decode() for k in raw} == {bschema.PREFIX + k for k in bschema.META_KEYS}
    assert json.loads(raw[b"nao_pointing.body"]) == "nao"


def test_a_schema_1_file_still_loads_as_the_nao():
    """The migration: a file of the first release (no body keys) is the Nao's."""
    assert bio.read_metadata(SCHEMA1)["schema_version"] == 1
    old = BabblingDataset.load(SCHEMA1)
    assert old.body_name == "nao"
    assert old.arm_joints == NAO_LAYOUT.arm_joints and old.head_joints == NAO_LAYOUT.head_joints
    assert (old.seed, old.minutes, old.strategy.name) == (3, 0.2, "random_targets")
    fresh = babble(0.2, 3)
    assert np.array_equal(old.X, fresh.X) and np.array_equal(old.Y, fresh.Y)
    assert old.config == fresh.config and old.strategy == fresh.strategy
    assert old.fingerprint() == fresh.fingerprint() == SCHEMA1_FINGERPRINT


def test_a_migrated_file_is_written_back_as_schema_2(tmp_path):
    old = BabblingDataset.load(SCHEMA1)
    path = old.save(tmp_path / "v2.parquet")
    assert bio.read_metadata(path)["schema_version"] == 2
    assert BabblingDataset.load(path).fingerprint() == SCHEMA1_FINGERPRINT


def test_a_real_log_round_trips(tmp_path):
    rng = np.random.default_rng(0)
    ds = BabblingDataset.from_arrays(rng.uniform(0.05, 0.2, (50, 3)),
                                     rng.uniform([-0.5, 0, 0.6, -1.4], [0.3, 0.6, 1.2, -0.2],
                                                 (50, 4)))
    back = BabblingDataset.load(ds.save(tmp_path / "real.parquet"))
    assert back.source == "real" and back.config is None and back.seed is None
    assert back.fingerprint() == ds.fingerprint()


def test_the_functions_are_the_methods(small, tmp_path):
    path = bio.save(small, tmp_path / "f.parquet")
    assert bio.load(path).fingerprint() == small.fingerprint()
    with pytest.raises(DataError, match="BabblingDataset"):
        bio.save(small.frames, tmp_path / "g.parquet")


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
    junk.write_bytes(b"t_s,x\n" + os.urandom(5000))
    with pytest.raises(ForeignFileError, match="is not a Parquet dataset.*import-log") as info:
        BabblingDataset.load(junk)
    assert "damaged" not in str(info.value)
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
    for version in (b"0", b"3", b"two"):
        old = rewrite(path, tmp_path / "v.parquet", {b"nao_pointing.schema_version": version})
        with pytest.raises(SchemaVersionError, match=f"schema version {version.decode()}"):
            BabblingDataset.load(old)


def test_ours_but_a_column_missing(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    bad = rewrite(path, tmp_path / "nocol.parquet", drop="depth_m")
    with pytest.raises(ForeignFileError, match="depth_m"):
        BabblingDataset.load(bad)
    # the metadata name other joints than the columns
    joints = json.dumps(["a", "b", "c", "d"]).encode()
    bad = rewrite(path, tmp_path / "names.parquet", {b"nao_pointing.arm_joints": joints})
    with pytest.raises(ForeignFileError, match="meas_a_rad"):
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
    bad = rewrite(path, tmp_path / "body.parquet", {b"nao_pointing.head_joints": b"[1, 2]"})
    with pytest.raises(CorruptFileError, match="names its body"):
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

    monkeypatch.setattr(bschema.pq, "write_table", half_write)
    expected = DatasetFileError if error is OSError else error
    with pytest.raises(expected):
        babble(0.5, seed=9).save(path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.parquet"]


def test_an_interrupted_first_save_leaves_no_file(tmp_path, monkeypatch):
    def half_write(table, where, **kw):
        where.write(b"PAR1")
        raise KeyboardInterrupt

    monkeypatch.setattr(bschema.pq, "write_table", half_write)
    with pytest.raises(KeyboardInterrupt):
        babble(0.05).save(tmp_path / "new.parquet")
    assert list(tmp_path.iterdir()) == []


def test_save_overwrites_atomically(small, tmp_path):
    path = small.save(tmp_path / "a.parquet")
    other = babble(0.5, seed=10)
    other.save(path)
    assert BabblingDataset.load(path).fingerprint() == other.fingerprint()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.parquet"]
