"""Checks for configuration values: convert once, raise :class:`ConfigError` with what is wrong.

Each helper returns the value in canonical form (``float``, ``int``, tuples of
floats), so that a validated configuration compares and serializes the same
however it was spelled.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence

from babbling.errors import ConfigError


def check_float(
    value: object,
    name: str,
    low: float = 0.0,
    high: float = math.inf,
    low_open: bool = True,
    high_open: bool = False,
) -> float:
    """``value`` as a finite ``float`` in the interval (``(low, high]`` by default)."""
    lo, hi = "(" if low_open else "[", ")" if high_open else "]"
    interval = f"{lo}{low:g}, {high:g}{hi}"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(f"{name} must be a number in {interval}, got {value!r}")
    v = float(value)
    below = v <= low if low_open else v < low
    above = v >= high if high_open else v > high
    if not math.isfinite(v) or below or above:
        raise ConfigError(f"{name} must be a number in {interval}, got {v!r}")
    return v


def check_int(value: object, name: str, minimum: int = 0) -> int:
    """``value`` as an ``int`` ``>= minimum`` (``bool`` is refused)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ConfigError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def check_bool(value: object, name: str) -> bool:
    """``value`` if it is a ``bool``."""
    if not isinstance(value, bool):
        raise ConfigError(f"{name} must be True or False, got {value!r}")
    return value


def check_option(value: object, name: str, valid: Sequence[str]) -> str:
    """``value`` if it is one of ``valid``, else raise listing them."""
    if not isinstance(value, str) or value not in valid:
        raise ConfigError(f"{name}={value!r} is not a valid option; choose one of {list(valid)}")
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
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or len(value) != size:
        raise ConfigError(f"{name} must be a number or a sequence of {size} numbers, got {value!r}")
    return tuple(
        check_float(v, f"{name}[{k}]", low, high, low_open=low_open) for k, v in enumerate(value)
    )


def check_ranges(
    value: object,
    name: str,
    joints: Sequence[str],
    lower: Sequence[float],
    upper: Sequence[float],
) -> tuple[tuple[float, float], ...]:
    """Per-joint ``(low, high)`` ranges (rad), non-empty and inside the joint limits.

    Parameters
    ----------
    value : sequence of ``len(joints)`` pairs of numbers
    joints : sequence of str
        Joint names, for the messages.
    lower, upper : sequence of float
        The joint limits (rad).
    """
    n = len(joints)
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or len(value) != n:
        raise ConfigError(
            f"{name} must hold {n} (low, high) pairs in the order {tuple(joints)}, got {value!r}"
        )
    out = []
    for joint, pair, lo_lim, hi_lim in zip(joints, value, lower, upper, strict=True):
        if isinstance(pair, (str, bytes)) or not isinstance(pair, Sequence) or len(pair) != 2:
            raise ConfigError(f"{name} for {joint} must be a (low, high) pair, got {pair!r}")
        lo = check_float(pair[0], f"{name} low of {joint}", -math.inf, math.inf)
        hi = check_float(pair[1], f"{name} high of {joint}", -math.inf, math.inf)
        if not lo < hi:
            raise ConfigError(
                f"{name} for {joint} is empty: low {lo:.4f} >= high {hi:.4f} rad; give low < high"
            )
        if lo < lo_lim - 1e-9 or hi > hi_lim + 1e-9:
            raise ConfigError(
                f"{name} for {joint} is [{lo:.4f}, {hi:.4f}] rad, outside the joint limits "
                f"[{lo_lim:.4f}, {hi_lim:.4f}]; choose a sub-range of the limits"
            )
        out.append((lo, hi))
    return tuple(out)


def check_posture(
    value: object,
    name: str,
    joints: Sequence[str],
    lower: Sequence[float],
    upper: Sequence[float],
    bounds: str = "the joint limits",
) -> tuple[float, ...]:
    """Joint angles (rad), one per joint, inside ``[lower, upper]`` (named ``bounds``)."""
    vec = check_vector(value, name, len(joints), -math.inf, math.inf)
    for joint, v, lo, hi in zip(joints, vec, lower, upper, strict=True):
        if v < lo - 1e-9 or v > hi + 1e-9:
            raise ConfigError(
                f"{name}: {joint} = {v:.4f} rad is outside {bounds} [{lo:.4f}, {hi:.4f}]"
            )
    return vec
