"""Per-frame records of a babbling session, and their flat column names.

:class:`Frames` holds one row per camera frame, detected or not, as named
arrays; :data:`COLUMNS` names the flat columns they map to in files (the
Parquet schema in ``docs/babbling.md``).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, fields

import numpy as np

from babbling.errors import DataError
from nao_kin import ARM_JOINTS, HEAD_JOINTS

_XYZ = ("x", "y", "z")

#: Field of :class:`Frames` -> the flat column names it is stored as, in file order.
COLUMNS: dict[str, tuple[str, ...]] = {
    "t_s": ("t_s",),
    "arm_cmd_rad": tuple(f"cmd_{j}_rad" for j in ARM_JOINTS),
    "arm_meas_rad": tuple(f"meas_{j}_rad" for j in ARM_JOINTS),
    "head_true_rad": tuple(f"true_{j}_rad" for j in HEAD_JOINTS),
    "head_meas_rad": tuple(f"meas_{j}_rad" for j in HEAD_JOINTS),
    "hand_true_m": tuple(f"hand_true_{a}_m" for a in _XYZ),
    "marker_true_m": tuple(f"marker_true_{a}_m" for a in _XYZ),
    "marker_est_m": tuple(f"marker_est_{a}_m" for a in _XYZ),
    "uv_px": ("u_px", "v_px"),
    "depth_m": ("depth_m",),
    "status": ("status",),
}
#: The derived boolean column written beside ``status`` (``status == 0``).
DETECTED_COLUMN = "detected"


@dataclass(frozen=True, eq=False, repr=False)
class Frames:
    """One row per camera frame, in time order; arrays are read-only float64 (status int8).

    Attributes
    ----------
    t_s : shape (n,)
        Frame time (s), strictly increasing.
    arm_cmd_rad, arm_meas_rad : shape (n, 4)
        Commanded and measured (encoder) arm joints, :data:`nao_kin.ARM_JOINTS` order.
    head_true_rad, head_meas_rad : shape (n, 2)
        Real and measured [HeadYaw, HeadPitch].
    hand_true_m, marker_true_m : shape (n, 3)
        True hand point and marker centre, torso frame.
    marker_est_m : shape (n, 3)
        The camera's estimate of the marker centre, torso frame; NaN where not detected.
    uv_px : shape (n, 2)
        True projection of the marker centre; NaN behind the camera.
    depth_m : shape (n,)
        True marker depth along the optical axis.
    status : shape (n,), int8
        :class:`babbling.observation.FrameStatus` codes; 0 is a detection.

    Unknown quantities (e.g. the true positions in a real robot's log) are NaN.
    """

    t_s: np.ndarray
    arm_cmd_rad: np.ndarray
    arm_meas_rad: np.ndarray
    head_true_rad: np.ndarray
    head_meas_rad: np.ndarray
    hand_true_m: np.ndarray
    marker_true_m: np.ndarray
    marker_est_m: np.ndarray
    uv_px: np.ndarray
    depth_m: np.ndarray
    status: np.ndarray

    def __post_init__(self) -> None:
        self._freeze(copy=True)

    @classmethod
    def adopt(cls, **arrays: np.ndarray) -> Frames:
        """Frames that take over freshly made arrays without copying them.

        The arrays become read-only; use it only for arrays nobody else
        writes to (the session's own results). The constructor copies.
        """
        names = [f.name for f in fields(cls)]
        if sorted(arrays) != sorted(names):
            raise DataError(f"Frames needs exactly the arrays {names}, got {sorted(arrays)}")
        obj = object.__new__(cls)
        for name, value in arrays.items():
            object.__setattr__(obj, name, value)
        obj._freeze(copy=False)
        return obj

    def _freeze(self, copy: bool) -> None:
        """Check shapes, convert (copying if asked or needed) and make the arrays read-only."""
        n = None
        for f in fields(self):
            width = len(COLUMNS[f.name])
            dtype = np.int8 if f.name == "status" else np.float64
            value = getattr(self, f.name)
            a = np.array(value, dtype=dtype) if copy else np.ascontiguousarray(value, dtype=dtype)
            ok = a.ndim == 1 if width == 1 else (a.ndim == 2 and a.shape[1] == width)
            if not ok:
                want = "(n,)" if width == 1 else f"(n, {width})"
                raise DataError(f"Frames.{f.name} must have shape {want}, got {a.shape}")
            if n is None:
                n = a.shape[0]
            elif a.shape[0] != n:
                raise DataError(f"Frames.{f.name} has {a.shape[0]} rows, t_s has {n}")
            a.flags.writeable = False
            object.__setattr__(self, f.name, a)

    def __repr__(self) -> str:
        return f"Frames(n={self.n}, detected={int(self.detected.sum())})"

    @property
    def n(self) -> int:
        """Number of frames."""
        return self.t_s.shape[0]

    @property
    def detected(self) -> np.ndarray:
        """Boolean mask of the detections, shape (n,)."""
        return self.status == 0

    @classmethod
    def empty_like_real(cls, n: int) -> dict:
        """Keyword arrays of ``n`` unknown (NaN) frames, to fill in what a log does give."""
        out = {}
        for name, cols in COLUMNS.items():
            shape = (n,) if len(cols) == 1 else (n, len(cols))
            out[name] = np.full(shape, np.nan) if name != "status" else np.zeros(n, np.int8)
        return out

    def take(self, rows: slice) -> Frames:
        """The frames of ``rows`` (a slice), as new Frames."""
        return Frames(**{f.name: getattr(self, f.name)[rows] for f in fields(self)})

    def columns(self) -> dict[str, np.ndarray]:
        """Flat columns, name -> 1-D array, in file order (``detected`` after ``status``)."""
        out: dict[str, np.ndarray] = {}
        for name, cols in COLUMNS.items():
            a = getattr(self, name)
            if len(cols) == 1:
                out[cols[0]] = a
            else:
                for k, col in enumerate(cols):
                    out[col] = np.ascontiguousarray(a[:, k])
        out[DETECTED_COLUMN] = self.detected
        return out

    @classmethod
    def from_columns(cls, columns: dict[str, np.ndarray]) -> Frames:
        """Inverse of :meth:`columns` (``detected`` is ignored: it derives from ``status``)."""
        missing = [c for cols in COLUMNS.values() for c in cols if c not in columns]
        if missing:
            raise DataError(f"columns {missing} are missing")
        kwargs = {}
        for name, cols in COLUMNS.items():
            parts = [np.asarray(columns[c]) for c in cols]
            kwargs[name] = parts[0] if len(cols) == 1 else np.stack(parts, axis=1)
        return cls(**kwargs)

    def digest(self) -> str:
        """SHA-256 (hex) over every array's bytes, in field order (for bit-identity checks)."""
        h = hashlib.sha256()
        for f in fields(self):
            a = np.ascontiguousarray(getattr(self, f.name))
            h.update(f.name.encode())
            h.update(str(a.shape).encode())
            h.update(a.tobytes())
        return h.hexdigest()
