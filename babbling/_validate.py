"""The input checks of ``babbling``: convert once, raise with what is wrong and how to fix it.

Scalars and configuration values raise :class:`~babbling.errors.ConfigError`
by default (pass ``error=DataError`` for data); arrays raise
:class:`~babbling.errors.DataError`. Each helper returns the value in
canonical form (``float``, ``int``, tuples of floats, float64 arrays), so that
a validated configuration compares and serializes the same however it was
spelled.

Checks against a body come in pairs: a body-free check on construction (types,
signs, non-empty ranges) and a ``*_for_body`` check at babble time (one value
per joint of the body, inside its limits), whose messages name the body and
the joint.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence

import numpy as np

from babbling.errors import BabblingError, ConfigError, DataError

# ------------------------------------------------------------------ scalars


def check_float(
    value: object,
    name: str,
    low: float = 0.0,
    high: float = math.inf,
    low_open: bool = True,
    high_open: bool = False,
    error: type[BabblingError] = ConfigError,
) -> float:
    """``value`` as a finite ``float`` in the interval (``(low, high]`` by default)."""
    v = float(value) if isinstance(value, numbers.Real) and not isinstance(value, bool) else None
    if v is not None and math.isfinite(v) and _inside(v, low, high, low_open, high_open):
        return v
    lo, hi = "(" if low_open else "[", ")" if high_open else "]"
    raise error(f"{name} must be a number in {lo}{low:g}, {high:g}{hi}, got {value!r}")


def _inside(v: float, low: float, high: float, low_open: bool, high_open: bool) -> bool:
    """Whether ``v`` lies in the interval with the given open ends."""
    above_low = v > low if low_open else v >= low
    below_high = v < high if high_open else v <= high
    return above_low and below_high


def check_int(value: object, name: str, minimum: int = 0,
              error: type[BabblingError] = ConfigError) -> int:
    """``value`` as an ``int`` ``>= minimum`` (``bool`` is refused)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise error(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def check_bool(value: object, name: str) -> bool:
    """``value`` if it is a ``bool``."""
    if not isinstance(value, bool):
        raise ConfigError(f"{name} must be True or False, got {value!r}")
    return value


def check_option(value: object, name: str, valid: Sequence[str],
                 error: type[BabblingError] = ConfigError) -> str:
    """``value`` if it is one of ``valid``, else raise listing them."""
    if not isinstance(value, str) or value not in valid:
        raise error(f"{name}={value!r} is not a valid option; choose one of {list(valid)}")
    return value


def check_instance(value: object, name: str, cls: type) -> object:
    """``value`` if it is a ``cls``."""
    if not isinstance(value, cls):
        raise ConfigError(f"{name} must be a {cls.__name__}, got {type(value).__name__}")
    return value


def check_pair(value: object, name: str) -> tuple:
    """``value`` as a tuple of two items (a list or tuple of length 2)."""
    if isinstance(value, (str, bytes)) or not isinstance(value, (tuple, list)) or len(value) != 2:
        raise ConfigError(f"{name} must be a pair of numbers, got {value!r}")
    return tuple(value)


def check_names(value: object, name: str, allow_empty: bool = True) -> tuple[str, ...]:
    """A tuple of distinct non-empty strings (joint names)."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or not all(
        isinstance(v, str) and v for v in value
    ):
        raise DataError(f"{name} must be a sequence of non-empty names, got {value!r}")
    if len(set(value)) != len(value) or (not value and not allow_empty):
        raise DataError(f"{name} must hold distinct names (at least one), got {tuple(value)}")
    return tuple(value)


# ---------------------------------------------------------- numbers per joint


def _sequence(value: object, name: str, size: int | None) -> Sequence:
    what = "numbers" if size is None else f"{size} numbers"
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or (
        len(value) == 0 if size is None else len(value) != size
    ):
        raise ConfigError(f"{name} must be a number or a sequence of {what}, got {value!r}")
    return value


def check_vector(
    value: object,
    name: str,
    size: int,
    low: float = 0.0,
    high: float = math.inf,
    low_open: bool = True,
) -> tuple[float, ...]:
    """A tuple of ``size`` floats, each in ``(low, high]``; a single number is repeated."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        value = (value,) * size
    return tuple(check_float(v, f"{name}[{k}]", low, high, low_open=low_open)
                 for k, v in enumerate(_sequence(value, name, size)))


def check_per_joint(
    value: object, name: str, low: float = 0.0, high: float = math.inf
) -> float | tuple[float, ...]:
    """One number for all joints (a ``float``) or one per joint (a tuple), each in ``(low, high]``.

    How many joints there are is the body's business: :func:`per_joint_for_body`
    checks the count and expands a single number.
    """
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return check_float(value, name, low, high)
    return tuple(check_float(v, f"{name}[{k}]", low, high)
                 for k, v in enumerate(_sequence(value, name, None)))


def per_joint_for_body(value: float | tuple[float, ...], name: str, joints: Sequence[str],
                       body_name: str) -> tuple[float, ...]:
    """A :func:`check_per_joint` value as one float per joint of the body."""
    if isinstance(value, float):
        return (value,) * len(joints)
    if len(value) != len(joints):
        raise ConfigError(
            f"{name} gives {len(value)} values, but body {body_name!r} babbles with "
            f"{len(joints)} joints {tuple(joints)}; give one number, or one per joint"
        )
    return value


def check_posture(value: object, name: str) -> tuple[float, ...]:
    """Joint angles (rad), finite, at least one; their count is checked against a body later."""
    return tuple(check_float(v, f"{name}[{k}]", -math.inf, math.inf)
                 for k, v in enumerate(_sequence(value, name, None)))


def posture_for_body(
    value: tuple[float, ...],
    name: str,
    joints: Sequence[str],
    lower: Sequence[float],
    upper: Sequence[float],
    body_name: str,
    bounds: str = "the joint limits",
) -> tuple[float, ...]:
    """One angle per joint of the body, inside ``[lower, upper]`` (named ``bounds``)."""
    if len(value) != len(joints):
        raise ConfigError(
            f"{name} gives {len(value)} angles, but body {body_name!r} has {len(joints)} "
            f"joints {tuple(joints)}; give one angle per joint"
        )
    for joint, v, lo, hi in zip(joints, value, lower, upper, strict=True):
        if v < lo - 1e-9 or v > hi + 1e-9:
            raise ConfigError(
                f"{name} for body {body_name!r}: {joint} = {v:.4f} rad is outside {bounds} "
                f"[{lo:.4f}, {hi:.4f}]"
            )
    return value


def check_range(value: object, name: str, low: float = -math.inf, high: float = math.inf
                ) -> tuple[float, float]:
    """A non-empty ``(low, high)`` pair of floats inside ``[low, high]``."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or len(value) != 2:
        raise ConfigError(f"{name} must be a (low, high) pair, got {value!r}")
    a = check_float(value[0], f"{name} low", low, high, low_open=False)
    b = check_float(value[1], f"{name} high", low, high, low_open=False)
    if not a < b:
        raise ConfigError(f"{name} is empty: low {a:.4f} >= high {b:.4f}; give low < high")
    return (a, b)


def check_ranges(value: object, name: str) -> tuple[tuple[float, float], ...]:
    """Per-joint ``(low, high)`` ranges (rad), each non-empty; at least one."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or not value:
        raise ConfigError(f"{name} must hold one (low, high) pair per joint, got {value!r}")
    return tuple(check_range(pair, f"{name}[{k}]") for k, pair in enumerate(value))


def ranges_for_body(
    value: tuple[tuple[float, float], ...],
    name: str,
    joints: Sequence[str],
    lower: Sequence[float],
    upper: Sequence[float],
    body_name: str,
) -> tuple[tuple[float, float], ...]:
    """:func:`check_ranges` ranges, one per joint of the body, inside its joint limits."""
    if len(value) != len(joints):
        raise ConfigError(
            f"{name} must hold {len(joints)} (low, high) pairs for body {body_name!r}, in the "
            f"order {tuple(joints)}; got {len(value)}"
        )
    for joint, (lo, hi), lo_lim, hi_lim in zip(joints, value, lower, upper, strict=True):
        if lo < lo_lim - 1e-9 or hi > hi_lim + 1e-9:
            raise ConfigError(
                f"{name} for {joint} of body {body_name!r} is [{lo:.4f}, {hi:.4f}] rad, outside "
                f"the joint limits [{lo_lim:.4f}, {hi_lim:.4f}]; choose a sub-range of the limits"
            )
    return value


# ------------------------------------------------------------------- arrays


def as_matrix(x: object, name: str, width: int, min_rows: int = 0,
              finite: bool = False) -> np.ndarray:
    """``x`` as a new float64 array of shape ``(n, width)`` with ``n >= min_rows``."""
    try:
        a = np.array(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DataError(f"{name} must be numeric, got {type(x).__name__}: {exc}") from None
    if a.ndim != 2 or a.shape[1] != width or a.shape[0] < min_rows:
        rows = f" with n >= {min_rows}" if min_rows else ""
        raise DataError(f"{name} must have shape (n, {width}){rows}, got {a.shape}")
    if finite and not np.isfinite(a).all():
        raise DataError(f"{name} holds NaN or inf; pass finite values")
    return a


def as_vector(x: object, name: str, n: int) -> np.ndarray:
    """``x`` as a new float64 array of shape ``(n,)``."""
    try:
        a = np.array(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DataError(f"{name} must be numeric, got {type(x).__name__}: {exc}") from None
    if a.shape != (n,):
        raise DataError(f"{name} must have shape ({n},), got {a.shape}")
    return a


def as_flags(x: object, name: str, n: int) -> np.ndarray:
    """``x`` as a new boolean array of shape ``(n,)`` (booleans, or 0 and 1)."""
    a = np.asarray(x)
    if a.shape != (n,):
        raise DataError(f"{name} must have shape ({n},), got {a.shape}")
    if a.dtype == bool:
        return a.copy()
    if a.dtype.kind in "iuf" and np.isin(a, (0, 1)).all():
        return a.astype(bool)
    raise DataError(f"{name} must hold booleans (or 0/1)")
