"""The arm-collision protection of babbling: which postures and straight paths stay clear.

:class:`PathGuard` checks postures and straight joint-space segments against
the body's self-collision pairs (:mod:`nao_kin.selfcollision`) with the
configured margin, the head's objects left out (the path is chosen before the
head's tracking is known). A segment is checked at
:func:`~nao_kin.selfcollision.segment_samples` postures (ends included), so
that a segment found clear stays more than ``margin_m - tolerance_m`` from
contact everywhere, not only at its samples.
"""

from __future__ import annotations

import numpy as np

from nao_kin.body import Body
from nao_kin.selfcollision import (
    collision_pairs,
    lever_arms_m,
    min_distance_transposed,
    segment_samples,
)


class PathGuard:
    """Clear postures and segments of one body at one margin.

    Parameters
    ----------
    body : Body
    margin_m : float
        A posture is blocked when a pair comes within this (m).
    tolerance_m : float
        A checked segment may come this much closer between its samples (m).
    """

    def __init__(self, body: Body, margin_m: float, tolerance_m: float) -> None:
        self.pairs = collision_pairs(body, include_head=False)
        self.lever_m = lever_arms_m(body, include_head=False)
        self.margin_m = float(margin_m)
        self.tolerance_m = float(tolerance_m)

    def postures_free(self, q: np.ndarray) -> np.ndarray:
        """Whether each posture of ``q`` (n, n_arm), rad, is clear, shape (n,)."""
        d, _ = min_distance_transposed(self.pairs, np.ascontiguousarray(q.T), None,
                                       self.margin_m)
        return d > self.margin_m

    def segments_free(self, waypoints: np.ndarray) -> np.ndarray:
        """Whether each straight segment between consecutive waypoints is clear.

        Parameters
        ----------
        waypoints : ndarray, shape (m + 1, n_arm), rad

        Returns
        -------
        ndarray of bool, shape (m,)
        """
        dq = np.diff(waypoints, axis=0)
        n_s = segment_samples(self.lever_m, dq, self.tolerance_m)
        seg = np.repeat(np.arange(len(dq)), n_s)
        starts = np.concatenate(([0], np.cumsum(n_s)[:-1]))
        s = (np.arange(seg.size) - np.repeat(starts, n_s)) / np.repeat(n_s - 1, n_s)
        q = waypoints[seg] + s[:, None] * dq[seg]
        free = self.postures_free(q)
        return np.logical_and.reduceat(free, starts)


__all__ = ["PathGuard"]
