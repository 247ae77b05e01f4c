"""Batched rigid transforms on homogeneous 4x4 poses."""

from __future__ import annotations

import numpy as np


def transform_points(T_a_b: np.ndarray, p_b: np.ndarray) -> np.ndarray:
    """Map points from frame ``b`` to frame ``a``.

    Parameters
    ----------
    T_a_b : ndarray, shape (..., 4, 4)
        Pose of frame ``b`` in frame ``a``.
    p_b : ndarray, shape (..., 3)
        Points in frame ``b``; broadcast against ``T_a_b``'s leading axes.

    Returns
    -------
    ndarray, shape (..., 3)
        ``R p + t``.
    """
    R = T_a_b[..., :3, :3]
    t = T_a_b[..., :3, 3]
    return np.einsum("...ij,...j->...i", R, p_b) + t


def invert_pose(T_a_b: np.ndarray) -> np.ndarray:
    """Inverse of rigid poses: ``T_b_a`` from ``T_a_b``, shape (..., 4, 4)."""
    R = T_a_b[..., :3, :3]
    t = T_a_b[..., :3, 3]
    out = np.zeros(T_a_b.shape)
    Rt = np.swapaxes(R, -1, -2)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, t)
    out[..., 3, 3] = 1.0
    return out
