"""The model file: one ``.npz``, JSON metadata inside, no pickle, written all-or-nothing.

The archive holds the learned arrays plus an entry ``__meta__``: a JSON text
with the format name and version, the model kind, the constructor parameters,
the scalar learned state and the ``nao-pointing`` version that wrote it.
Loading reads with ``allow_pickle=False`` and checks every shape before
building the model.

This module knows the layout of both kinds of model but imports neither
class: :mod:`som.map` and :mod:`som.hebbian` pass themselves in (their
``save``/``load`` call the functions here) and :mod:`som.io` is the public
face, so the imports run one way: ``_format <- map <- hebbian <- io``.
"""

from __future__ import annotations

import json
import numbers
import os
import secrets
import zipfile
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from som.errors import SomError, SomFileError, SomFormatError
from som.scaling import Standardizer

FORMAT = "nao-pointing/som"
FORMAT_VERSION = 1
MAP_KIND = "SelfOrganizingMap"
ASSOCIATION_KIND = "HebbianAssociation"
KINDS = (ASSOCIATION_KIND, MAP_KIND)
_META = "__meta__"


# som's own package_version and atomic writer: nao_kin.files has THE ones of the other
# packages, but som must not import nao_kin (som is robot-independent).
def package_version() -> str:
    """Installed version of ``nao-pointing``, or ``"unknown"`` when it is not installed.

    ``som`` keeps this copy (``nao_kin.files.package_version`` is the one of the
    other packages) because ``som`` must not import ``nao_kin``.
    """
    try:
        return metadata.version("nao-pointing")
    except metadata.PackageNotFoundError:
        return "unknown"


# ------------------------------------------------------------------ the file
def _save_npz_atomically(path: Path, payload: dict[str, np.ndarray]) -> None:
    """``np.savez`` into a fresh hidden file beside ``path``, fsync, rename over ``path``.

    ``som``'s own atomic writer (``nao_kin.files.atomic_write`` serves the other
    packages; ``som`` must not import ``nao_kin``). The temporary file is
    created by ``os.open(..., 0o666)``, so the kernel applies the process umask
    as for any new file; the umask is never read or changed. An interrupted
    save leaves the old file or none, and no temporary file.
    """
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL
    tmp = path.with_name(f".{path.name}.{secrets.token_hex(6)}.tmp")
    try:
        fd = os.open(tmp, flags, 0o666)
    except OSError as exc:
        raise SomFileError(f"cannot write to {path.parent}: {exc}") from exc
    done = False
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, **payload)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
        done = True
    except OSError as exc:
        raise SomFileError(f"cannot write {path}: {exc}") from exc
    finally:
        if not done:
            tmp.unlink(missing_ok=True)


def write_model(path: str | Path, kind: str, meta: dict, arrays: dict[str, np.ndarray]) -> Path:
    """Atomically write ``arrays`` and the JSON ``meta`` to ``path``; returns the path."""
    path = Path(path)
    header = {"format": FORMAT, "format_version": FORMAT_VERSION, "kind": kind,
              "package_version": package_version(), **meta}
    payload = {_META: np.array(json.dumps(header, sort_keys=True, default=_plain))}
    payload.update({k: np.ascontiguousarray(v) for k, v in arrays.items()})
    if path.is_dir():
        raise SomFileError(f"{path} is a directory; pass a file name such as {path / 'model.npz'}")
    _save_npz_atomically(path, payload)
    return path


def _plain(value: object) -> object:
    """JSON fallback for numpy scalars and arrays among the parameters."""
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"cannot store a {type(value).__name__} in the model metadata")


#: The first bytes of a zip archive (an ``.npz`` file is one), and of an empty one.
_ZIP_MAGIC = (b"PK\x03\x04", b"PK\x05\x06")
_NOT_OURS = "is not a model written by nao-pointing train (or som's save)"


def _first_sentence(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text.split(". ")[0].rstrip(".")


def _check_archive(path: Path) -> None:
    """Refuse a file that is not a zip archive, naming what a model file is."""
    try:
        with open(path, "rb") as f:
            head = f.read(4)
    except OSError as exc:
        raise SomFileError(f"cannot read {path}: {exc.strerror or exc}") from None
    if head not in _ZIP_MAGIC:
        raise SomFormatError(f"{path} {_NOT_OURS}: it is not an .npz archive")


def is_model_file(path: str | Path) -> bool:
    """Whether ``path`` holds a model of this format (only its metadata is read)."""
    try:
        with np.load(Path(path), allow_pickle=False) as npz:
            if _META not in npz.files:
                return False
            meta = json.loads(str(npz[_META]))
    except (OSError, ValueError, zipfile.BadZipFile, EOFError, AttributeError, TypeError):
        return False
    return isinstance(meta, dict) and meta.get("format") == FORMAT


def read_model(path: str | Path, kind: str | None = None) -> tuple[dict, dict[str, np.ndarray]]:
    """Read a file written by :func:`write_model`; with ``kind``, check that it holds one."""
    path = Path(path)
    if not path.is_file():
        raise SomFileError(f"no model file at {path}")
    _check_archive(path)
    try:
        with np.load(path, allow_pickle=False) as npz:
            arrays = {k: npz[k] for k in npz.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise SomFormatError(f"{path} is an .npz archive but not a readable model file "
                             f"(truncated or damaged?): {_first_sentence(exc)}") from None
    if _META not in arrays:
        raise SomFormatError(f"{path} {_NOT_OURS}: it is an .npz archive without {_META}")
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
    expected = [kind] if kind is not None else sorted(KINDS)
    if not isinstance(found, str) or found not in expected:
        raise SomFormatError(f"{path} holds a {found!r} model; expected one of {expected}")
    for name, arr in arrays.items():
        if arr.dtype != np.float64 or not np.isfinite(arr).all():
            raise SomFormatError(f"{path}: array {name!r} must be finite float64, got {arr.dtype}")
    return meta, arrays


# ------------------------------------------------------------ checked fields
def _array(arrays: dict, name: str, shape: tuple[int, ...], path: object) -> np.ndarray:
    arr = arrays.get(name)
    if arr is None or arr.shape != shape:
        got = None if arr is None else arr.shape
        raise SomFormatError(f"{path}: array {name!r} must have shape {shape}, got {got}")
    return arr


def _int(state: dict, name: str, path: object) -> int:
    value = state.get(name)
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise SomFormatError(f"{path}: {name} must be a non-negative int, got {value!r}")
    return value


def _build(cls: type, params: object, path: object) -> Any:
    if not isinstance(params, dict):
        raise SomFormatError(f"{path}: parameters missing")
    try:
        return cls(**params)
    except (SomError, TypeError) as exc:
        raise SomFormatError(f"{path}: stored parameters are not valid: {exc}") from exc


def _json_params(est: Any) -> dict:
    """Constructor parameters, JSON-safe (a Generator random_state is stored as None)."""
    params = est.get_params(deep=False)
    seed = params.get("random_state")
    ok = isinstance(seed, numbers.Integral) and not isinstance(seed, bool)
    params["random_state"] = int(seed) if ok else None
    return params


# ------------------------------------------------------------------ the maps
def map_record(m: Any) -> tuple[dict, np.ndarray]:
    """Metadata record and weights (n_units, n_features) of a fitted map."""
    m.check_fitted()
    return ({"params": _json_params(m), "n_features_in_": m.n_features_in_,
             "n_iter_": m.n_iter_}, m.weights_)


def map_from_record(cls: type, record: object, arrays: dict, name: str, path: object) -> Any:
    """A fitted ``cls`` (a map class) from its record and its weights ``arrays[name]``."""
    if not isinstance(record, dict):
        raise SomFormatError(f"{path}: map record missing")
    m = _build(cls, record.get("params"), path)
    dim = _int(record, "n_features_in_", path)
    return m.set_fitted_state(_array(arrays, name, (m.n_units, dim), path),
                              n_iter=_int(record, "n_iter_", path))


def save_map_file(m: Any, path: str | Path) -> Path:
    """Write a fitted map (kind :data:`MAP_KIND`)."""
    record, weights = map_record(m)
    return write_model(path, MAP_KIND, {"map": record}, {"weights": weights})


def restore_map(cls: type, meta: dict, arrays: dict, path: object) -> Any:
    """A ``cls`` map from the contents of a :data:`MAP_KIND` file."""
    return map_from_record(cls, meta.get("map"), arrays, "weights", path)


# ----------------------------------------------------------- the association
def save_association_file(h: Any, path: str | Path) -> Path:
    """Write a fitted association (kind :data:`ASSOCIATION_KIND`)."""
    h.check_fitted()
    params = _json_params(h)
    del params["input_map"], params["output_map"]
    rec_in, w_in = map_record(h.input_map)
    rec_out, w_out = map_record(h.output_map)
    meta = {"params": params, "input_map": rec_in, "output_map": rec_out, "n_iter_": h.n_iter_}
    arrays = {"input_weights": w_in, "output_weights": w_out, "raw_links": h.raw_links_,
              "activation_widths": h.activation_widths_,
              "x_mean": h.x_scaler_.mean, "x_scale": h.x_scaler_.scale,
              "y_mean": h.y_scaler_.mean, "y_scale": h.y_scaler_.scale}
    return write_model(path, ASSOCIATION_KIND, meta, arrays)


def restore_association(cls: type, map_cls: type, meta: dict, arrays: dict, path: object) -> Any:
    """A ``cls`` association (with ``map_cls`` maps) from an :data:`ASSOCIATION_KIND` file."""
    a = map_from_record(map_cls, meta.get("input_map"), arrays, "input_weights", path)
    b = map_from_record(map_cls, meta.get("output_map"), arrays, "output_weights", path)
    h = _build(cls, {**(meta.get("params") or {}), "input_map": a, "output_map": b}, path)
    raw_links = _array(arrays, "raw_links", (a.n_units, b.n_units), path)
    if (raw_links < 0).any():
        raise SomFormatError(f"{path}: Hebbian links must be non-negative")
    scalers = []
    for key, dim in (("x", a.n_features_in_), ("y", b.n_features_in_)):
        mean = _array(arrays, f"{key}_mean", (dim,), path)
        scale = _array(arrays, f"{key}_scale", (dim,), path)
        if (scale <= 0).any():
            raise SomFormatError(f"{path}: {key}_scale must be positive")
        scalers.append(Standardizer(mean.copy(), scale.copy()))
    return h.set_fitted_state(
        raw_links=raw_links, activation_widths=_array(arrays, "activation_widths", (2,), path),
        x_scaler=scalers[0], y_scaler=scalers[1], n_iter=_int(meta, "n_iter_", path))
