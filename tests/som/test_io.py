"""Saving and loading: round trips, atomic writes, and validation of what is read."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import som
from som import (
    HebbianAssociation,
    SelfOrganizingMap,
    SomFileError,
    SomFormatError,
)
from som.io import FORMAT_VERSION, package_version


@pytest.fixture(scope="module")
def model(pairs):
    maps = [SelfOrganizingMap(5, 4, n_iterations=800, topology="hexagonal"),
            SelfOrganizingMap(4, 5, n_iterations=800, init="pca")]
    return HebbianAssociation(*maps, random_state=1, activation="gaussian",
                              link_normalization="row", standardize=True).fit(*pairs)


def test_association_round_trip_gives_identical_predictions(model, pairs, tmp_path):
    X, Y = pairs
    path = model.save(tmp_path / "model.npz")
    back = HebbianAssociation.load(path)
    for readout in ("winner", "weighted"):
        assert np.array_equal(back.predict(X, readout=readout), model.predict(X, readout=readout))
    assert np.array_equal(back.links_, model.links_)
    assert back.get_params(deep=True) | {"input_map": None, "output_map": None} == (
        model.get_params(deep=True) | {"input_map": None, "output_map": None})
    # Learning goes on identically from the loaded copy.
    back.partial_fit(X[:100], Y[:100])
    model_copy = HebbianAssociation.load(path).partial_fit(X[:100], Y[:100])
    assert np.array_equal(back.raw_links_, model_copy.raw_links_)


def test_map_round_trip(pairs, tmp_path):
    X, _ = pairs
    m = SelfOrganizingMap(3, 7, n_iterations=500, random_state=np.random.default_rng(0)).fit(X)
    back = som.load(m.save(tmp_path / "map.npz"))
    assert isinstance(back, SelfOrganizingMap)
    assert back.weights_.tobytes() == m.weights_.tobytes()
    assert np.array_equal(back.predict(X), m.predict(X))
    assert back.random_state is None  # a Generator cannot be stored; the rest can
    assert (back.n_iter_, back.n_features_in_) == (500, 3)


def test_numpy_typed_parameters_are_stored_as_plain_json(pairs, tmp_path):
    maps = [SelfOrganizingMap(np.int64(3), 3, n_iterations=np.int64(200)) for _ in range(2)]
    h = HebbianAssociation(*maps, activation="gaussian", hebbian_rate=np.float32(0.02),
                           activation_width=np.array([0.05, 0.5]), random_state=np.int64(4))
    h.fit(*pairs)
    back = HebbianAssociation.load(h.save(tmp_path / "np.npz"))
    assert back.activation_width == [0.05, 0.5] and back.random_state == 4
    assert np.array_equal(back.predict(pairs[0]), h.predict(pairs[0]))


def test_file_holds_json_metadata_and_no_pickle(model, tmp_path):
    path = model.save(tmp_path / "m.npz")
    with np.load(path, allow_pickle=False) as npz:
        meta = json.loads(str(npz["__meta__"]))
        assert all(npz[k].dtype != object for k in npz.files)
    assert meta["kind"] == "HebbianAssociation"
    assert meta["format_version"] == FORMAT_VERSION
    assert meta["package_version"] == package_version()
    assert meta["params"]["activation"] == "gaussian"
    assert meta["input_map"]["params"]["topology"] == "hexagonal"


def test_save_is_atomic_and_overwrites(model, tmp_path):
    path = tmp_path / "m.npz"
    path.write_bytes(b"old")
    model.save(path)
    assert [p.name for p in tmp_path.iterdir()] == ["m.npz"]  # no temporary file left
    assert HebbianAssociation.load(path).n_iter_ == model.n_iter_


def test_an_interrupted_save_leaves_the_old_file_and_no_temporary(model, tmp_path, monkeypatch):
    path = tmp_path / "m.npz"
    path.write_bytes(b"old")

    def fail(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez", fail)
    with pytest.raises(KeyboardInterrupt):
        model.save(path)
    assert [p.name for p in tmp_path.iterdir()] == ["m.npz"]
    assert path.read_bytes() == b"old"


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o077, 0o002])
def test_saved_files_get_the_umask_mode_and_the_umask_stays(tmp_path, umask):
    # In a child process: setting a umask here would change the test process's.
    code = (
        "import os, sys, numpy as np; from som import SelfOrganizingMap; "
        f"os.umask({umask}); "
        "m = SelfOrganizingMap(2, 2, n_iterations=5).fit(np.zeros((3, 2))); "
        "p = m.save(sys.argv[1]); "
        "print(oct(os.stat(p).st_mode & 0o777), oct(os.umask(0)))"
    )
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "map.npz")],
                         cwd=Path(__file__).resolve().parents[2], capture_output=True,
                         text=True, check=True)
    assert out.stdout.split() == [oct(0o666 & ~umask), oct(umask)]


def _rewrite(src, dst, change):
    """Copy a model file, letting ``change(meta, arrays)`` edit it on the way."""
    with np.load(src, allow_pickle=False) as npz:
        arrays = {k: npz[k] for k in npz.files}
    meta = json.loads(str(arrays.pop("__meta__")))
    change(meta, arrays)
    np.savez(dst, __meta__=np.array(json.dumps(meta)), **arrays)
    return dst


@pytest.mark.parametrize("change, match", [
    (lambda m, a: m.update(format_version=FORMAT_VERSION + 1), "format version"),
    (lambda m, a: m.update(format="other"), "is not a nao-pointing/som file"),
    (lambda m, a: m.update(kind="SelfOrganizingMap"), "expected one of"),
    (lambda m, a: a.update(raw_links=a["raw_links"][:, :3]), "raw_links"),
    (lambda m, a: a.update(raw_links=-a["raw_links"]), "non-negative"),
    (lambda m, a: a.update(input_weights=a["input_weights"][:-1]), "input_weights"),
    (lambda m, a: a.update(x_scale=np.zeros_like(a["x_scale"])), "x_scale"),
    (lambda m, a: a.update(links=np.array([np.nan])), "finite float64"),
    (lambda m, a: m["params"].update(readout="best"), "stored parameters are not valid"),
    (lambda m, a: m["input_map"].update(n_iter_=-1), "n_iter_"),
])
def test_corrupt_files_raise_format_errors(model, tmp_path, change, match):
    path = _rewrite(model.save(tmp_path / "good.npz"), tmp_path / "bad.npz", change)
    with pytest.raises(SomFormatError, match=match):
        HebbianAssociation.load(path)


def test_unreadable_or_missing_files(tmp_path):
    with pytest.raises(SomFileError, match="no model file"):
        som.load(tmp_path / "missing.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(SomFormatError, match="not a model written by .* not an .npz archive"):
        som.load(tmp_path / "junk.npz")
    (tmp_path / "text.npz").write_text("hello\n")
    with pytest.raises(SomFormatError) as info:
        som.load(tmp_path / "text.npz")
    assert "allow_pickle" not in str(info.value)
    good = SelfOrganizingMap(2, 2, n_iterations=5).fit(np.zeros((3, 2))).save(tmp_path / "g.npz")
    (tmp_path / "cut.npz").write_bytes(good.read_bytes()[:40])
    with pytest.raises(SomFormatError, match="truncated or damaged"):
        som.load(tmp_path / "cut.npz")
    with zipfile.ZipFile(tmp_path / "empty.npz", "w"):
        pass
    with pytest.raises(SomFormatError, match="__meta__"):
        som.load(tmp_path / "empty.npz")
    np.savez(tmp_path / "obj.npz", __meta__=np.array([{"a": 1}], dtype=object))
    with pytest.raises(SomFormatError):
        som.load(tmp_path / "obj.npz")
    with pytest.raises(SomFileError, match="is a directory"):
        SelfOrganizingMap(2, 2, n_iterations=5).fit(np.zeros((3, 2))).save(tmp_path)
