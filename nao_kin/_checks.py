"""Boundary checks for array arguments: convert once, check shape and values, raise clearly."""

from __future__ import annotations

import math
import numbers

import numpy as np

import nao_kin._kernels as _kernels
from nao_kin.errors import InputError, JointLimitError

#: Angles this close outside a limit (rad) are accepted as on the limit (round-off).
LIMIT_TOLERANCE_RAD = 1e-9


def as_array(
    x: object, trailing: tuple[int, ...], name: str, check_finite: bool = True
) -> np.ndarray:
    """``x`` as a float64 array whose last axes are ``trailing``, all finite.

    Parameters
    ----------
    x : array-like, shape (..., *trailing)
    trailing : tuple of int
        Required trailing shape, e.g. ``(3,)`` for points, ``(4, 4)`` for poses.
    name : str
        Argument name used in the error message.
    check_finite : bool
        Check for NaN/inf here (callers that check limits do it in that pass).

    Returns
    -------
    numpy.ndarray, float64

    Raises
    ------
    InputError
        On a wrong shape, a non-numeric input, or NaN/inf values.
    """
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be numeric, got {type(x).__name__}: {exc}") from None
    k = len(trailing)
    if a.ndim < k or a.shape[a.ndim - k:] != trailing:
        want = "(..., " + ", ".join(map(str, trailing)) + ")"
        raise InputError(f"{name} must have shape {want}, got shape {a.shape}")
    if check_finite and not np.isfinite(a).all():
        bad = int(np.count_nonzero(~np.isfinite(a)))
        raise InputError(f"{name} holds {bad} NaN or inf value(s); pass finite numbers")
    return a


def rows(a: np.ndarray) -> np.ndarray:
    """``a`` (..., k) as rows ``(m, k)``, ``m`` the product of the leading axes.

    Unlike ``reshape(-1, k)`` this also holds for ``k == 0`` (a body without
    head joints has head angles of shape ``(..., 0)``).
    """
    return a.reshape(math.prod(a.shape[:-1]), a.shape[-1])


def check_limits(
    q: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    names: tuple[str, ...],
    clip: bool,
) -> np.ndarray:
    """Check joint angles ``q`` (..., n) against limits; clamp instead when ``clip``.

    NaN and inf are rejected too.

    Raises
    ------
    InputError
        On NaN or inf.
    JointLimitError
        Naming the first offending joint, its value and its limits.
    """
    flat = rows(q)
    if clip:
        if not np.isfinite(flat).all():
            raise InputError("joint angles hold NaN or inf; pass finite numbers")
        return np.clip(q, lower, upper)
    raise_if_outside(flat, lower, upper, names)
    return q


def transposed_within_limits(
    q: np.ndarray, lower: np.ndarray, upper: np.ndarray, names: tuple[str, ...]
) -> np.ndarray:
    """Checked joint angles, transposed: ``(k, n)`` from ``q`` of shape ``(..., k)``.

    The fast path of :func:`check_limits` for the batched kinematics: one pass
    copies and checks.

    Raises
    ------
    InputError, JointLimitError
        As :func:`check_limits`.
    """
    flat = rows(np.ascontiguousarray(q))
    qT = np.empty((flat.shape[1], flat.shape[0]))
    if _kernels.transpose_count_outside(flat, lower, upper, LIMIT_TOLERANCE_RAD, qT):
        raise_if_outside(flat, lower, upper, names)
    return qT


def raise_if_outside(
    flat: np.ndarray, lower: np.ndarray, upper: np.ndarray, names: tuple[str, ...]
) -> None:
    """Raise for the first entry of ``flat`` (m, k) that is non-finite or outside its limits."""
    bad = _kernels.first_outside(flat, lower, upper, LIMIT_TOLERANCE_RAD)
    if bad < 0:
        return
    n = flat.shape[1]
    row, col = divmod(int(bad), n)
    value = flat[row, col]
    if not np.isfinite(value):
        raise InputError(f"{names[col]} is {value} in sample {row}; joint angles must be finite")
    raise JointLimitError(
        names[col], value, lower[col], upper[col],
        hint=f"sample {row} of {flat.shape[0]}; pass clip=True to clamp",
    )


def check_number(
    value: object, name: str, low: float = -math.inf, high: float = math.inf, *,
    low_open: bool = False, high_open: bool = False,
) -> float:
    """``value`` as a float, finite and within ``low``..``high`` (open ends if asked).

    Raises
    ------
    InputError
        On a non-number (bools included), NaN/inf, or a value outside the interval.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real) \
            or not math.isfinite(value):
        raise InputError(f"{name} must be a finite number, got {value!r}")
    above = value > low if low_open else value >= low
    below = value < high if high_open else value <= high
    if not (above and below):
        interval = f"{'(' if low_open else '['}{low}, {high}{')' if high_open else ']'}"
        raise InputError(f"{name} must be in {interval}, got {value!r}")
    return float(value)


def check_count(value: object, name: str, low: int = 1) -> int:
    """``value`` as an int ``>= low`` (bools refused).

    Raises
    ------
    InputError
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < low:
        raise InputError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def broadcast_rows(a: np.ndarray, lead: tuple[int, ...], name: str) -> np.ndarray:
    """``a`` (..., k) broadcast to ``lead + (k,)`` and flattened to rows ``(prod(lead), k)``.

    Raises
    ------
    InputError
        If it does not broadcast to the targets' leading shape.
    """
    want = lead + a.shape[-1:]
    try:
        return np.broadcast_to(a, want).reshape(-1, a.shape[-1])
    except ValueError:
        raise InputError(f"{name} of shape {a.shape} does not broadcast to the targets' "
                         f"{want}") from None


def common_lead(*named: tuple[str, np.ndarray]) -> tuple[int, ...]:
    """The broadcast of the arrays' leading shapes (all axes but the last).

    Parameters
    ----------
    *named : (str, ndarray)
        Each array with its argument name.

    Raises
    ------
    InputError
        If the leading axes do not broadcast.
    """
    try:
        return np.broadcast_shapes(*(a.shape[:-1] for _, a in named))
    except ValueError:
        shapes = " and ".join(f"{n} {a.shape}" for n, a in named)
        raise InputError(f"{shapes} do not broadcast over their leading axes") from None

