"""Yaw-dependent head pitch limits: the Nao's head anti-collision table.

The Nao's head shell touches its shoulders when the head turns far and
tilts, so the controller narrows HeadPitch's range as ``|HeadYaw|`` grows.
Aldebaran publishes the range at 13 yaw angles ("Anti collision limitation",
NAO H25 joints page, V5 & V4: http://doc.aldebaran.com/2-5/family/nao_h25/joints_h25.html;
the same rows in the V3.2 and V4 pages). Between the rows we interpolate
linearly in yaw (the page does not say how the controller interpolates);
outside them the end rows hold. The table narrows the box limits, never
widens them: the range used is the intersection with the URDF's limits.

:class:`PitchLimits` holds a table; :data:`NAO_V5` is the Nao's;
:func:`pitch_bounds` is the scalar form for compiled loops.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np

from nao_kin._jit import EXACT_OPTIONS
from nao_kin.errors import InputError


@dataclass(frozen=True, eq=False)
class PitchLimits:
    """A head's pitch range as a function of its yaw.

    Attributes
    ----------
    yaw_rad : ndarray, shape (k,)
        Yaw angles of the rows, increasing (rad).
    pitch_min_rad, pitch_max_rad : ndarray, shape (k,)
        The pitch range at each row (rad), ``min < max``.
    source : str
        Where the table comes from.
    """

    yaw_rad: np.ndarray
    pitch_min_rad: np.ndarray
    pitch_max_rad: np.ndarray
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        arrays = [np.ascontiguousarray(getattr(self, n), dtype=np.float64)
                  for n in ("yaw_rad", "pitch_min_rad", "pitch_max_rad")]
        yaw, lo, hi = arrays
        if not (yaw.ndim == 1 and yaw.shape == lo.shape == hi.shape and yaw.size >= 2):
            raise InputError("a pitch limit table needs three 1-D arrays of one length >= 2")
        if not (np.all(np.isfinite(yaw)) and np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise InputError("a pitch limit table must be finite")
        if np.any(np.diff(yaw) <= 0) or np.any(lo >= hi):
            raise InputError("a pitch limit table needs increasing yaws and min < max in "
                             "each row")
        for name, a in zip(("yaw_rad", "pitch_min_rad", "pitch_max_rad"), arrays, strict=True):
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def bounds(self, yaw_rad: object) -> tuple[np.ndarray, np.ndarray]:
        """The pitch range at each yaw.

        Parameters
        ----------
        yaw_rad : array-like, shape (...), rad

        Returns
        -------
        pitch_min_rad, pitch_max_rad : ndarray, shape (...)
            Linear between the rows; the end rows beyond them.
        """
        yaw = np.asarray(yaw_rad, dtype=np.float64)
        return (np.interp(yaw, self.yaw_rad, self.pitch_min_rad),
                np.interp(yaw, self.yaw_rad, self.pitch_max_rad))

    def clip(self, q_head: np.ndarray) -> np.ndarray:
        """``q_head`` ``(..., 2)`` [yaw, pitch] with the pitch clipped to its yaw's range."""
        q = np.array(q_head, dtype=np.float64)
        lo, hi = self.bounds(q[..., 0])
        q[..., 1] = np.minimum(np.maximum(q[..., 1], lo), hi)
        return q

    def contains(self, q_head: np.ndarray, tol: float = 1e-12) -> np.ndarray:
        """Whether each ``(..., 2)`` head posture lies within the table, shape (...)."""
        q = np.asarray(q_head, dtype=np.float64)
        lo, hi = self.bounds(q[..., 0])
        return (q[..., 1] >= lo - tol) & (q[..., 1] <= hi + tol)

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The rows as compiled loops take them (yaw, min, max)."""
        return self.yaw_rad, self.pitch_min_rad, self.pitch_max_rad


#: The Nao V5/V4 table: the radian columns of the Aldebaran joints page (module docstring).
NAO_V5 = PitchLimits(
    yaw_rad=np.array([-2.086017, -1.526988, -1.089958, -0.903033, -0.756077, -0.486074, 0.0,
                      0.486074, 0.756077, 0.903033, 1.089958, 1.526988, 2.086017]),
    pitch_min_rad=np.array([-0.449073, -0.330041, -0.430049, -0.479965, -0.548033, -0.671951,
                            -0.671951, -0.671951, -0.548033, -0.479965, -0.430049, -0.330041,
                            -0.449073]),
    pitch_max_rad=np.array([0.330041, 0.200015, 0.300022, 0.330041, 0.370010, 0.422021,
                            0.515047, 0.422021, 0.370010, 0.330041, 0.300022, 0.200015,
                            0.330041]),
    source="Aldebaran, NAO H25 joints, anti collision limitation (V5 & V4), "
           "http://doc.aldebaran.com/2-5/family/nao_h25/joints_h25.html",
)


def _pitch_bounds(yaw, knots_yaw, knots_lo, knots_hi):  # pragma: no cover - jitted
    """Scalar :meth:`PitchLimits.bounds` (the same linear interpolation as ``np.interp``)."""
    k = knots_yaw.shape[0]
    if yaw <= knots_yaw[0]:
        return knots_lo[0], knots_hi[0]
    if yaw >= knots_yaw[k - 1]:
        return knots_lo[k - 1], knots_hi[k - 1]
    j = 1
    while knots_yaw[j] < yaw:
        j += 1
    dx = knots_yaw[j] - knots_yaw[j - 1]
    s = yaw - knots_yaw[j - 1]
    return (knots_lo[j - 1] + (knots_lo[j] - knots_lo[j - 1]) / dx * s,
            knots_hi[j - 1] + (knots_hi[j] - knots_hi[j - 1]) / dx * s)


pitch_bounds = numba.njit(inline="always", **EXACT_OPTIONS)(_pitch_bounds)

__all__ = ["NAO_V5", "PitchLimits", "pitch_bounds"]
