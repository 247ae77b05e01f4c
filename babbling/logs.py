"""Real robots too: a babbling log (e.g. a Nao's, exported from NAOqi) as per-frame records.

A log gives, per row, the marker position the robot estimated (its base
frame) and the measured arm joints, optionally the time and a detected flag.
The arrays are checked the same way as synthetic data: shapes, finite values
in the detected rows, strictly increasing time, plausible units, and, when
the joint limits are given, the limits. The joints are named by a
:class:`~babbling.frames.BodyLayout` (the Nao's by default); no body object is
needed. :meth:`babbling.BabblingDataset.from_arrays` and
:meth:`~babbling.BabblingDataset.from_csv` turn the records into a dataset.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from babbling._validate import as_flags, as_matrix, as_vector, check_float, check_option
from babbling.errors import DataError, DatasetFileError
from babbling.frames import NAO_LAYOUT, BodyLayout, Frames
from babbling.log_format import ANGLE_UNITS, LENGTH_UNITS, csv_columns
from babbling.observation import FrameStatus

#: Joint angles this far outside a limit (rad) are clamped to it (sensor
#: round-off at the mechanical stops); farther is an error.
LIMIT_SLACK_RAD = 0.05
#: A marker farther than this from the base frame's origin (m) cannot be on a hand.
MAX_REACH_M = 2.0
#: Quantities a CSV log may lack.
CSV_OPTIONAL = ("t", "detected")


def log_frames(
    marker_xyz: object,
    joints: object,
    t: object | None = None,
    *,
    detected: object | None = None,
    frame_rate_hz: float = 30.0,
    length_unit: str = "m",
    angle_unit: str = "rad",
    layout: BodyLayout | None = None,
    limits_rad: object | None = None,
) -> Frames:
    """Per-frame records from a robot's logged arrays.

    Parameters
    ----------
    marker_xyz : array-like, shape (n, 3)
        Estimated marker positions in the base frame (the Nao's torso: x
        forward, y left, z up), in ``length_unit``; rows not detected may hold NaN.
    joints : array-like, shape (n, n_arm)
        Measured arm joints in ``layout.arm_joints`` order (the Nao's:
        LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll), in ``angle_unit``.
    t : array-like, shape (n,), optional
        Time stamps (s), strictly increasing; by default ``arange(n) / frame_rate_hz``.
    detected : array-like of bool, shape (n,), optional
        Which rows are detections; all of them by default.
    frame_rate_hz : float
        Used only when ``t`` is None.
    length_unit : {"m", "mm"}
    angle_unit : {"rad", "deg"}
    layout : BodyLayout, optional
        The body's names (``BodyLayout.of(body)``); the Nao's by default.
    limits_rad : array-like, shape (n_arm, 2), optional
        The joints' limits ``[lower, upper]`` (e.g. ``np.column_stack([body.arm_lower,
        body.arm_upper])``). Given, angles up to 0.05 rad past a limit are
        clamped to it and farther ones raise; without them, angles beyond
        2 pi raise (a log in degrees).

    Returns
    -------
    Frames
        Quantities a log does not give are NaN; undetected rows have status
        ``UNKNOWN``.

    Raises
    ------
    DataError
        On wrong shapes, non-finite values in detected rows, unordered time,
        implausible units, or joints outside the limits.
    """
    layout = NAO_LAYOUT if layout is None else layout
    if not isinstance(layout, BodyLayout):
        raise DataError(f"layout must be a BodyLayout, got {layout!r}")
    check_option(length_unit, "length_unit", list(LENGTH_UNITS), error=DataError)
    check_option(angle_unit, "angle_unit", list(ANGLE_UNITS), error=DataError)
    n_arm = len(layout.arm_joints)
    p = as_matrix(marker_xyz, "marker_xyz", 3, min_rows=1) * LENGTH_UNITS[length_unit]
    q = as_matrix(joints, "joints", n_arm, min_rows=1) * ANGLE_UNITS[angle_unit]
    n = p.shape[0]
    if q.shape[0] != n:
        raise DataError(f"marker_xyz has {n} rows but joints has {q.shape[0]}")
    det = np.ones(n, bool) if detected is None else as_flags(detected, "detected", n)
    if t is None:
        rate = check_float(frame_rate_hz, "frame_rate_hz", 0, 1e6, error=DataError)
        t_s = np.arange(n) / rate
    else:
        t_s = _times(t, n)
    _check_rows(p, "marker_xyz", det)
    _check_rows(q, "joints", det)
    reach = np.linalg.norm(p[det], axis=1)
    if reach.size and reach.max() > MAX_REACH_M:
        k = int(np.flatnonzero(det)[np.argmax(reach)])
        hint = "; is the log in millimetres? pass length_unit='mm'" if reach.max() > 10 else ""
        raise DataError(
            f"marker_xyz row {k} is {reach.max():.3g} m from the base frame's origin, beyond "
            f"any hand position (< {MAX_REACH_M} m){hint}"
        )
    q = _check_joints(q, det, angle_unit, layout, limits_rad)
    cols = Frames.empty(n, layout)
    cols["t_s"] = t_s
    cols["arm_meas_rad"] = q
    cols["marker_est_m"] = np.where(det[:, None], p, np.nan)
    cols["status"] = np.where(det, FrameStatus.DETECTED, FrameStatus.UNKNOWN).astype(np.int8)
    return Frames(**cols)


def read_csv_log(
    path: str | Path,
    columns: Mapping[str, str] | None = None,
    *,
    delimiter: str = ",",
    layout: BodyLayout | None = None,
) -> dict[str, np.ndarray | None]:
    """The arrays of a robot's CSV log (one header row, then one row per frame).

    Parameters
    ----------
    path : str or Path
    columns : mapping, optional
        Which CSV column holds each quantity, overriding :func:`csv_columns`
        for the keys given: ``t``, ``marker_x``, ``marker_y``, ``marker_z``,
        the arm joints' names, ``detected``. ``t`` and ``detected`` may be
        absent from the file.
    delimiter : str
    layout : BodyLayout, optional
        Names the arm joints (the Nao's by default).

    Returns
    -------
    dict
        ``marker_xyz``, ``joints``, ``t`` and ``detected`` (None when absent):
        the arguments of :func:`log_frames`.

    Raises
    ------
    DatasetFileError
        If the file cannot be read as CSV.
    DataError
        On unknown keys, missing or non-numeric columns.
    """
    import pyarrow as pa
    import pyarrow.csv as pcsv

    arm = (NAO_LAYOUT if layout is None else layout).arm_joints
    defaults = csv_columns(arm)
    names = dict(defaults)
    if columns is not None:
        unknown = sorted(set(columns) - set(defaults))
        if unknown:
            raise DataError(f"unknown column keys {unknown}; valid: {list(defaults)}")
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
    return {"marker_xyz": marker, "joints": np.stack([column(j) for j in arm], axis=1),
            "t": column("t"), "detected": column("detected")}


def _times(t: object, n: int) -> np.ndarray:
    t_s = as_vector(t, "t", n)
    if not np.isfinite(t_s).all():
        raise DataError("t holds NaN or inf; every row needs a time stamp (s)")
    bad = np.flatnonzero(np.diff(t_s) <= 0)
    if bad.size:
        k = int(bad[0])
        raise DataError(
            f"t must increase strictly (rows in time order): row {k + 1} has t = "
            f"{t_s[k + 1]:.9g} s after {t_s[k]:.9g} s; sort the log by time"
        )
    return t_s


def _check_rows(a: np.ndarray, name: str, det: np.ndarray) -> None:
    bad = det & ~np.isfinite(a).all(axis=1)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise DataError(
            f"{name} row {k} holds NaN or inf in a detected row; drop the row or mark it "
            "not detected"
        )


def _check_joints(q: np.ndarray, det: np.ndarray, angle_unit: str, layout: BodyLayout,
                  limits_rad: object | None) -> np.ndarray:
    """Clamp to the limits (raise beyond the slack), or without limits refuse |q| > 2 pi."""
    if limits_rad is None:
        lo = np.full(q.shape[1], -2 * np.pi)
        hi = -lo
        slack, what = 0.0, "beyond 2 pi"
    else:
        limits = as_matrix(limits_rad, "limits_rad", 2, finite=True)
        if limits.shape[0] != q.shape[1]:
            raise DataError(f"limits_rad must have shape ({q.shape[1]}, 2), got {limits.shape}")
        lo, hi = limits[:, 0], limits[:, 1]
        slack, what = LIMIT_SLACK_RAD, "outside the limits"
    with np.errstate(invalid="ignore"):
        outside = det[:, None] & ((q < lo - slack) | (q > hi + slack))
    if outside.any():
        row, col = (int(v[0]) for v in np.nonzero(outside))
        hint = "; are they in degrees? pass angle_unit='deg'" if (
            angle_unit == "rad" and np.nanmax(np.abs(q)) > 2 * np.pi) else ""
        raise DataError(
            f"joints row {row}: {layout.arm_joints[col]} = {q[row, col]:.4f} rad is {what} "
            f"[{lo[col]:.4f}, {hi[col]:.4f}]{hint}"
        )
    return q if limits_rad is None else np.clip(q, lo, hi)
