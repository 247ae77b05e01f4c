"""The ``weighted_nearest`` sensorimotor model: a kernel-weighted mean of postures near a guess.

Explauto's weighted-nearest-neighbour inverse (``WNN``): for a goal ``g``,

1. guess the posture ``q_0`` of the stored outcome nearest ``g``
   (:meth:`SampleStore.nearest`);
2. take the ``k`` stored pairs whose **postures** are nearest ``q_0``
   (:meth:`SampleStore.k_nearest_postures`; ``q_0`` itself among them), so
   that all lie on the guess's branch of the inverse;
3. weight each by a Gaussian kernel of its outcome's distance to the goal,
   ``w_i = exp(-|x_i - g|^2 / (2 sigma^2))``, and return the weighted mean
   posture, clipped to the arm's limits.

Explauto divides the distance by the outcome dimension and takes
``sigma = 1`` in its toy units; here the distance is in metres and
``sigma_m`` a parameter in metres (a division by 3 is a rescaling of sigma).
The weights are computed relative to the nearest outcome's,
``exp(-(d_i^2 - min_j d_j^2) / (2 sigma^2))``: the normalized weights are
the same, and they never all vanish (Explauto falls back to uniform weights
when they underflow, which a goal a few sigma from every outcome would cause).
With ``k = 1`` the model answers as ``nearest``.
"""

from __future__ import annotations

import numpy as np

from babbling.explore.protocols import register_sensorimotor
from babbling.explore.sensorimotor.params import check_count, check_known, check_nonnegative
from babbling.explore.sensorimotor.samples import StoredPairsModel, check_vector
from nao_kin.body import Body

#: Posture neighbours averaged: Explauto's WNN default (``k=10``).
DEFAULT_K = 10
#: Kernel width, m: this module's choice (see :class:`WeightedNearest`).
DEFAULT_SIGMA_M = 0.005


class WeightedNearest(StoredPairsModel):
    """Weighted mean of the postures near the nearest outcome's (see the module).

    Parameters
    ----------
    body : Body
        The arm (:class:`StoredPairsModel`).
    k : int >= 1, default :data:`DEFAULT_K`
        Posture neighbours averaged.
    sigma_m : float > 0, default :data:`DEFAULT_SIGMA_M`
        Width of the kernel on the outcomes' distances to the goal, m. 5 mm:
        about the spacing of the outcomes of a full run (the median reach
        error of ``nearest`` after 20,000 uniform postures on the Nao is
        about 5 mm), so that neighbours whose outcome lies a spacing or two
        from the goal count and farther ones fade. Measured on the Nao
        (20,000 uniform postures, 400 goals at the hand positions of other
        uniform postures, median reach error): sigma 2, 5, 10, 20 mm and
        1 m give 5.06, 4.77, 5.22, 7.13, 10.89 mm; ``nearest`` 5.08 mm,
        ``local_linear`` 2.61 mm.
    """

    def __init__(self, body: Body, k: int = DEFAULT_K, sigma_m: float = DEFAULT_SIGMA_M) -> None:
        self.k = check_count(k, "k", minimum=1)
        self.sigma_m = check_nonnegative(sigma_m, "sigma_m", positive=True)
        super().__init__(body)

    def inverse(self, x_goal_m: np.ndarray) -> np.ndarray | None:
        """The weighted mean posture for the goal, ``(n_arm,)`` rad, within the limits.

        None while no pair has been added; with fewer than ``k`` pairs, the
        mean over all of them.
        """
        store = self.store
        if store.n_samples == 0:
            return None
        g = check_vector(x_goal_m, 3, "x_goal_m")
        Q = store.postures_rad
        guess = Q[store.nearest(g)]
        idx, _ = store.k_nearest_postures(guess, min(self.k, store.n_samples))
        d2 = ((store.outcomes_m[idx] - g) ** 2).sum(axis=1)
        w = np.exp(-(d2 - d2.min()) / (2.0 * self.sigma_m ** 2))
        return self.clip(w @ Q[idx] / w.sum())


def make_weighted_nearest(body: Body, **params) -> WeightedNearest:
    """Factory of ``"weighted_nearest"``: the parameters of :class:`WeightedNearest`."""
    check_known("weighted_nearest", params, ("k", "sigma_m"))
    return WeightedNearest(body, **params)


register_sensorimotor("weighted_nearest", make_weighted_nearest)

__all__ = ["DEFAULT_K", "DEFAULT_SIGMA_M", "WeightedNearest", "make_weighted_nearest"]
