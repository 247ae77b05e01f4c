"""The pairs a sensorimotor model has seen, in a growing array, and the searches over them.

:class:`SampleStore` keeps postures and outcomes in preallocated arrays that
double when full (amortized O(1) per :meth:`~SampleStore.add`, no tree to
rebuild); :meth:`~SampleStore.nearest` and :meth:`~SampleStore.k_nearest` are
exact searches over the outcomes through a voxel hash updated on each add
(:mod:`.voxels`; about the cost of a scan at worst). Ties go to the pair added
first, so results depend on nothing but the pairs and their order.
"""

from __future__ import annotations

import math

import numpy as np

from babbling.errors import DataError
from babbling.explore.sensorimotor.voxels import VoxelIndex, scan_k_nearest_rows
from nao_kin.body import Body

#: Pairs the arrays hold before their first doubling.
INITIAL_CAPACITY = 1024


class SampleStore:
    """Postures and outcomes of a body's arm, added one pair at a time.

    Parameters
    ----------
    body : Body
        Gives ``n_arm`` (the posture size) and the limits inverse postures are clipped to.
    """

    def __init__(self, body: Body) -> None:
        self.body = body
        self._lower, self._upper = body.arm_lower, body.arm_upper
        self._n_arm = body.n_arm
        self._q = np.empty((INITIAL_CAPACITY, body.n_arm))
        self._x = np.empty((INITIAL_CAPACITY, 3))
        self._n = 0
        self._index = VoxelIndex()
        self._one = (np.empty(1, dtype=np.int64), np.empty(1))

    @property
    def n_samples(self) -> int:
        """Pairs added so far."""
        return self._n

    @property
    def postures_rad(self) -> np.ndarray:
        """The added postures, shape (n_samples, n_arm), rad (a view: do not write)."""
        return self._q[:self._n]

    @property
    def outcomes_m(self) -> np.ndarray:
        """The added outcomes, shape (n_samples, 3), m (a view: do not write)."""
        return self._x[:self._n]

    def add(self, q_rad: object, x_m: object) -> tuple[np.ndarray, np.ndarray]:
        """Store one pair; returns it validated, as float64 arrays ``(n_arm,)``, ``(3,)``.

        Raises
        ------
        DataError
            If a shape is wrong or a value is not finite (an attempt the camera
            did not see has no outcome to learn from: do not add it).
        """
        q = check_vector(q_rad, self._n_arm, "q_rad")
        x = check_vector(x_m, 3, "x_m")
        if self._n == self._q.shape[0]:
            self._q = np.concatenate([self._q, np.empty_like(self._q)])
            self._x = np.concatenate([self._x, np.empty_like(self._x)])
        self._q[self._n] = q
        self._x[self._n] = x
        self._index.add(self._x, self._n)
        self._n += 1
        return q, x

    def nearest(self, x_goal_m: np.ndarray) -> int:
        """Index of the stored outcome nearest ``x_goal_m`` (3,) m (the first added on ties)."""
        idx, dist2 = self._one
        self._index.k_nearest(self._x, self._n, x_goal_m, idx, dist2)
        return int(idx[0])

    def k_nearest(self, x_goal_m: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """The ``k`` (<= n_samples) stored outcomes nearest the goal, nearest first.

        Returns
        -------
        idx : ndarray of int64, shape (k,)
        dist2_m2 : ndarray, shape (k,), m^2
            Squared distances to the goal.
        """
        idx = np.empty(k, dtype=np.int64)
        dist2 = np.empty(k)
        self._index.k_nearest(self._x, self._n, x_goal_m, idx, dist2)
        return idx, dist2

    def k_nearest_postures(self, q_rad: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """The ``k`` (<= n_samples) stored postures nearest ``q_rad`` (n_arm,) rad, nearest
        first (Euclidean over the joints; ties to the first added; a scan, O(n_samples)).

        Returns
        -------
        idx : ndarray of int64, shape (k,)
        dist2_rad2 : ndarray, shape (k,), rad^2
        """
        idx = np.empty(k, dtype=np.int64)
        dist2 = np.empty(k)
        scan_k_nearest_rows(self._q, self._n, np.ascontiguousarray(q_rad, dtype=np.float64),
                            idx, dist2)
        return idx, dist2

    def clip(self, q_rad: np.ndarray) -> np.ndarray:
        """``q_rad`` (n_arm,) clipped to the arm's limits (a new array)."""
        return np.minimum(np.maximum(q_rad, self._lower), self._upper)


class StoredPairsModel:
    """Base of the sensorimotor models here: a :class:`SampleStore` and the nearest answer.

    Parameters
    ----------
    body : Body
        The arm whose postures are learnt: its ``n_arm`` and limits.
    """

    def __init__(self, body: Body) -> None:
        self.store = SampleStore(body)

    @property
    def n_samples(self) -> int:
        """Pairs added so far."""
        return self.store.n_samples

    def add(self, q_rad: np.ndarray, x_m: np.ndarray) -> None:
        """Store one pair: posture ``(n_arm,)`` rad, marker position ``(3,)`` m (:class:`DataError`
        if a shape is wrong or a value not finite)."""
        self.store.add(q_rad, x_m)

    def nearest_posture(self, x_goal_m: np.ndarray) -> np.ndarray:
        """The posture of the stored outcome nearest the goal (validated, (3,) m), clipped.

        Ties go to the pair added first; needs at least one pair.
        """
        return self.clip(self.store.postures_rad[self.store.nearest(x_goal_m)])

    def clip(self, q_rad: np.ndarray) -> np.ndarray:
        """``q_rad`` (n_arm,) clipped to the arm's limits (a new array)."""
        return self.store.clip(q_rad)


def check_vector(value: object, size: int, name: str) -> np.ndarray:
    """``value`` as a finite float64 array of shape ``(size,)``, or :class:`DataError`."""
    v = np.asarray(value, dtype=np.float64)
    if v.shape != (size,):
        raise DataError(f"{name} must have shape ({size},), got {v.shape}")
    if not math.isfinite(v.sum()):  # one reduction: a NaN or inf anywhere makes the sum so
        raise DataError(f"{name} must be finite, got {v}")
    return v


__all__ = ["INITIAL_CAPACITY", "SampleStore", "StoredPairsModel", "check_vector"]
