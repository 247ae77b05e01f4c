"""The arm-collision protection of babbling: which postures and straight paths stay clear.

:class:`PathGuard` checks postures and straight joint-space segments against
the body's self-collision pairs (:mod:`nao_kin.selfcollision`) with the
configured margin, the head's objects left out (the path is chosen before the
head's tracking is known). A segment is checked by conservative advancement
(:func:`nao_kin.selfcollision._guard.segments_free`): from each clear sample
the next is as far along as the clearance found there allows, by each shape's
lever bound (:func:`~nao_kin.selfcollision._guard.shape_levers_m`), so that a segment
found clear stays more than ``margin_m - tolerance_m`` from contact
everywhere, not only at its samples, and a path far from the body needs few
samples. A segment is refused only at a sample within ``margin_m``.
"""

from __future__ import annotations

import numpy as np

from nao_kin.body import Body
from nao_kin.selfcollision import _guard, collision_pairs


class PathGuard:
    """Clear postures and segments of one body at one margin.

    Parameters
    ----------
    body : Body
    margin_m : float
        A posture is blocked when a pair comes within this (m).
    tolerance_m : float
        A checked segment may come this much closer between its samples (m), > 0.

    Attributes
    ----------
    shape_lever_m : ndarray, shape (n_shapes, n_arm), m
        Each shape's lever arms (:func:`~nao_kin.selfcollision._guard.shape_levers_m`).
    n_segments, n_samples : int
        Segments checked and postures sampled on them so far (the cost).
    """

    def __init__(self, body: Body, margin_m: float, tolerance_m: float) -> None:
        self.pairs = collision_pairs(body, include_head=False)
        self.margin_m = float(margin_m)
        self.tolerance_m = float(tolerance_m)
        self._tables = self.pairs.guard_tables()
        self.shape_lever_m = _guard.shape_levers_m(self._tables)
        self.n_segments = 0
        self.n_samples = 0

    def postures_free(self, q: np.ndarray) -> np.ndarray:
        """Whether each posture of ``q`` (n, n_arm), rad, is clear, shape (n,)."""
        out = np.empty(len(q), dtype=np.bool_)
        _guard.postures_free(np.ascontiguousarray(q, dtype=np.float64), *self._tables,
                             self.margin_m, out)
        return out

    def check_segments(self, waypoints: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                               np.ndarray]:
        """Each straight segment between consecutive waypoints checked, with its samples.

        Parameters
        ----------
        waypoints : ndarray, shape (m + 1, n_arm), rad

        Returns
        -------
        free : ndarray of bool, shape (m,)
            Whether the segment stays clear (module docstring).
        n_samples : ndarray of int64, shape (m,)
            Postures checked on it (ends included; a refused one stops at its block).
        blocked_at : ndarray, shape (m,)
            Where along it (0 to 1) the blocking sample lies; 1.0 where clear.
        """
        waypoints = np.ascontiguousarray(waypoints, dtype=np.float64)
        sweep_m = np.ascontiguousarray(np.abs(np.diff(waypoints, axis=0)) @ self.shape_lever_m.T)
        m = len(sweep_m)
        free = np.empty(m, dtype=np.bool_)
        n_samples = np.empty(m, dtype=np.int64)
        blocked_at = np.empty(m)
        _guard.segments_free(waypoints, sweep_m, self.tolerance_m, *self._tables,
                             self.margin_m, free, n_samples, blocked_at)
        self.n_segments += m
        self.n_samples += int(n_samples.sum())
        return free, n_samples, blocked_at

    def segments_free(self, waypoints: np.ndarray) -> np.ndarray:
        """Whether each straight segment between consecutive waypoints is clear, shape (m,).

        ``waypoints`` (m + 1, n_arm), rad; see :meth:`check_segments`.
        """
        return self.check_segments(waypoints)[0]


__all__ = ["PathGuard"]
