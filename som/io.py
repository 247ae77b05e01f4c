"""Saving and loading fitted models: one ``.npz`` file, JSON metadata inside, no pickle.

The archive holds the learned arrays plus an entry ``__meta__``: a JSON text
with the format name and version, the model kind, the constructor parameters,
the scalar learned state and the ``nao-pointing`` version that wrote it.
Files are written to a temporary file in the target's folder and renamed into
place, so an interrupted save leaves the old file or none. Loading reads with
``allow_pickle=False`` and checks every shape before building the model.
"""

from __future__ import annotations

import json
import numbers
import os
import tempfile
import zipfile
from importlib import metadata
from pathlib import Path

import numpy as np

from som.errors import SomError, SomFileError, SomFormatError
from som.hebbian import HebbianAssociation
from som.map import SelfOrganizingMap
from som.scaling import Standardizer

FORMAT = "nao-pointing/som"
FORMAT_VERSION = 1
_META = "__meta__"


def package_version() -> str:
    """Installed version of ``nao-pointing``, or ``"unknown"`` when it is not installed."""
    try:
        return metadata.version("nao-pointing")
    except metadata.PackageNotFoundError:
        return "unknown"


# ------------------------------------------------------------------ the file
def write_model(path: str | Path, kind: str, meta: dict, arrays: dict[str, np.ndarray]) -> Path:
    """Atomically write ``arrays`` and the JSON ``meta`` to ``path``; returns the path."""
    path = Path(path)
    header = {"format": FORMAT, "format_version": FORMAT_VERSION, "kind": kind,
              "package_version": package_version(), **meta}
    payload = {_META: np.array(json.dumps(header, sort_keys=True, default=_plain))}
    payload.update({k: np.ascontiguousarray(v) for k, v in arrays.items()})
    if path.is_dir():
        raise SomFileError(f"{path} is a directory; pass a file name such as {path / 'model.npz'}")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise SomFileError(f"cannot write to {path.parent}: {exc}") from exc
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, **payload)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise SomFileError(f"cannot write {path}: {exc}") from exc
        raise
    return path


def _plain(value: object) -> object:
    """JSON fallback for numpy scalars and arrays among the parameters."""
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"cannot store a {type(value).__name__} in the model metadata")


def read_model(path: str | Path, kind: str | None = None) -> tuple[dict, dict[str, np.ndarray]]:
    """Read a file written by :func:`write_model`; with ``kind``, check that it holds one."""
    path = Path(path)
    if not path.is_file():
        raise SomFileError(f"no model file at {path}")
    try:
        with np.load(path, allow_pickle=False) as npz:
            arrays = {k: npz[k] for k in npz.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise SomFormatError(f"{path} is not a readable .npz model file: {exc}") from exc
    if _META not in arrays:
        raise SomFormatError(f"{path} has no {_META} entry; it was not written by som")
    try:
        meta = json.loads(str(arrays.pop(_META)))
    except (json.JSONDecodeError, TypeError) as exc:
        raise SomFormatError(f"{path}: metadata is not valid JSON: {exc}") from exc
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise SomFormatError(f"{path} is not a {FORMAT} file")
    version = meta.get("format_version")
    if not isinstance(version, int) or not 1 <= version <= FORMAT_VERSION:
        raise SomFormatError(
            f"{path} has format version {version!r}, this som reads 1..{FORMAT_VERSION}; "
            f"it was written by nao-pointing {meta.get('package_version')}, upgrade to read it"
        )
    found = meta.get("kind")
    expected = [kind] if kind is not None else sorted(_KINDS)
    if not isinstance(found, str) or found not in expected:
        raise SomFormatError(f"{path} holds a {found!r} model; expected one of {expected}")
    for name, arr in arrays.items():
        if arr.dtype != np.float64 or not np.isfinite(arr).all():
            raise SomFormatError(f"{path}: array {name!r} must be finite float64, got {arr.dtype}")
    return meta, arrays


def _array(arrays: dict, name: str, shape: tuple[int, ...], path: object) -> np.ndarray:
    arr = arrays.get(name)
    if arr is None or arr.shape != shape:
        got = None if arr is None else arr.shape
        raise SomFormatError(f"{path}: array {name!r} must have shape {shape}, got {got}")
    return arr


def _build(cls: type, params: object, path: object) -> object:
    if not isinstance(params, dict):
        raise SomFormatError(f"{path}: parameters missing")
    try:
        return cls(**params)
    except (SomError, TypeError) as exc:
        raise SomFormatError(f"{path}: stored parameters are not valid: {exc}") from exc


def _int(state: dict, name: str, path: object) -> int:
    value = state.get(name)
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise SomFormatError(f"{path}: {name} must be a non-negative int, got {value!r}")
    return value


def _json_params(est: object) -> dict:
    """Constructor parameters, JSON-safe (a Generator random_state is stored as None)."""
    params = est.get_params(deep=False)
    seed = params.get("random_state")
    ok = isinstance(seed, numbers.Integral) and not isinstance(seed, bool)
    params["random_state"] = int(seed) if ok else None
    return params


# ------------------------------------------------------------------ the maps
def _map_record(m: SelfOrganizingMap) -> tuple[dict, np.ndarray]:
    m._check_fitted("weights_")
    return ({"params": _json_params(m), "n_features_in_": m.n_features_in_,
             "n_iter_": m.n_iter_}, m.weights_)


def _map_from_record(record: object, arrays: dict, name: str, path: object) -> SelfOrganizingMap:
    """A fitted map from its metadata record and its weights ``arrays[name]``."""
    if not isinstance(record, dict):
        raise SomFormatError(f"{path}: map record missing")
    m = _build(SelfOrganizingMap, record.get("params"), path)
    dim = _int(record, "n_features_in_", path)
    m.weights_ = _array(arrays, name, (m.n_units, dim), path).copy()
    m.n_features_in_ = dim
    m.n_iter_ = _int(record, "n_iter_", path)
    return m


def save_map(m: SelfOrganizingMap, path: str | Path) -> Path:
    """Write a fitted :class:`SelfOrganizingMap`."""
    record, weights = _map_record(m)
    return write_model(path, "SelfOrganizingMap", {"map": record}, {"weights": weights})


def load_map(path: str | Path) -> SelfOrganizingMap:
    """Read a :class:`SelfOrganizingMap` written by :func:`save_map`."""
    return _restore_map(*read_model(path, "SelfOrganizingMap"), path)


def _restore_map(meta: dict, arrays: dict, path: object) -> SelfOrganizingMap:
    return _map_from_record(meta.get("map"), arrays, "weights", path)


# ----------------------------------------------------------- the association
def save_association(h: HebbianAssociation, path: str | Path) -> Path:
    """Write a fitted :class:`HebbianAssociation`."""
    h._check_fitted("links_")
    params = _json_params(h)
    del params["input_map"], params["output_map"]
    rec_in, w_in = _map_record(h.input_map)
    rec_out, w_out = _map_record(h.output_map)
    meta = {"params": params, "input_map": rec_in, "output_map": rec_out, "n_iter_": h.n_iter_}
    arrays = {"input_weights": w_in, "output_weights": w_out, "raw_links": h.raw_links_,
              "activation_widths": h.activation_widths_,
              "x_mean": h.x_scaler_.mean, "x_scale": h.x_scaler_.scale,
              "y_mean": h.y_scaler_.mean, "y_scale": h.y_scaler_.scale}
    return write_model(path, "HebbianAssociation", meta, arrays)


def load_association(path: str | Path) -> HebbianAssociation:
    """Read a :class:`HebbianAssociation` written by :func:`save_association`."""
    return _restore_association(*read_model(path, "HebbianAssociation"), path)


def _restore_association(meta: dict, arrays: dict, path: object) -> HebbianAssociation:
    a = _map_from_record(meta.get("input_map"), arrays, "input_weights", path)
    b = _map_from_record(meta.get("output_map"), arrays, "output_weights", path)
    params = meta.get("params")
    h = _build(HebbianAssociation, {**(params or {}), "input_map": a, "output_map": b}, path)
    h.raw_links_ = _array(arrays, "raw_links", (a.n_units, b.n_units), path).copy()
    if (h.raw_links_ < 0).any():
        raise SomFormatError(f"{path}: Hebbian links must be non-negative")
    h.activation_widths_ = _array(arrays, "activation_widths", (2,), path).copy()
    scalers = []
    for key, dim in (("x", a.n_features_in_), ("y", b.n_features_in_)):
        mean = _array(arrays, f"{key}_mean", (dim,), path)
        scale = _array(arrays, f"{key}_scale", (dim,), path)
        if (scale <= 0).any():
            raise SomFormatError(f"{path}: {key}_scale must be positive")
        scalers.append(Standardizer(mean.copy(), scale.copy()))
    h.x_scaler_, h.y_scaler_ = scalers
    h.n_iter_ = _int(meta, "n_iter_", path)
    h._refresh_links()
    return h


def load(path: str | Path) -> SelfOrganizingMap | HebbianAssociation:
    """Read either kind of model, whichever the file holds."""
    meta, arrays = read_model(path)
    return _KINDS[meta["kind"]](meta, arrays, path)


_KINDS = {"HebbianAssociation": _restore_association, "SelfOrganizingMap": _restore_map}
