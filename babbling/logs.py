"""Real robots too: a Nao's babbling log (e.g. exported from NAOqi) as a :class:`BabblingDataset`.

A log gives, per row, the marker position the robot estimated (torso frame)
and the four measured arm joints, optionally the time and a detected flag.
The arrays are checked the same way as synthetic data: shapes, finite values
in the detected rows, strictly increasing time, plausible units, joint limits.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from babbling.config import default_model
from babbling.dataset import BabblingDataset
from babbling.errors import DataError, DatasetFileError
from babbling.frames import Frames
from babbling.observation import FrameStatus
from nao_kin import ARM_JOINTS

#: Length and angle units a log may use, with their factor to SI.
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3}
ANGLE_UNITS = {"rad": 1.0, "deg": np.pi / 180.0}
#: Joint angles this far outside a limit (rad) are clamped to it (sensor
#: round-off at the mechanical stops); farther is an error.
LIMIT_SLACK_RAD = 0.05
#: A marker farther than this from the torso origin (m) cannot be on the Nao's hand.
MAX_REACH_M = 1.0

#: CSV column for each quantity, by default: the names of the Parquet file's
#: measured columns, so that an exported dataset reads back as it is.
CSV_COLUMNS = {
    "t": "t_s",
    "marker_x": "marker_est_x_m",
    "marker_y": "marker_est_y_m",
    "marker_z": "marker_est_z_m",
    **{j: f"meas_{j}_rad" for j in ARM_JOINTS},
    "detected": "detected",
}
#: Quantities a CSV log may lack.
CSV_OPTIONAL = ("t", "detected")


def from_arrays(
    marker_xyz: object,
    joints: object,
    t: object | None = None,
    *,
    detected: object | None = None,
    frame_rate_hz: float = 30.0,
    length_unit: str = "m",
    angle_unit: str = "rad",
) -> BabblingDataset:
    """A dataset from a robot's logged arrays.

    Parameters
    ----------
    marker_xyz : array-like, shape (n, 3)
        Estimated marker positions in the torso frame (x forward, y left, z
        up), in ``length_unit``; rows not detected may hold NaN.
    joints : array-like, shape (n, 4)
        Measured LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll, in
        ``angle_unit``. Angles up to 0.05 rad past a limit are clamped to it.
    t : array-like, shape (n,), optional
        Time stamps (s), strictly increasing; by default ``arange(n) / frame_rate_hz``.
    detected : array-like of bool, shape (n,), optional
        Which rows are detections; all of them by default.
    frame_rate_hz : float
        Used only when ``t`` is None.
    length_unit : {"m", "mm"}
    angle_unit : {"rad", "deg"}

    Returns
    -------
    BabblingDataset
        ``source == "real"``; quantities a log does not give are NaN.

    Raises
    ------
    DataError
        On wrong shapes, non-finite values in detected rows, unordered time,
        implausible units, or joints outside the limits.
    """
    if length_unit not in LENGTH_UNITS:
        raise DataError(f"length_unit must be one of {list(LENGTH_UNITS)}, got {length_unit!r}")
    if angle_unit not in ANGLE_UNITS:
        raise DataError(f"angle_unit must be one of {list(ANGLE_UNITS)}, got {angle_unit!r}")
    p = _matrix(marker_xyz, "marker_xyz", 3) * LENGTH_UNITS[length_unit]
    q = _matrix(joints, "joints", 4) * ANGLE_UNITS[angle_unit]
    n = p.shape[0]
    if q.shape[0] != n:
        raise DataError(f"marker_xyz has {n} rows but joints has {q.shape[0]}")
    det = np.ones(n, bool) if detected is None else _flags(detected, n)
    if t is None:
        if not (isinstance(frame_rate_hz, (int, float)) and 0 < frame_rate_hz < np.inf):
            raise DataError(f"frame_rate_hz must be a positive number, got {frame_rate_hz!r}")
        t_s = np.arange(n) / float(frame_rate_hz)
    else:
        t_s = _vector(t, "t", n)
        if not np.isfinite(t_s).all():
            raise DataError("t holds NaN or inf; every row needs a time stamp (s)")
        bad = np.flatnonzero(np.diff(t_s) <= 0)
        if bad.size:
            k = int(bad[0])
            raise DataError(
                f"t must increase strictly (rows in time order): row {k + 1} has t = "
                f"{t_s[k + 1]!r} after {t_s[k]!r}; sort the log by time"
            )
    _check_rows(p, "marker_xyz", det)
    _check_rows(q, "joints", det)
    reach = np.linalg.norm(p[det], axis=1)
    if reach.size and reach.max() > MAX_REACH_M:
        k = int(np.flatnonzero(det)[np.argmax(reach)])
        hint = "; is the log in millimetres? pass length_unit='mm'" if reach.max() > 10 else ""
        raise DataError(
            f"marker_xyz row {k} is {reach.max():.3g} m from the torso, beyond any hand "
            f"position (< {MAX_REACH_M} m){hint}"
        )
    q = _clamp_joints(q, det, angle_unit)
    cols = Frames.empty_like_real(n)
    cols["t_s"] = t_s
    cols["arm_meas_rad"] = q
    cols["marker_est_m"] = np.where(det[:, None], p, np.nan)
    cols["status"] = np.where(det, FrameStatus.DETECTED, FrameStatus.UNKNOWN).astype(np.int8)
    return BabblingDataset(Frames(**cols), source="real")


def from_csv(
    path: str | Path,
    columns: Mapping[str, str] | None = None,
    *,
    delimiter: str = ",",
    **kwargs: object,
) -> BabblingDataset:
    """A dataset from a robot's CSV log (one header row, then one row per frame).

    Parameters
    ----------
    path : str or Path
    columns : mapping, optional
        Which CSV column holds each quantity, overriding :data:`CSV_COLUMNS`
        for the keys given: ``t``, ``marker_x``, ``marker_y``, ``marker_z``,
        ``LShoulderPitch``, ``LShoulderRoll``, ``LElbowYaw``, ``LElbowRoll``,
        ``detected``. ``t`` and ``detected`` may be absent from the file.
    delimiter : str
    **kwargs
        Passed to :func:`from_arrays` (``length_unit``, ``angle_unit``,
        ``frame_rate_hz``).

    Raises
    ------
    DatasetFileError
        If the file cannot be read as CSV.
    DataError
        On unknown keys, missing or non-numeric columns, or invalid values.
    """
    import pyarrow as pa
    import pyarrow.csv as pcsv

    names = dict(CSV_COLUMNS)
    if columns is not None:
        unknown = sorted(set(columns) - set(CSV_COLUMNS))
        if unknown:
            raise DataError(f"unknown column keys {unknown}; valid: {list(CSV_COLUMNS)}")
        names.update(columns)
    path = Path(path)
    if not path.is_file():
        raise DatasetFileError(f"CSV log {str(path)!r} does not exist or is not a file")
    try:
        table = pcsv.read_csv(path, parse_options=pcsv.ParseOptions(delimiter=delimiter))
    except (pa.ArrowInvalid, OSError) as exc:
        raise DatasetFileError(f"cannot read {str(path)!r} as CSV: {exc}") from None
    header = table.column_names
    missing = [names[k] for k in names if k not in CSV_OPTIONAL and names[k] not in header]
    if missing:
        raise DataError(
            f"{str(path)!r} lacks column(s) {missing}; its header is {header}. "
            "Map your names with columns={'marker_x': 'your_name', ...}"
        )

    def column(key: str) -> np.ndarray | None:
        if names[key] not in header:
            return None
        values = table.column(names[key]).to_numpy(zero_copy_only=False)
        if key == "detected":
            return values
        try:
            return np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError):
            raise DataError(f"column {names[key]!r} of {str(path)!r} is not numeric") from None

    marker = np.stack([column(k) for k in ("marker_x", "marker_y", "marker_z")], axis=1)
    joints = np.stack([column(j) for j in ARM_JOINTS], axis=1)
    return from_arrays(marker, joints, column("t"), detected=column("detected"), **kwargs)


def _matrix(x: object, name: str, width: int) -> np.ndarray:
    try:
        a = np.array(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DataError(f"{name} must be numeric, got {type(x).__name__}: {exc}") from None
    if a.ndim != 2 or a.shape[1] != width or a.shape[0] == 0:
        raise DataError(f"{name} must have shape (n, {width}) with n >= 1, got {a.shape}")
    return a


def _vector(x: object, name: str, n: int) -> np.ndarray:
    try:
        a = np.array(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DataError(f"{name} must be numeric, got {type(x).__name__}: {exc}") from None
    if a.shape != (n,):
        raise DataError(f"{name} must have shape ({n},), got {a.shape}")
    return a


def _flags(x: object, n: int) -> np.ndarray:
    a = np.asarray(x)
    if a.shape != (n,):
        raise DataError(f"detected must have shape ({n},), got {a.shape}")
    if a.dtype == bool:
        return a.copy()
    if a.dtype.kind in "iuf" and np.isin(a, (0, 1)).all():
        return a.astype(bool)
    raise DataError("detected must hold booleans (or 0/1)")


def _check_rows(a: np.ndarray, name: str, det: np.ndarray) -> None:
    bad = det & ~np.isfinite(a).all(axis=1)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise DataError(
            f"{name} row {k} holds NaN or inf in a detected row; drop the row or mark it "
            "not detected"
        )


def _clamp_joints(q: np.ndarray, det: np.ndarray, angle_unit: str) -> np.ndarray:
    m = default_model()
    lo, hi = m.arm_lower, m.arm_upper
    with np.errstate(invalid="ignore"):
        outside = det[:, None] & ((q < lo - LIMIT_SLACK_RAD) | (q > hi + LIMIT_SLACK_RAD))
    if outside.any():
        row, col = (int(v[0]) for v in np.nonzero(outside))
        hint = "; are they in degrees? pass angle_unit='deg'" if (
            angle_unit == "rad" and np.nanmax(np.abs(q)) > 2 * np.pi) else ""
        raise DataError(
            f"joints row {row}: {m.arm_joints[col]} = {q[row, col]:.4f} rad is outside the "
            f"limits [{lo[col]:.4f}, {hi[col]:.4f}]{hint}"
        )
    return np.clip(q, lo, hi)
