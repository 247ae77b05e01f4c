"""Initial weights of a map, drawn from (or spanned by) the training data.

- ``"random"`` (default): each weight uniform within the data's range in its
  dimension (the paper: "initially set to random values"; the range is a
  reading of it that puts every unit inside the data's bounding box).
- ``"sample"``: each unit starts at a training sample drawn at random
  (without replacement while there are enough samples).
- ``"pca"``: a regular grid in the plane of the data's first two principal
  components, centred on the mean and spanning +-1 standard deviation along
  each component (the longer grid side follows the first component). Uses no
  randomness.
"""

from __future__ import annotations

import numpy as np

from som.grid import Grid

INITS = ("pca", "random", "sample")


def initial_weights(X: np.ndarray, grid: Grid, method: str, rng: np.random.Generator) -> np.ndarray:
    """Initial weights for ``grid`` from data ``X``.

    Parameters
    ----------
    X : ndarray, shape (n_samples, n_features)
        Validated training data.
    grid : Grid
        The map's grid.
    method : {"random", "sample", "pca"}
        See the module docstring.
    rng : numpy.random.Generator
        Source of randomness (unused by ``"pca"``).

    Returns
    -------
    ndarray, shape (n_units, n_features)
    """
    n_units = grid.n_units
    if method == "random":
        columns = np.ascontiguousarray(X.T)  # per-column reductions run faster contiguous
        low, high = columns.min(axis=1), columns.max(axis=1)
        return low + (high - low) * rng.random((n_units, X.shape[1]))
    if method == "sample":
        replace = X.shape[0] < n_units
        return X[rng.choice(X.shape[0], size=n_units, replace=replace)].copy()
    return _pca_weights(X, grid)


def _pca_weights(X: np.ndarray, grid: Grid) -> np.ndarray:
    mean = X.mean(axis=0)
    centred = X - mean
    # Right singular vectors are the principal axes; s / sqrt(n) the spreads along them.
    _, s, vt = np.linalg.svd(centred, full_matrices=False)
    spread = s / np.sqrt(max(X.shape[0], 1))
    axes = [spread[k] * vt[k] if k < len(spread) else np.zeros(X.shape[1]) for k in range(2)]

    def span(n: int) -> np.ndarray:
        return np.linspace(-1.0, 1.0, n) if n > 1 else np.zeros(1)

    row, col = np.divmod(np.arange(grid.n_units), grid.cols)
    a, b = span(grid.rows)[row], span(grid.cols)[col]
    if grid.cols > grid.rows:
        a, b = b, a
    return mean + a[:, None] * axes[0] + b[:, None] * axes[1]
