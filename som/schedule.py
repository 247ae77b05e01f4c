"""Learning-rate and neighbourhood-spread schedules.

The paper holds the learning rate and the Gaussian spread constant for the
first half of the iterations and then "anneals them exponentially"; it gives
neither the end values nor the exact curve. Here the value falls
geometrically from ``start`` at the first annealed iteration to ``end`` at the
last one::

    v(t) = start                                       t <  t0
    v(t) = start * (end / start) ** ((t - t0) / (T - 1 - t0))   t0 <= t < T
    v(t) = end                                          t >= T (partial_fit beyond the schedule)

with ``T`` the number of iterations and ``t0 = floor(anneal_start * T)``.
"""

from __future__ import annotations

import numpy as np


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
