"""A Gaussian mixture with full covariances fitted by (penalized) EM, compiled, for small data.

The ``gmm_progress`` interest model (:mod:`.gmm_progress`) fits a mixture to
its window of about 40 rows of 5 columns every few attempts; this module does
one such fit without allocating per iteration (numba, :func:`babbling._jit.jit`).

The M-step of each component ``k`` with responsibilities ``r_ik``::

    N_k = sum_i r_ik + eps            (eps = 1e-10: an empty component stays finite)
    w_k = N_k / sum_j N_j
    mu_k = sum_i r_ik x_i / N_k
    Sigma_k = (sum_i r_ik (x_i - mu_k)(x_i - mu_k)^T + lambda I) / N_k

``lambda`` (``regularization``) is the maximizer of the expected
log-likelihood plus the penalty ``-lambda / 2 * sum_k tr(Sigma_k^-1)`` (an
inverse-Wishart-like prior): a floor ``lambda / N_k`` on every variance that
keeps a covariance of a few points invertible, and an objective EM never
decreases (``objective = log-likelihood - lambda / 2 sum_k tr(Sigma_k^-1)``,
what :func:`fit` records per iteration).

Initialization is deterministic, from the data alone: the first mean is the
row nearest the rows' mean, each next one the row farthest from the means so
far (ties to the first row); every row is then assigned to its nearest mean
(hard responsibilities) and the first M-step runs on that.
"""

from __future__ import annotations

import math

import numpy as np

from babbling._jit import jit

_EPS = 1e-10


@jit
def farthest_point_means(X: np.ndarray, n_components: int) -> np.ndarray:
    """The initial means (see the module), shape (n_components, d); rows of ``X`` (n, d)."""
    n, d = X.shape
    centre = np.zeros(d)
    for i in range(n):
        for c in range(d):
            centre[c] += X[i, c] / n
    best, first = np.inf, 0
    for i in range(n):
        s = 0.0
        for c in range(d):
            s += (X[i, c] - centre[c]) ** 2
        if s < best:
            best, first = s, i
    means = np.empty((n_components, d))
    nearest2 = np.full(n, np.inf)
    chosen = first
    for k in range(n_components):
        for c in range(d):
            means[k, c] = X[chosen, c]
        far, chosen = -1.0, 0
        for i in range(n):
            s = 0.0
            for c in range(d):
                s += (X[i, c] - means[k, c]) ** 2
            if s < nearest2[i]:
                nearest2[i] = s
            if nearest2[i] > far:
                far, chosen = nearest2[i], i
    return means


@jit
def _m_step(X, resp, reg, weights, means, covs):
    n, d = X.shape
    K = weights.shape[0]
    total = 0.0
    for k in range(K):
        nk = _EPS
        for i in range(n):
            nk += resp[i, k]
        weights[k] = nk
        total += nk
        for c in range(d):
            s = 0.0
            for i in range(n):
                s += resp[i, k] * X[i, c]
            means[k, c] = s / nk
        for a in range(d):
            for b in range(a + 1):
                s = 0.0
                for i in range(n):
                    s += resp[i, k] * (X[i, a] - means[k, a]) * (X[i, b] - means[k, b])
                if a == b:
                    s += reg
                covs[k, a, b] = s / nk
                covs[k, b, a] = s / nk
    for k in range(K):
        weights[k] /= total


@jit
def _cholesky(A, L):
    """Lower Cholesky factor of the SPD ``A`` (d, d) into ``L``; False if not SPD."""
    d = A.shape[0]
    for a in range(d):
        for b in range(a + 1):
            s = A[a, b]
            for c in range(b):
                s -= L[a, c] * L[b, c]
            if a == b:
                if s <= 0.0:
                    return False
                L[a, a] = math.sqrt(s)
            else:
                L[a, b] = s / L[b, b]
        for b in range(a + 1, d):
            L[a, b] = 0.0
    return True


@jit
def _e_step(X, reg, weights, means, covs, resp, L, z):
    """Responsibilities into ``resp``; returns the penalized objective (NaN if a
    covariance is not positive definite)."""
    n, d = X.shape
    K = weights.shape[0]
    penalty = 0.0
    log2pi = math.log(2.0 * math.pi)
    for k in range(K):
        if not _cholesky(covs[k], L):
            return np.nan
        logdet = 0.0
        for a in range(d):
            logdet += 2.0 * math.log(L[a, a])
        # tr(Sigma^-1) = |L^-1|_F^2: solve L y = e_a for each a
        for a in range(d):
            for b in range(d):
                s = 1.0 if a == b else 0.0
                for c in range(b):
                    s -= L[b, c] * z[c]
                z[b] = s / L[b, b]
            for b in range(d):
                penalty += z[b] * z[b]
        for i in range(n):
            q = 0.0
            for b in range(d):
                s = X[i, b] - means[k, b]
                for c in range(b):
                    s -= L[b, c] * z[c]
                z[b] = s / L[b, b]
                q += z[b] * z[b]
            resp[i, k] = math.log(weights[k]) - 0.5 * (q + logdet + d * log2pi)
    loglik = 0.0
    for i in range(n):
        top = -np.inf
        for k in range(K):
            top = max(top, resp[i, k])
        s = 0.0
        for k in range(K):
            s += math.exp(resp[i, k] - top)
        lse = top + math.log(s)
        loglik += lse
        for k in range(K):
            resp[i, k] = math.exp(resp[i, k] - lse)
    return loglik - 0.5 * reg * penalty


@jit
def fit(X, n_components, reg, max_iter, tol, weights, means, covs, resp, history):
    """Fit the mixture to ``X`` (n, d) in place; returns the iterations run (E-steps).

    Parameters
    ----------
    X : ndarray, shape (n, d)
    n_components : int
    reg : float
        ``lambda`` (> 0).
    max_iter : int
        Most E-steps (>= 1).
    tol : float
        Stop when the objective rises by less than ``tol * n`` in one iteration.
    weights (K,), means (K, d), covs (K, d, d), resp (n, K), history (max_iter,)
        Outputs: the parameters, the responsibilities under them (rows sum to
        1) and the objective after each E-step (the rest untouched).
    """
    n, d = X.shape
    init = farthest_point_means(X, n_components)
    for i in range(n):
        best, arg = np.inf, 0
        for k in range(n_components):
            s = 0.0
            for c in range(d):
                s += (X[i, c] - init[k, c]) ** 2
            if s < best:
                best, arg = s, k
        for k in range(n_components):
            resp[i, k] = 1.0 if k == arg else 0.0
    L = np.zeros((d, d))
    z = np.zeros(d)
    prev = -np.inf
    it = 0
    while it < max_iter:
        _m_step(X, resp, reg, weights, means, covs)
        obj = _e_step(X, reg, weights, means, covs, resp, L, z)
        history[it] = obj
        it += 1
        if not obj - prev >= tol * n:  # converged (or NaN: stop)
            break
        prev = obj
    return it


def fit_mixture(X: np.ndarray, n_components: int, regularization: float, max_iter: int = 100,
                tol: float = 1e-3):
    """:func:`fit` with fresh arrays: ``(weights (K,), means (K, d), covs (K, d, d),
    resp (n, K), objective history (n_iter,))``."""
    X = np.ascontiguousarray(X, dtype=np.float64)
    n, d = X.shape
    weights, means = np.empty(n_components), np.empty((n_components, d))
    covs, resp = np.empty((n_components, d, d)), np.empty((n, n_components))
    history = np.empty(max_iter)
    it = fit(X, n_components, regularization, max_iter, tol, weights, means, covs, resp, history)
    return weights, means, covs, resp, history[:it].copy()


__all__ = ["farthest_point_means", "fit", "fit_mixture"]
