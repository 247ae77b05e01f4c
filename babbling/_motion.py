"""Vectorized joint-space motion: rest-to-rest trapezoidal segments, smooth random walks.

Everything is closed form over all frames at once, no per-frame Python loop.

A *segment* moves joints from waypoint ``W_j`` to ``W_{j+1}`` along the straight
line ``W_j + s(tau) (W_{j+1} - W_j)`` where ``s`` rises from 0 to 1 with the
time-optimal rest-to-rest profile under a speed limit ``V`` and an acceleration
limit ``A`` on ``s`` (a trapezoid, or a triangle when the segment is too short
to reach ``V``). Limits on ``s`` come from the joint limits:
``V = min_k v_k / |d_k|`` and ``A = min_k a_k / |d_k|``, so that every joint
respects its own limits; with one joint per track, each joint moves on its own.
"""

from __future__ import annotations

import numpy as np

#: Joint displacements smaller than this (rad) count as this, to keep V and A finite.
_MIN_STEP_RAD = 1e-9


def segment_profiles(
    waypoints: np.ndarray, max_speed: np.ndarray, max_accel: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Speed and acceleration limits on ``s`` and the duration of each segment.

    Parameters
    ----------
    waypoints : ndarray, shape (m + 1, k), rad
    max_speed : ndarray, shape (k,), rad/s
    max_accel : ndarray, shape (k,), rad/s^2, or None for no acceleration limit

    Returns
    -------
    V, A, T : ndarray, shape (m,)
        Limits on ``s`` (1/s, 1/s^2; ``A`` is inf without an acceleration
        limit) and the motion time of each segment (s).
    """
    d = np.maximum(np.abs(np.diff(waypoints, axis=0)), _MIN_STEP_RAD)
    V = np.min(max_speed / d, axis=1)
    if max_accel is None:
        A = np.full_like(V, np.inf)
        T = 1.0 / V
    else:
        A = np.min(max_accel / d, axis=1)
        cruise = V * V <= A  # the speed limit is reached before the midpoint
        T = np.where(cruise, 1.0 / V + V / A, 2.0 / np.sqrt(A))
    return V, A, T


def sample_segments(
    waypoints: np.ndarray,
    V: np.ndarray,
    A: np.ndarray,
    T: np.ndarray,
    dwell_s: float,
    t_s: np.ndarray,
) -> np.ndarray:
    """Joint angles at times ``t_s`` on the chain of segments.

    Each segment lasts ``T + dwell_s``: the motion, then a rest at its target.

    Parameters
    ----------
    waypoints : ndarray, shape (m + 1, k), rad
    V, A, T : ndarray, shape (m,)
        From :func:`segment_profiles`.
    dwell_s : float
    t_s : ndarray, shape (n,), s, within the total duration

    Returns
    -------
    ndarray, shape (n, k), rad
    """
    starts = np.concatenate(([0.0], np.cumsum(T + dwell_s)))
    j = np.searchsorted(starts, t_s, side="right") - 1
    np.clip(j, 0, len(T) - 1, out=j)
    T_j = np.take(T, j)
    tau = np.minimum(t_s - np.take(starts, j), T_j)
    s = ramp(tau, np.take(V, j), np.take(A, j), T_j)
    q = np.take(np.diff(waypoints, axis=0), j, axis=0)  # np.take: much faster than q[j]
    q *= s[:, None]
    q += np.take(waypoints, j, axis=0)
    return q


def ramp(tau: np.ndarray, V: np.ndarray, A: np.ndarray, T: np.ndarray) -> np.ndarray:
    """The rest-to-rest profile ``s(tau)`` in [0, 1] for ``0 <= tau <= T``."""
    with np.errstate(invalid="ignore", divide="ignore"):
        if np.isinf(A).all():
            return np.clip(tau / T, 0.0, 1.0)
        t_acc = np.minimum(V / A, np.sqrt(1.0 / A))  # acceleration phase
        v_peak = A * t_acc
        rise = 0.5 * A * tau * tau
        cruise = 0.5 * A * t_acc * t_acc + v_peak * (tau - t_acc)
        rest = T - tau
        fall = 1.0 - 0.5 * A * rest * rest
        s = np.where(tau < t_acc, rise, np.where(tau < T - t_acc, cruise, fall))
    return np.clip(s, 0.0, 1.0)



def ar1_filter(drive: np.ndarray, a: float) -> np.ndarray:
    """The AR(1) recursion ``y[t] = a * y[t-1] + drive[t]`` along axis 0 (``y[-1] = 0``).

    Parameters
    ----------
    drive : ndarray, shape (n, k)
    a : float
        The pole, in [0, 1).

    Returns
    -------
    ndarray, shape (n, k)
        scipy's ``lfilter([1], [1, -a])``, imported here: importing
        ``scipy.signal`` takes over a second and most commands never babble.
    """
    from scipy.signal import lfilter

    return lfilter([1.0], [1.0, -a], drive, axis=0)

def smooth_walk(
    start: np.ndarray,
    n: int,
    dt_s: float,
    speed_sd: np.ndarray,
    correlation_time_s: float,
    max_speed: np.ndarray,
    noise: np.ndarray,
) -> np.ndarray:
    """Integrated Ornstein-Uhlenbeck velocities: a random walk with smooth turns.

    Parameters
    ----------
    start : ndarray, shape (k,), rad
    n : int
        Number of frames.
    dt_s : float
    speed_sd : ndarray, shape (k,), rad/s
        Stationary standard deviation of each joint's velocity.
    correlation_time_s : float
        Time constant of the velocity process.
    max_speed : ndarray, shape (k,), rad/s
        Velocities are clipped to this.
    noise : ndarray, shape (n, k)
        Standard normal draws.

    Returns
    -------
    ndarray, shape (n, k), rad, unbounded (fold it with :func:`fold`)
    """
    a = np.exp(-dt_s / correlation_time_s)
    drive = noise * (speed_sd * np.sqrt(1.0 - a * a))
    drive[0] = noise[0] * speed_sd  # start in the stationary distribution
    v = np.clip(ar1_filter(drive, a), -max_speed, max_speed)
    q = np.empty_like(v)
    q[0] = start
    np.cumsum(v[:-1] * dt_s, axis=0, out=q[1:])
    q[1:] += start
    return q


def fold(q: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Reflect unbounded paths into ``[low, high]`` (mirror at each bound), shape kept."""
    width = high - low
    y = np.mod(q - low, 2.0 * width)
    return low + np.where(y > width, 2.0 * width - y, y)
