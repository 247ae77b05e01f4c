"""Per-frame records of a babbling session, the body's names, and the flat columns they make.

:class:`Frames` holds one row per camera frame, detected or not, as named
arrays; :class:`BodyLayout` holds the names a dataset carries of its body (its
registry name, arm joints and head joints), from which the flat column names
of files follow (:meth:`BodyLayout.columns`, the Parquet schema in
``docs/babbling.md``). A layout needs no body object: datasets load without one.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, fields

import numpy as np

from babbling._validate import check_names
from babbling.errors import DataError
from nao_kin.model import ARM_JOINTS, HEAD_JOINTS

_XYZ = ("x", "y", "z")
#: Fields of :class:`Frames` with one column per arm joint, per head joint, per axis.
ARM_FIELDS = ("arm_cmd_rad", "arm_meas_rad")
HEAD_FIELDS = ("head_true_rad", "head_meas_rad")
_WIDTHS = {"t_s": 0, "hand_true_m": 3, "marker_true_m": 3, "marker_est_m": 3, "uv_px": 2,
           "depth_m": 0, "status": 0}


def _shape(name: str, arrays: dict, n: int) -> tuple[int, ...]:
    """The shape field ``name`` must have, given the other arrays (the first of a group sets it)."""
    for group in (ARM_FIELDS, HEAD_FIELDS):
        if name in group:
            first = arrays[group[0]]
            ok = first.ndim == 2 and (first.shape[1] >= 1 or group is HEAD_FIELDS)
            return (n, first.shape[1]) if ok else (n, -1)
    width = _WIDTHS[name]
    return (n,) if width == 0 else (n, width)


#: The derived boolean column written beside ``status`` (a detection code, below).
DETECTED_COLUMN = "detected"
#: Status codes of a detection: ``FrameStatus.DETECTED`` (0) and ``FrameStatus.OUTLIER``
#: (6, a wrong detection far from the marker; it still enters ``X``).
DETECTED_CODE, OUTLIER_CODE = 0, 6


@dataclass(frozen=True)
class BodyLayout:
    """The names of a dataset's body: registry name, arm joints, head joints.

    Attributes
    ----------
    name : str
        The body's registry name (``nao_kin.bodies.get_body(name)`` gives the body).
    arm_joints : tuple of str
        The babbling joints, in the order of ``Y`` and the arm columns.
    head_joints : tuple of str
        Pan then tilt joint of the camera (empty for a fixed camera).
    """

    name: str
    arm_joints: tuple[str, ...]
    head_joints: tuple[str, ...]

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise DataError(f"a body name must be a non-empty string, got {self.name!r}")
        object.__setattr__(self, "arm_joints",
                           check_names(self.arm_joints, "arm_joints", allow_empty=False))
        object.__setattr__(self, "head_joints", check_names(self.head_joints, "head_joints"))
        shared = sorted(set(self.arm_joints) & set(self.head_joints))
        if shared:
            raise DataError(f"joints {shared} are named as both arm and head joints")

    @classmethod
    def of(cls, body) -> BodyLayout:
        """The layout of a :class:`nao_kin.body.Body`."""
        return cls(body.name, tuple(body.arm_joints), tuple(body.head_joints))

    def to_dict(self) -> dict:
        """``{"name": ..., "arm_joints": [...], "head_joints": [...]}`` (JSON-ready)."""
        return {"name": self.name, "arm_joints": list(self.arm_joints),
                "head_joints": list(self.head_joints)}

    def columns(self) -> dict[str, tuple[str, ...]]:
        """Field of :class:`Frames` -> the flat column names it is stored as, in file order."""
        arm, head = self.arm_joints, self.head_joints
        return {
            "t_s": ("t_s",),
            "arm_cmd_rad": tuple(f"cmd_{j}_rad" for j in arm),
            "arm_meas_rad": tuple(f"meas_{j}_rad" for j in arm),
            "head_true_rad": tuple(f"true_{j}_rad" for j in head),
            "head_meas_rad": tuple(f"meas_{j}_rad" for j in head),
            "hand_true_m": tuple(f"hand_true_{a}_m" for a in _XYZ),
            "marker_true_m": tuple(f"marker_true_{a}_m" for a in _XYZ),
            "marker_est_m": tuple(f"marker_est_{a}_m" for a in _XYZ),
            "uv_px": ("u_px", "v_px"),
            "depth_m": ("depth_m",),
            "status": ("status",),
        }


#: The Nao's names: the layout of every schema-1 file and the default of real logs.
NAO_LAYOUT = BodyLayout("nao", ARM_JOINTS, HEAD_JOINTS)


@dataclass(frozen=True, eq=False, repr=False)
class Frames:
    """One row per camera frame, in time order; arrays are read-only float64 (status int8).

    Attributes
    ----------
    t_s : shape (n,)
        Frame time (s), strictly increasing.
    arm_cmd_rad, arm_meas_rad : shape (n, n_arm)
        Commanded and measured (encoder) arm joints, in the body's arm-joint order.
    head_true_rad, head_meas_rad : shape (n, n_head)
        Real and measured head angles, pan then tilt (width 0 for a fixed camera).
    hand_true_m, marker_true_m : shape (n, 3)
        True hand point and marker centre, base frame.
    marker_est_m : shape (n, 3)
        The camera's estimate of the marker centre, base frame; NaN where not detected.
    uv_px : shape (n, 2)
        True projection of the marker centre; NaN behind the camera.
    depth_m : shape (n,)
        True marker depth along the optical axis.
    status : shape (n,), int8
        :class:`babbling.observation.FrameStatus` codes; 0 (detected) and 6
        (detected, but a gross outlier) are detections.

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
        arrays = {}
        for f in fields(self):
            dtype = np.int8 if f.name == "status" else np.float64
            value = getattr(self, f.name)
            arrays[f.name] = (np.array(value, dtype=dtype) if copy
                              else np.ascontiguousarray(value, dtype=dtype))
        n = arrays["t_s"].shape[0] if arrays["t_s"].ndim else 0
        for name, a in arrays.items():
            want = _shape(name, arrays, n)
            if a.shape != want:
                text = "(n,)" if len(want) == 1 else f"(n, {want[1]})"
                if name == ARM_FIELDS[0]:
                    text = "(n, n_arm) with n_arm >= 1"
                elif name == HEAD_FIELDS[0]:
                    text = "(n, n_head)"
                if a.ndim and a.shape[0] != n and a.shape[1:] == want[1:]:
                    raise DataError(f"Frames.{name} has {a.shape[0]} rows, t_s has {n}")
                raise DataError(f"Frames.{name} must have shape {text}, got {a.shape}")
            a.flags.writeable = False
            object.__setattr__(self, name, a)

    def __repr__(self) -> str:
        return f"Frames(n={self.n}, detected={int(self.detected.sum())})"

    @property
    def n(self) -> int:
        """Number of frames."""
        return self.t_s.shape[0]

    @property
    def n_arm(self) -> int:
        """Number of arm joints (columns of the arm arrays)."""
        return self.arm_meas_rad.shape[1]

    @property
    def n_head(self) -> int:
        """Number of head joints (0 for a fixed camera)."""
        return self.head_meas_rad.shape[1]

    @property
    def detected(self) -> np.ndarray:
        """Boolean mask of the detections (outliers included), shape (n,)."""
        return (self.status == DETECTED_CODE) | (self.status == OUTLIER_CODE)

    @property
    def outlier(self) -> np.ndarray:
        """Boolean mask of the detections that are gross outliers, shape (n,)."""
        return self.status == OUTLIER_CODE

    def check_layout(self, layout: BodyLayout) -> None:
        """Raise :class:`DataError` unless the arrays have one column per joint of ``layout``."""
        if (self.n_arm, self.n_head) != (len(layout.arm_joints), len(layout.head_joints)):
            raise DataError(
                f"frames have {self.n_arm} arm and {self.n_head} head columns, but body "
                f"{layout.name!r} has arm joints {layout.arm_joints} and head joints "
                f"{layout.head_joints}"
            )

    @staticmethod
    def empty(n: int, layout: BodyLayout) -> dict:
        """Keyword arrays of ``n`` unknown (NaN) frames, to fill in what a log does give."""
        out = {}
        for name, cols in layout.columns().items():
            shape = (n,) if name in ("t_s", "depth_m", "status") else (n, len(cols))
            out[name] = np.full(shape, np.nan) if name != "status" else np.zeros(n, np.int8)
        return out

    def take(self, rows: slice) -> Frames:
        """The frames of ``rows`` (a slice), as new Frames."""
        return Frames(**{f.name: getattr(self, f.name)[rows] for f in fields(self)})

    def columns(self, layout: BodyLayout) -> dict[str, np.ndarray]:
        """Flat columns, name -> 1-D array, in file order (``detected`` after ``status``)."""
        self.check_layout(layout)
        out: dict[str, np.ndarray] = {}
        for name, cols in layout.columns().items():
            a = getattr(self, name)
            if a.ndim == 1:
                out[cols[0]] = a
            else:
                for k, col in enumerate(cols):
                    out[col] = np.ascontiguousarray(a[:, k])
        out[DETECTED_COLUMN] = self.detected
        return out

    @classmethod
    def from_columns(cls, columns: dict[str, np.ndarray], layout: BodyLayout) -> Frames:
        """Inverse of :meth:`columns` (``detected`` is ignored: it derives from ``status``)."""
        names = layout.columns()
        missing = [c for cols in names.values() for c in cols if c not in columns]
        if missing:
            raise DataError(f"columns {missing} are missing")
        kwargs = {}
        n = len(columns["t_s"])
        for name, cols in names.items():
            parts = [np.asarray(columns[c]) for c in cols]
            if name in ("t_s", "depth_m", "status"):
                kwargs[name] = parts[0]
            else:
                kwargs[name] = np.stack(parts, axis=1) if parts else np.empty((n, 0))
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
