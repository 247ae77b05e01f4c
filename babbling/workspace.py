"""How much of the workspace a set of hand positions covers."""

from __future__ import annotations

import numpy as np


def bounding_box(p_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounding box of points.

    Parameters
    ----------
    p_m : ndarray, shape (n, 3), m

    Returns
    -------
    low, high : ndarray, shape (3,), m
        NaN when there are no points.
    """
    p = np.asarray(p_m, dtype=np.float64).reshape(-1, 3)
    if p.shape[0] == 0:
        return np.full(3, np.nan), np.full(3, np.nan)
    return p.min(axis=0), p.max(axis=0)


def occupied_voxels(p_m: np.ndarray, voxel_m: float = 0.01) -> int:
    """Number of cubic voxels of side ``voxel_m`` (a grid anchored at the origin) holding points.

    Parameters
    ----------
    p_m : ndarray, shape (n, 3), m
    voxel_m : float
        Voxel side (m), 1 cm by default.
    """
    p = np.asarray(p_m, dtype=np.float64).reshape(-1, 3)
    if p.shape[0] == 0:
        return 0
    return int(np.unique(np.floor(p / voxel_m).astype(np.int64), axis=0).shape[0])
