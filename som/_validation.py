"""Checks at the boundary: parameters, options, arrays and random states.

Inner functions trust what these return: float64, C-contiguous, finite,
of the checked shape.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np

from som.errors import SomDataError, SomParameterError

RandomState = int | np.random.Generator | np.random.SeedSequence | None


def check_option(value: object, name: str, valid: Sequence[str]) -> str:
    """Return ``value`` if it is one of ``valid``, else raise listing them."""
    if not isinstance(value, str) or value not in valid:
        raise SomParameterError(
            f"{name}={value!r} is not a valid option; choose one of {sorted(valid)}"
        )
    return value


def check_bool(value: object, name: str) -> bool:
    """Return ``value`` as a ``bool`` if it is ``True`` or ``False`` (numpy's too)."""
    if not isinstance(value, bool | np.bool_):
        raise SomParameterError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def check_int(value: object, name: str, minimum: int = 1) -> int:
    """Return ``value`` as an ``int`` if it is an integer ``>= minimum``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise SomParameterError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise SomParameterError(f"{name} must be an integer >= {minimum}, got {value}")
    return int(value)


def check_float(
    value: object,
    name: str,
    low: float = 0.0,
    high: float = np.inf,
    low_open: bool = True,
    high_open: bool = False,
) -> float:
    """Return ``value`` as a ``float`` inside the interval, else raise.

    The interval is ``(low, high]`` by default; ``low_open``/``high_open``
    choose the brackets.
    """
    lo, hi = "(" if low_open else "[", ")" if high_open else "]"
    interval = f"{lo}{low:g}, {high:g}{hi}"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SomParameterError(f"{name} must be a number in {interval}, got {value!r}")
    v = float(value)
    below = v <= low if low_open else v < low
    above = v >= high if high_open else v > high
    if not np.isfinite(v) or below or above:
        raise SomParameterError(f"{name} must be a number in {interval}, got {v!r}")
    return v


def check_schedule(
    n_iterations: object,
    learning_rate: object,
    learning_rate_end: object,
    sigma: object,
    sigma_end: object,
    anneal_start: object,
) -> tuple[int, float, float, float, float, float]:
    """Check a map's training schedule; return it as ``(int, float, ...)`` in the same order.

    ``n_iterations >= 1``; ``learning_rate`` in (0, 1]; ``learning_rate_end`` in
    (0, learning_rate]; ``sigma > 0``; ``sigma_end`` in (0, sigma];
    ``anneal_start`` in [0, 1].
    """
    n = check_int(n_iterations, "n_iterations")
    eta = check_float(learning_rate, "learning_rate", 0.0, 1.0)
    eta_end = check_float(learning_rate_end, "learning_rate_end", 0.0, eta)
    s = check_float(sigma, "sigma")
    s_end = check_float(sigma_end, "sigma_end", 0.0, s)
    start = check_float(anneal_start, "anneal_start", 0.0, 1.0, low_open=False)
    return n, eta, eta_end, s, s_end, start


def check_schedule_kind(
    schedule: object, time_constant: object, valid: Sequence[str]
) -> tuple[str, float]:
    """Check a schedule's name (one of ``valid``) and its time constant (> 0, iterations)."""
    return (check_option(schedule, "schedule", valid),
            check_float(time_constant, "schedule_time_constant"))


def check_random_state(random_state: RandomState) -> np.random.Generator:
    """A ``numpy.random.Generator`` from ``None``, an int seed, a SeedSequence or a Generator."""
    if isinstance(random_state, np.random.Generator):
        return random_state
    if random_state is None or isinstance(random_state, np.random.SeedSequence):
        return np.random.default_rng(random_state)
    if isinstance(random_state, numbers.Integral) and not isinstance(random_state, bool):
        if random_state < 0:
            raise SomParameterError(f"random_state must be >= 0, got {random_state}")
        return np.random.default_rng(int(random_state))
    raise SomParameterError(
        "random_state must be None, a non-negative int, a numpy.random.SeedSequence or a "
        f"numpy.random.Generator, got {type(random_state).__name__}"
    )


def check_data(X: object, name: str = "X", n_features: int | None = None) -> np.ndarray:
    """Validate a data matrix.

    Parameters
    ----------
    X : array-like, shape (n_samples, n_features)
        Data; a 1-D array is read as one sample.
    name : str
        Name used in error messages.
    n_features : int, optional
        Required number of columns (the dimension the model was fitted on).

    Returns
    -------
    ndarray, shape (n_samples, n_features)
        float64, C-contiguous, finite, at least one row.
    """
    try:
        arr = np.asarray(X, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise SomDataError(
            f"{name} must be a numeric array, got {type(X).__name__}: {exc}"
        ) from exc
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2:
        raise SomDataError(f"{name} must have shape (n_samples, n_features), got {arr.shape}")
    if arr.shape[0] == 0 or arr.shape[1] == 0:
        raise SomDataError(f"{name} is empty (shape {arr.shape}); pass at least one sample")
    if n_features is not None and arr.shape[1] != n_features:
        raise SomDataError(
            f"{name} has {arr.shape[1]} features but the model was fitted on {n_features}"
        )
    if not np.isfinite(arr).all():
        bad = int(np.count_nonzero(~np.isfinite(arr).all(axis=1)))
        raise SomDataError(f"{name} has {bad} row(s) with NaN or inf; drop or fill them first")
    return np.ascontiguousarray(arr)


def check_paired(X: np.ndarray, Y: np.ndarray) -> None:
    """Raise unless ``X`` and ``Y`` have the same number of rows."""
    if X.shape[0] != Y.shape[0]:
        raise SomDataError(
            f"X and Y must have the same number of samples, got {X.shape[0]} and {Y.shape[0]}"
        )
