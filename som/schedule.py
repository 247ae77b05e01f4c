"""Learning-rate and neighbourhood-spread schedules: ``"paper"`` and ``"inverse_time"``.

``"paper"`` (the default): the paper holds the learning rate and the Gaussian
spread constant for the first half of the iterations and then "anneals them
exponentially"; it gives neither the end values nor the exact curve. Here the
value falls geometrically from ``start`` at the first annealed iteration to
``end`` at the last one::

    v(t) = start                                       t <  t0
    v(t) = start * (end / start) ** ((t - t0) / (T - 1 - t0))   t0 <= t < T
    v(t) = end                                          t >= T (partial_fit beyond the schedule)

with ``T`` the number of iterations and ``t0 = floor(anneal_start * T)``.

``"inverse_time"``: the choice of the authors' own public SOM library
(guidoschillaci/SOMs, C++; a fact about it, none of its code), never printed in
the paper: from the first iteration on::

    v(t) = start / (1 + t / tau)           tau = time_constant (the library: 500 iterations)

so ``v(0) = start`` and ``v(tau) = start / 2``; no end value and no hold phase
(``end`` and ``anneal_start`` play no part). Iterations ``t >= T`` get the
last iteration's value, as above.
"""

from __future__ import annotations

import numpy as np

#: The schedule names (:func:`schedule_values`).
SCHEDULES = ("inverse_time", "paper")
#: ``tau`` of the authors' library's inverse-time schedule, in iterations.
INVERSE_TIME_CONSTANT = 500.0


def annealed(
    start: float,
    end: float,
    n_iterations: int,
    steps: np.ndarray,
    anneal_start: float = 0.5,
) -> np.ndarray:
    """Values of a hold-then-exponential schedule at the given iteration numbers.

    Parameters
    ----------
    start, end : float
        Value during the hold phase and at the last iteration (both > 0).
    n_iterations : int
        Length ``T`` of the schedule.
    steps : array-like of int, shape (n_steps,)
        Iteration numbers (0-based); those ``>= T`` get the last value.
    anneal_start : float
        Fraction of ``T`` held at ``start`` (the paper: 0.5). With 1.0 the value
        never anneals.

    Returns
    -------
    ndarray, shape (n_steps,)
        float64 values.
    """
    t = np.minimum(np.asarray(steps, dtype=np.int64), n_iterations - 1)
    t0 = int(np.floor(anneal_start * n_iterations))
    span = max(n_iterations - 1 - t0, 1)
    u = np.clip((t - t0) / span, 0.0, 1.0)
    return np.where(t < t0, float(start), float(start) * (float(end) / float(start)) ** u)


def inverse_time(
    start: float, time_constant: float, n_iterations: int, steps: np.ndarray
) -> np.ndarray:
    """Values ``start / (1 + t / time_constant)`` at the given iteration numbers.

    Parameters
    ----------
    start : float
        Value at iteration 0 (> 0).
    time_constant : float
        ``tau`` (> 0, iterations): the value halves at ``t = tau``.
    n_iterations : int
        Length ``T`` of the schedule; steps ``>= T`` get the value at ``T - 1``.
    steps : array-like of int, shape (n_steps,)
        Iteration numbers (0-based).

    Returns
    -------
    ndarray, shape (n_steps,)
        float64 values.
    """
    t = np.minimum(np.asarray(steps, dtype=np.int64), n_iterations - 1)
    return float(start) / (1.0 + t / float(time_constant))


def schedule_values(
    schedule: str,
    start: float,
    end: float,
    n_iterations: int,
    steps: np.ndarray,
    anneal_start: float,
    time_constant: float,
) -> np.ndarray:
    """The values of the named schedule (:data:`SCHEDULES`) at ``steps``, shape (n_steps,).

    ``end`` and ``anneal_start`` are used by ``"paper"`` (:func:`annealed`),
    ``time_constant`` by ``"inverse_time"`` (:func:`inverse_time`); the caller
    has validated the name and the values.
    """
    if schedule == "inverse_time":
        return inverse_time(start, time_constant, n_iterations, steps)
    return annealed(start, end, n_iterations, steps, anneal_start)


__all__ = ["INVERSE_TIME_CONSTANT", "SCHEDULES", "annealed", "inverse_time", "schedule_values"]
