"""Every random draw of an observation, made before the tracking loop (:class:`ObservationNoise`).

:meth:`babbling.observation.Observer.draw_noise` makes them; importable from
:mod:`babbling.observation`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ObservationNoise:
    """Every random draw of an observation, made before the loop.

    Attributes
    ----------
    head_rad : ndarray, shape (n, n_head)
        Head encoder errors (rad).
    estimate : ndarray, shape (n, 3)
        Standard normal draws for the pose estimate: lateral x, lateral y, depth.
    dropout_u : ndarray, shape (n,)
        Uniform draws in [0, 1): a visible frame is missed when below the
        miss probability.
    outlier_u : ndarray, shape (n,) or None
        Uniform draws in [0, 1): a detection is an outlier when below
        ``outlier_rate``. None (no outliers) when the rate is 0.
    outlier_ball : ndarray, shape (n, 3) or None
        Points uniform in the unit ball: where each outlier lands, in units of
        ``outlier_scale_m`` from the true marker. None when the rate is 0.
    """

    head_rad: np.ndarray
    estimate: np.ndarray
    dropout_u: np.ndarray
    outlier_u: np.ndarray | None = None
    outlier_ball: np.ndarray | None = None

    def __len__(self) -> int:
        return self.dropout_u.shape[0]

    def head(self, n: int) -> ObservationNoise:
        """The draws of the first ``n`` frames."""
        cut = (None if self.outlier_u is None else self.outlier_u[:n],
               None if self.outlier_ball is None else self.outlier_ball[:n])
        return ObservationNoise(self.head_rad[:n], self.estimate[:n], self.dropout_u[:n], *cut)


__all__ = ["ObservationNoise"]
