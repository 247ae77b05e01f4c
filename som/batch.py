"""The batch SOM: each unit moves to the neighbourhood-weighted mean of the samples won near it."""

from __future__ import annotations

import numpy as np

from som import _kernels as K


def batch_epochs(
    W: np.ndarray, X: np.ndarray, sq_grid_distances: np.ndarray, sigmas: np.ndarray,
    sigma_factor: float,
) -> np.ndarray:
    """Run one batch epoch per spread in ``sigmas``; returns the new weights.

    Parameters
    ----------
    W : ndarray, shape (n_units, n_features)
        Weights before the first epoch (not changed).
    X : ndarray, shape (n_samples, n_features)
        Training data (validated by the caller).
    sq_grid_distances : ndarray, shape (n_units, n_units)
        Squared grid distances between units (:meth:`som.grid.Grid.sq_distances`).
    sigmas : ndarray, shape (n_epochs,)
        Neighbourhood spread of each epoch, in grid spacings.
    sigma_factor : float
        ``k`` of ``h = exp(-d^2 / (k sigma^2))``: ``2 pi`` (paper) or 2 (Gaussian).

    Returns
    -------
    ndarray, shape (n_units, n_features)
        A unit that no sample reaches keeps its weights.
    """
    W = W.copy()
    for s in sigmas:
        sums, counts = K.winner_sums(np.ascontiguousarray(W.T), X)
        h = np.exp(-sq_grid_distances / (sigma_factor * s**2))
        num, den = h @ sums, h @ counts
        hit = den > 0.0
        W[hit] = num[hit] / den[hit, None]
    return W


__all__ = ["batch_epochs"]
