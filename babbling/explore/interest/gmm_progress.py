"""``gmm_progress``: goals drawn from a Gaussian mixture over (time, goal, competence), weighted
by each component's competence progress.

After Explauto's ``gmm_progress_beta`` interest model (``GmmInterest``,
itself after Moulin-Frier & Oudeyer's GMM-based competence progress). The
model keeps the last ``n_samples`` attempts as rows ``(t, goal x, y, z,
competence)``, ``t`` the attempt's index (0, 1, ...) and competence
``-error_m`` (the protocol's, as the other progress models'; Explauto uses
``exp(-error)`` with errors in its toy units: our errors are well below 1 m,
where ``exp(-e) ~ 1 - e``, so after the standardization below the two columns
are nearly the same, and ``-error_m`` keeps one competence for every model).
Every ``update_frequency`` attempts, once the window is full, it standardizes
the rows (each column minus its mean, over its standard deviation; a
constant column becomes 0) and fits a mixture of ``n_components`` full-
covariance Gaussians by EM (:mod:`._gmm`). The **interest** of component
``k`` is ``exp(Sigma_k[t, competence])``, the covariance of time and
competence inside the component in standardized units: above 1 where
competence rises over time (progress), below 1 where it falls.

A goal is drawn as in Explauto's beta variant: a component with probability
proportional to its interest times its weight (its share of the window's
attempts, ``mass_weighted``, the default) or to its interest alone
(``mass_weighted=False``, Explauto's rule, which replaces the mixture's
weights by the normalized interests), then a point from that component's marginal
over the goal columns (a full-covariance Gaussian's marginal is its goal
block: mean and 3 x 3 covariance, back in metres), clipped to the goal box.
Explauto conditions the mixture on ``t``; we take the marginal, which does
not depend on where in time the component sits. Components holding less than
one attempt of responsibility (``N_k < 1``) get interest 0 and are never
drawn: their covariance is the regularization's, not the data's (our choice).
Until the first fit, goals are uniform in the box; after it, a share
``explore_share`` of the goals still is (0.2 by default; Explauto: 0).

Why the uniform share (our choice): the window holds only the last 40
attempts, so without it every goal comes from the last fit of the model's
own recent goals; the mixture drifts, and goals clipped to the box pile up on
its faces, where the arm reaches nothing: on the Nao (20,000 executions,
seed 0, ``nearest``) the final mean reach error and coverage were 10.9 mm
and 1,881 voxels with Explauto's rule and no uniform share, 16.5 mm and 635
voxels weighing by mass without it, 4.6 mm / 3,770 and 4.2 mm / 3,845 with
the share 0.2 (``random_goal``: 4.4 mm / 3,815).

Why the default weighs by mass (our choice): with Explauto's rule a part of
goal space gets goals in proportion to the number of components EM happened
to spend on it, not to its progress. In the test of
``tests/babbling/test_explore_gmm_progress.py`` (40 attempts, competence
rising in one half of the box, flat in the other) EM covers the rising half,
whose rows lie on a line in (t, competence), with one elongated component of
interest about 2, and the flat half with five components of interest about
1: Explauto's rule sends most goals to the flat half; weighing by mass
sends most to the rising one.

Each choice draws ``rng.random(3)`` before the first fit; after it
``rng.random()`` (below ``explore_share``: a uniform goal, ``rng.random(3)``;
else, rescaled, the component) and then ``rng.standard_normal(3)``.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from babbling._validate import check_bool, check_float, check_int
from babbling.errors import ConfigError
from babbling.explore.interest import _book, _gmm
from babbling.explore.protocols import GOAL, Region, register_interest
from nao_kin.body import Body

#: Attempts in the window (Explauto's ``n_samples``).
N_SAMPLES = 40
#: Mixture components (Explauto's ``n_components``).
N_COMPONENTS = 6
#: Attempts between fits once the window is full (Explauto's ``update_frequency``).
UPDATE_FREQUENCY = 10
#: Our choice: most EM iterations of a fit (scikit-learn's ``max_iter`` default, which
#: Explauto's fit used); fits of 40 rows converge in far fewer.
MAX_ITER = 100
#: Our choice: a fit stops when its objective rises by less than this per row
#: (scikit-learn's ``tol`` default).
TOL = 1e-3
#: Our choice: ``lambda`` of :mod:`._gmm`, standardized units: a variance floor of
#: 0.01 / N_k (about 0.0015 for the ~7 attempts of a component of 40 rows in 6), small
#: beside the columns' unit variance, enough to keep a 5 x 5 covariance of a handful
#: of rows invertible.
REGULARIZATION = 1e-2

#: Our choice: share of goals drawn uniformly in the box after the first fit, as the
#: other progress models' mode 2 (SAGG-RIAC's 20 %, :data:`._book.EXPLORE_SHARE`).
#: Explauto's model has none (0): its window then holds only goals drawn from its own
#: last fit, and the mixture drifts and shrinks onto a few spots (see the module).
EXPLORE_SHARE = _book.EXPLORE_SHARE


class GmmProgress:
    """GMM competence-progress interest model (see the module). Build it with :func:`make`."""

    space: ClassVar[str] = GOAL

    def __init__(self, box: tuple[np.ndarray, np.ndarray], n_samples: int, n_components: int,
                 update_frequency: int, max_iter: int, tol: float, regularization: float,
                 mass_weighted: bool, explore_share: float):
        self.low_m, self.high_m = box
        self.n_samples, self.n_components = n_samples, n_components
        self.update_frequency = update_frequency
        self.max_iter, self.tol, self.regularization = max_iter, tol, regularization
        self.mass_weighted, self.explore_share = mass_weighted, explore_share
        self.rows = np.zeros((n_samples, 5))  # ring buffer, row t % n_samples
        self.t = 0
        self.n_fits = 0
        # the last fit, in metres (goal block) and interests
        self.cum_interest = np.zeros(n_components)
        self.goal_means_m = np.zeros((n_components, 3))
        self.goal_chol_m = np.zeros((n_components, 3, 3))
        self.goal_std_m = np.zeros((n_components, 3))
        self.interest = np.zeros(n_components)
        self.owned = np.zeros(n_components, dtype=np.int64)
        self._weights = np.empty(n_components)
        self._means = np.empty((n_components, 5))
        self._covs = np.empty((n_components, 5, 5))
        self._resp = np.empty((n_samples, n_components))
        self._history = np.empty(max_iter)

    def choose(self, rng: np.random.Generator) -> np.ndarray:
        """A goal, shape (3,), m, inside the goal box."""
        if self.n_fits == 0:
            return self.low_m + rng.random(3) * (self.high_m - self.low_m)
        u = rng.random()
        if u < self.explore_share:
            return self.low_m + rng.random(3) * (self.high_m - self.low_m)
        u = (u - self.explore_share) / (1.0 - self.explore_share)
        k = int(np.searchsorted(self.cum_interest, u * self.cum_interest[-1], side="right"))
        k = min(k, self.n_components - 1)
        g = self.goal_means_m[k] + self.goal_chol_m[k] @ rng.standard_normal(3)
        return np.minimum(np.maximum(g, self.low_m), self.high_m)

    def record(self, choice: np.ndarray, outcome_m: np.ndarray, error_m: float) -> None:
        """Add the attempt's row; refit every ``update_frequency`` attempts once full."""
        goal = _book.as_goal(choice)
        row = self.rows[self.t % self.n_samples]
        row[0] = self.t
        row[1:4] = goal
        row[4] = _book.competence(error_m)
        self.t += 1
        if self.t >= self.n_samples and self.t % self.update_frequency == 0:
            self.fit()

    def window(self) -> np.ndarray:
        """The window's rows in time order, shape (min(t, n_samples), 5)."""
        if self.t < self.n_samples:
            return self.rows[:self.t].copy()
        return np.roll(self.rows, -(self.t % self.n_samples), axis=0)

    def fit(self) -> None:
        """Standardize the window, fit the mixture, derive interests and goal Gaussians."""
        X = self.window()
        mu = X.mean(axis=0)
        sd = X.std(axis=0)
        sd[sd == 0.0] = 1.0  # a constant column (e.g. every attempt failed) becomes 0
        Z = (X - mu) / sd
        _gmm.fit(Z, self.n_components, self.regularization, self.max_iter, self.tol,
                 self._weights, self._means, self._covs, self._resp, self._history)
        counts = self._weights * X.shape[0]
        supported = counts >= 1.0
        self.interest = np.where(supported, np.exp(self._covs[:, 0, 4]), 0.0)
        if not supported.any():  # cannot happen with n_samples >= n_components; be safe
            self.interest[:] = 1.0
        self.cum_interest = np.cumsum(self.interest * self._weights if self.mass_weighted
                                      else self.interest)
        g_sd = sd[1:4]
        self.goal_means_m = mu[1:4] + self._means[:, 1:4] * g_sd
        cov_m2 = self._covs[:, 1:4, 1:4] * np.outer(g_sd, g_sd)
        self.goal_chol_m = np.linalg.cholesky(cov_m2)
        self.goal_std_m = np.sqrt(np.diagonal(cov_m2, axis1=1, axis2=2))
        self.owned = np.bincount(np.argmax(self._resp[:X.shape[0]], axis=1),
                                 minlength=self.n_components)
        self.n_fits += 1

    def regions(self) -> list[Region]:
        """One box per component (mean +- 2 std of its goal block, clipped to the goal box),
        interest as above, attempts = window rows it is most responsible for; before the
        first fit, the whole box with interest 0."""
        if self.n_fits == 0:
            return [Region(self.low_m.copy(), self.high_m.copy(), 0.0, self.t)]
        lo = np.clip(self.goal_means_m - 2.0 * self.goal_std_m, self.low_m, self.high_m)
        hi = np.clip(self.goal_means_m + 2.0 * self.goal_std_m, self.low_m, self.high_m)
        return [Region(lo[k], hi[k], float(self.interest[k]), int(self.owned[k]))
                for k in range(self.n_components)]


def make(body: Body, goal_box_m: tuple, *, n_samples: int = N_SAMPLES,
         n_components: int = N_COMPONENTS, update_frequency: int = UPDATE_FREQUENCY,
         max_iter: int = MAX_ITER, tol: float = TOL,
         regularization: float = REGULARIZATION, mass_weighted: bool = True,
         explore_share: float = EXPLORE_SHARE) -> GmmProgress:
    """The ``gmm_progress`` interest model.

    Parameters
    ----------
    body : Body
        Unused; part of the factory signature.
    goal_box_m : (low (3,), high (3,)), m
    n_samples : int
        Window, >= n_components and >= 2 (:data:`N_SAMPLES`).
    n_components : int
        Mixture components, >= 1 (:data:`N_COMPONENTS`).
    update_frequency : int
        Attempts between fits, >= 1 (:data:`UPDATE_FREQUENCY`).
    max_iter : int
        EM iterations per fit, >= 1 (:data:`MAX_ITER`).
    tol : float
        EM stopping threshold per row, >= 0 (:data:`TOL`).
    regularization : float
        Covariance regularization ``lambda``, > 0, standardized units (:data:`REGULARIZATION`).
    mass_weighted : bool
        Draw components by interest times weight (True) or, as Explauto, by
        interest alone (False); see the module.
    explore_share : float
        Share of goals uniform in the box after the first fit, in [0, 1)
        (:data:`EXPLORE_SHARE`; 0: Explauto's model).

    Raises
    ------
    ConfigError
        Naming the parameter out of range.
    """
    box = _book.check_box(goal_box_m)
    k = check_int(n_components, "n_components", 1)
    n = check_int(n_samples, "n_samples", 2)
    if n < k:
        raise ConfigError(f"n_samples ({n}) must be >= n_components ({k}): each component "
                          f"needs attempts to fit")
    return GmmProgress(box, n, k, check_int(update_frequency, "update_frequency", 1),
                       check_int(max_iter, "max_iter", 1),
                       check_float(tol, "tol", 0.0, math.inf, low_open=False),
                       check_float(regularization, "regularization", 0.0, math.inf),
                       check_bool(mass_weighted, "mass_weighted"),
                       check_float(explore_share, "explore_share", 0.0, 1.0, low_open=False,
                                   high_open=True))


register_interest("gmm_progress", make)

__all__ = ["EXPLORE_SHARE", "MAX_ITER", "N_COMPONENTS", "N_SAMPLES", "REGULARIZATION", "TOL",
           "UPDATE_FREQUENCY", "GmmProgress", "make"]
