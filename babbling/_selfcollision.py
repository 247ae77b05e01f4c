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
from nao_kin.selfcollision import _guard, collision_pairs, lever_arms_m, segment_samples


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
        self._tables = self.pairs.guard_tables()

    def postures_free(self, q: np.ndarray) -> np.ndarray:
        """Whether each posture of ``q`` (n, n_arm), rad, is clear, shape (n,)."""
        out = np.empty(len(q), dtype=np.bool_)
        _guard.postures_free(np.ascontiguousarray(q, dtype=np.float64), *self._tables,
                             self.margin_m, out)
        return out

    def segments_free(self, waypoints: np.ndarray) -> np.ndarray:
        """Whether each straight segment between consecutive waypoints is clear.

        Each is checked at :func:`~nao_kin.selfcollision.segment_samples` postures,
        evenly spaced, ends included (the first blocked one stops it).

        Parameters
        ----------
        waypoints : ndarray, shape (m + 1, n_arm), rad

        Returns
        -------
        ndarray of bool, shape (m,)
        """
        waypoints = np.ascontiguousarray(waypoints, dtype=np.float64)
        n_s = segment_samples(self.lever_m, np.diff(waypoints, axis=0), self.tolerance_m)
        out = np.empty(len(n_s), dtype=np.bool_)
        _guard.segments_free(waypoints, n_s, *self._tables, self.margin_m, out)
        return out


__all__ = ["PathGuard"]
