"""Compiled inner loops (numba, cached on disk, options in :mod:`som._jit`).

Everything here trusts its arguments: the callers in ``som.map`` and
``som.hebbian`` validate them. Weights are passed *feature-major*, shape
``(n_features, n_units)``, so that the loops over units run over contiguous
memory and vectorize.

Neighbourhood modes (``mode``):

- ``GRID`` (0): ``h_j = exp(-|r_w - r_j|^2 * c)`` with ``r`` the grid positions
  and ``c = 1 / (2 pi sigma^2)`` (paper) or ``1 / (2 sigma^2)`` (standard),
  chosen by the caller. The Gaussian is separable, so it costs one exponential
  per row and per column position, and none while ``c`` does not change.
- ``PRINTED`` (1): the printed formula in weight space,
  ``h_j = exp((|w_w|^2 - |w_j|^2) * c)``.

Activation codes (``act``): 0 ``1 / (1 + tanh(d))`` (paper), 1
``exp(-d^2 / (2 width^2))``, 2 constant 1, 3 ``1 / (1 + 2 tanh(d))`` (the
authors' library; :mod:`som.rules`). Distances are never negative here, so
``tanh(d) = tanh|d|``.
"""

from __future__ import annotations

from math import exp, sqrt, tanh

import numpy as np

from som._jit import kernel, read_only

# Neighbourhood factors below TINY are set to zero. Such a unit would move by
# less than 1e-100 of its distance to the sample, far below rounding, and the
# subnormal numbers the products would reach slow the loop down about threefold.
TINY = 1e-100

GRID = 0
PRINTED = 1

ACT_TANH = 0
ACT_GAUSSIAN = 1
ACT_CONSTANT = 2
ACT_AUTHORS_TANH = 3


@kernel
def activation(d, act, width):
    """Activation of a unit at Euclidean distance ``d`` from the input."""
    if act == ACT_TANH:
        return 1.0 / (1.0 + tanh(d))
    if act == ACT_GAUSSIAN:
        return exp(-(d * d) / (2.0 * width * width))
    if act == ACT_AUTHORS_TANH:
        return 1.0 / (1.0 + 2.0 * tanh(d))
    return 1.0


@kernel
def activations(d, act, width):
    """:func:`activation` of every element of ``d`` (any shape, float64)."""
    out = np.empty_like(d)
    flat_in = d.ravel()
    flat_out = out.ravel()
    for i in range(flat_in.shape[0]):
        flat_out[i] = activation(flat_in[i], act, width)
    return out


@kernel
def _sq_distances(W, x, dist):
    """Squared distances from ``x`` (n_features,) to every unit, written into ``dist``."""
    d, n = W.shape
    x0 = x[0]
    for j in range(n):
        t = x0 - W[0, j]
        dist[j] = t * t
    for k in range(1, d):
        xk = x[k]
        for j in range(n):
            t = xk - W[k, j]
            dist[j] += t * t


@kernel
def _argmin(dist):
    """Index of the smallest entry (the first one on ties).

    Four interleaved running minima break the loop-carried dependency of a
    plain scan (about twice as fast on 225 units).
    """
    n = dist.shape[0]
    b0 = b1 = b2 = b3 = np.inf
    i0 = i1 = i2 = i3 = 0
    nb = n - n % 4
    for j in range(0, nb, 4):
        if dist[j] < b0:
            b0, i0 = dist[j], j
        if dist[j + 1] < b1:
            b1, i1 = dist[j + 1], j + 1
        if dist[j + 2] < b2:
            b2, i2 = dist[j + 2], j + 2
        if dist[j + 3] < b3:
            b3, i3 = dist[j + 3], j + 3
    best, bd = i0, b0
    for bv, bi in ((b1, i1), (b2, i2), (b3, i3)):
        if bv < bd or (bv == bd and bi < best):
            best, bd = bi, bv
    for j in range(nb, n):
        if dist[j] < bd:
            best, bd = j, dist[j]
    return best


@kernel
def _winner_sq_distance(W, x, w):
    s = 0.0
    for k in range(W.shape[0]):
        t = x[k] - W[k, w]
        s += t * t
    return s


@kernel
def _fill_tables(ty, tx, c, y_step):
    """Per-axis Gaussian factors for every possible row and half-column offset.

    ``ty[k] = exp(-(k y_step)^2 c)`` and ``tx[m] = exp(-(m / 2)^2 c)``, built as
    ``q ** (k^2)`` by the recurrence ``q ** ((k+1)^2) = q ** (k^2) * q ** (2k+1)``:
    two exponentials per refresh instead of one per offset (relative error
    below 1e-12 on any practical grid).
    """
    _powers_of_squares(ty, exp(-y_step * y_step * c))
    _powers_of_squares(tx, exp(-0.25 * c))


@kernel
def _powers_of_squares(out, q):
    """``out[k] = q ** (k * k)``, with values below ``TINY`` set to 0."""
    value = 1.0
    step = q
    q2 = q * q
    for k in range(out.shape[0]):
        out[k] = value
        if value < TINY:
            out[k:] = 0.0
            return
        value *= step
        step *= q2


@kernel
def _grid_neighbourhood(g, w, cols, hexagonal, ty, tx, fy, fx):
    """``g_j = h(w, j)`` on the grid, from the per-axis tables."""
    rows = fy.shape[0]
    r0 = w // cols
    c0 = w % cols
    p0 = (r0 % 2) if hexagonal else 0
    for a in range(rows):
        fy[a] = ty[abs(a - r0)]
    for p in range(2 if hexagonal else 1):
        for b in range(cols):
            fx[p * cols + b] = tx[abs(2 * (b - c0) + (p - p0))]
    for a in range(rows):
        base = ((a % 2) if hexagonal else 0) * cols
        for b in range(cols):
            g[a * cols + b] = fy[a] * fx[base + b]


@kernel
def _printed_neighbourhood(g, W, w, c):
    """The printed weight-space formula ``exp((|w_w|^2 - |w_j|^2) * c)``."""
    d, n = W.shape
    for j in range(n):
        s = 0.0
        for k in range(d):
            s += W[k, j] * W[k, j] - W[k, w] * W[k, w]
        g[j] = exp(-s * c)


@kernel
def _update(W, x, g, rate):
    """``w_j += rate * g_j * (x - w_j)`` for every unit."""
    d, n = W.shape
    for k in range(d):
        xk = x[k]
        for j in range(n):
            W[k, j] += rate * g[j] * (xk - W[k, j])


@kernel
def _step(W, x, eta, c, refresh, cols, hexagonal, y_step, mode, sign, dist, g, ty, tx, fy, fx):
    """One online iteration on one map; returns the winner. ``g`` holds ``h`` afterwards."""
    _sq_distances(W, x, dist)
    w = _argmin(dist)
    if mode == GRID:
        if refresh:
            _fill_tables(ty, tx, c, y_step)
        _grid_neighbourhood(g, w, cols, hexagonal, ty, tx, fy, fx)
    else:
        _printed_neighbourhood(g, W, w, c)
    _update(W, x, g, sign * eta)
    return w


def workspace(n_units, rows, cols):
    """Scratch arrays for :func:`_step`: dist, g, ty, tx, fy, fx."""
    return (
        np.empty(n_units),
        np.empty(n_units),
        np.empty(rows),
        np.empty(2 * cols),
        np.empty(rows),
        np.empty(2 * cols),
    )


@kernel
def train_online(W, X, idx, eta, c, cols, hexagonal, y_step, mode, sign, work):
    """Online training of one map on ``X[idx[t]]``, ``t = 0 .. len(idx) - 1``.

    ``W`` (n_features, n_units) is updated in place; ``eta`` and ``c`` hold the
    per-iteration learning rate and neighbourhood factor ``1 / (k sigma^2)``.
    """
    dist, g, ty, tx, fy, fx = work
    for t in range(idx.shape[0]):
        refresh = t == 0 or c[t] != c[t - 1]
        _step(W, X[idx[t]], eta[t], c[t], refresh, cols, hexagonal, y_step, mode, sign,
              dist, g, ty, tx, fy, fx)


def train_pair(Wx, Wy, X, Y, *args):
    """:func:`_train_pair` with ``X``, ``Y`` passed read-only (:func:`som._jit.read_only`).

    Data arrive writable or read-only depending on where they come from; one
    type for both means one compilation instead of two.
    """
    _train_pair(Wx, Wy, read_only(X), read_only(Y), *args)


@kernel
def _train_pair(Wx, Wy, X, Y, idx, sched_x, sched_y, geom_x, geom_y, work_x, work_y,
                links, link_rate, act, widths, neighbourhood_links, oja):
    """Online training of two maps on the same sample each iteration, with Hebbian links.

    ``sched_*`` are ``(eta, c)`` arrays; ``geom_*`` are
    ``(cols, hexagonal, y_step, mode, sign)``; ``widths`` the activation widths
    of the two maps. After both local updates the link between the two winners
    grows by ``link_rate * A(d_x) * A(d_y)``, with ``d`` the distance between the
    sample and the (updated) winner; with ``neighbourhood_links`` every pair
    ``(i, j)`` grows by ``link_rate * h_x(i) A_i(x) * h_y(j) A_j(y)`` instead.
    With ``oja`` each of those links ``L`` with factors ``a`` (input) and ``b``
    (output) changes by ``link_rate * b * (a - b * L)`` (Oja's rule) instead of
    ``link_rate * a * b``.
    """
    eta_x, c_x = sched_x
    eta_y, c_y = sched_y
    cols_x, hex_x, ystep_x, mode_x, sign_x = geom_x
    cols_y, hex_y, ystep_y, mode_y, sign_y = geom_y
    dist_x, g_x, ty_x, tx_x, fy_x, fx_x = work_x
    dist_y, g_y, ty_y, tx_y, fy_y, fx_y = work_y
    for t in range(idx.shape[0]):
        x = X[idx[t]]
        y = Y[idx[t]]
        rx = t == 0 or c_x[t] != c_x[t - 1]
        ry = t == 0 or c_y[t] != c_y[t - 1]
        wx = _step(Wx, x, eta_x[t], c_x[t], rx, cols_x, hex_x, ystep_x, mode_x, sign_x,
                   dist_x, g_x, ty_x, tx_x, fy_x, fx_x)
        wy = _step(Wy, y, eta_y[t], c_y[t], ry, cols_y, hex_y, ystep_y, mode_y, sign_y,
                   dist_y, g_y, ty_y, tx_y, fy_y, fx_y)
        if not neighbourhood_links:
            ax = activation(sqrt(_winner_sq_distance(Wx, x, wx)), act, widths[0])
            ay = activation(sqrt(_winner_sq_distance(Wy, y, wy)), act, widths[1])
            if oja:
                links[wx, wy] += link_rate * ay * (ax - ay * links[wx, wy])
            else:
                links[wx, wy] += link_rate * ax * ay
            continue
        _sq_distances(Wx, x, dist_x)
        _sq_distances(Wy, y, dist_y)
        for j in range(dist_y.shape[0]):
            dist_y[j] = g_y[j] * activation(sqrt(dist_y[j]), act, widths[1])
        for i in range(dist_x.shape[0]):
            if oja:
                a = g_x[i] * activation(sqrt(dist_x[i]), act, widths[0])
                for j in range(dist_y.shape[0]):
                    b = dist_y[j]
                    links[i, j] += link_rate * b * (a - b * links[i, j])
                continue
            a = link_rate * g_x[i] * activation(sqrt(dist_x[i]), act, widths[0])
            for j in range(dist_y.shape[0]):
                links[i, j] += a * dist_y[j]


def best_units(W, X):
    """Winner and squared distance for every row of ``X``: two arrays of shape (n_samples,).

    ``X`` is passed read-only (one compilation for writable and read-only data).
    """
    return _best_units(W, read_only(X))


@kernel
def _best_units(W, X):
    """:func:`best_units`, compiled."""
    n = X.shape[0]
    win = np.empty(n, dtype=np.int64)
    d2 = np.empty(n)
    dist = np.empty(W.shape[1])
    for i in range(n):
        _sq_distances(W, X[i], dist)
        win[i] = _argmin(dist)
        d2[i] = dist[win[i]]
    return win, d2


@kernel
def two_best_units(W, X):
    """First and second best-matching units of every row of ``X`` (needs >= 2 units)."""
    n = X.shape[0]
    first = np.empty(n, dtype=np.int64)
    second = np.empty(n, dtype=np.int64)
    dist = np.empty(W.shape[1])
    for i in range(n):
        _sq_distances(W, X[i], dist)
        b = _argmin(dist)
        first[i] = b
        dist[b] = np.inf
        second[i] = _argmin(dist)
    return first, second


@kernel
def all_sq_distances(W, X):
    """Squared distances of every row of ``X`` to every unit, shape (n_samples, n_units)."""
    out = np.empty((X.shape[0], W.shape[1]))
    for i in range(X.shape[0]):
        _sq_distances(W, X[i], out[i])
    return out


@kernel
def winner_sums(W, X):
    """Per-unit sum of the samples each unit wins, (n_units, n_features), and their count."""
    d, n = W.shape
    sums = np.zeros((n, d))
    counts = np.zeros(n)
    dist = np.empty(n)
    for i in range(X.shape[0]):
        _sq_distances(W, X[i], dist)
        w = _argmin(dist)
        counts[w] += 1.0
        for k in range(d):
            sums[w, k] += X[i, k]
    return sums, counts
