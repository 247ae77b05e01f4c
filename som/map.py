"""A 2-D self-organizing map, trained online as in the paper (or in batch)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from som import _kernels as K
from som._base import ParamsMixin
from som._format import MAP_KIND, read_model, restore_map, save_map_file
from som._validation import (
    RandomState,
    check_data,
    check_int,
    check_option,
    check_random_state,
    check_schedule,
    check_schedule_kind,
)
from som.batch import batch_epochs
from som.divergence import check_diverged, reference_scale
from som.errors import SomDataError, SomParameterError
from som.grid import TOPOLOGIES, Grid
from som.init import INITS, initial_weights
from som.plan import OnlinePlan
from som.schedule import SCHEDULES, schedule_values
from som.training import PAPER_TRAINING

NEIGHBORHOODS = ("gaussian", "paper", "printed")
UPDATES = ("kohonen", "printed")
TRAININGS = ("batch", "online")


class SelfOrganizingMap(ParamsMixin):
    """A Kohonen self-organizing map on a 2-D grid (scikit-learn estimator contract).

    The defaults follow the paper (sections 3.1-3.2; parameters and errata in
    NAO_FACTS.md) where it is clear and the standard Kohonen forms where the
    printed formulas are in error; each deviation is a named option (see
    docs/som.md for the mapping).

    Training (``training="online"``, the paper): ``n_iterations`` times, draw one
    sample ``x`` at random (with replacement) from the *whole* training set,
    find the winner ``i = argmin_j |x - w_j|`` (Euclidean), and update every unit::

        w_j += eta(t) * h(i, j) * (x - w_j)                    (update="kohonen")
        h(i, j) = exp(-|r_i - r_j|^2 / (2 pi sigma(t)^2))    (neighborhood="paper")

    with ``r`` the units' grid positions (:mod:`som.grid`). ``eta`` and ``sigma``
    follow ``schedule`` (:mod:`som.schedule`): by default they stay at
    ``learning_rate`` and ``sigma`` for the first ``anneal_start`` fraction of
    the iterations, then fall exponentially to ``learning_rate_end`` and ``sigma_end``.

    Parameters
    ----------
    rows, cols : int
        Grid size (>= 1 each); the map has ``rows * cols`` units.
    n_iterations : int, default 20000
        Online iterations (one sample each), as in the paper. The defaults of
        this and of the five schedule parameters below are read from
        :data:`som.training.PAPER_TRAINING`.
    learning_rate : float in (0, 1], default 0.9
        ``eta`` during the hold phase.
    sigma : float > 0, default 0.7
        Neighbourhood spread during the hold phase, in grid spacings.
    random_state : None, int, SeedSequence or Generator
        Seeds the initialization and the sample draws. Same int, same data:
        identical weights.
    learning_rate_end : float in (0, learning_rate], default 0.01
        ``eta`` at the last iteration (the paper gives no end value).
    sigma_end : float in (0, sigma], default 0.1
        ``sigma`` at the last iteration (the paper gives no end value; 0.1
        leaves the last updates to the winner alone).
    anneal_start : float in [0, 1], default 0.5
        Fraction of the iterations held constant before annealing (paper: half).
    neighborhood : {"paper", "gaussian", "printed"}, default "paper"
        ``"paper"``: Gaussian of the squared grid distance over ``2 pi sigma^2``
        (the printed denominator kept, its weight-space typo corrected; at
        sigma 0.7 a neighbour at distance 1 gets 0.72). ``"gaussian"``: the
        standard ``exp(-|r_i - r_j|^2 / (2 sigma^2))``. ``"printed"``: the formula
        as printed, ``exp((|w_i|^2 - |w_j|^2) / (2 pi sigma^2))`` in weight space
        (online only; it can exceed 1).
    update : {"kohonen", "printed"}, default "kohonen"
        ``"kohonen"``: ``w += eta h (x - w)``. ``"printed"``: the printed sign,
        ``w += eta h (w - x)``, which pushes units away from the data; fit then
        raises :class:`~som.errors.SomTrainingError` at every map size (the
        weights overflow, or end beyond :mod:`som.divergence`'s bound).
    topology : {"rectangular", "hexagonal"}, default "rectangular"
        Grid layout (:class:`som.grid.Grid`).
    init : {"random", "sample", "pca"}, default "random"
        Initial weights (:mod:`som.init`): uniform within the data's range,
        random training samples, or the plane of the first two principal components.
    training : {"online", "batch"}, default "online"
        ``"batch"``: ``n_epochs`` passes of the batch SOM (every unit moves to the
        neighbourhood-weighted mean of the samples won around it), with
        ``sigma`` on the same hold-then-anneal schedule over the epochs; the
        learning rate plays no part. Deterministic given the initialization.
    n_epochs : int, default 10
        Epochs of batch training (ignored online).
    schedule : {"paper", "inverse_time"}, default "paper"
        ``"paper"``: the hold-then-exponential curve above. ``"inverse_time"``:
        ``eta0 / (1 + t / tau)`` and ``sigma0 / (1 + t / tau)`` from ``t = 0``, the
        choice of the authors' own SOM library (the end values and
        ``anneal_start`` then play no part). In batch training ``t`` counts epochs.
    schedule_time_constant : float > 0, default 500.0
        ``tau`` of ``"inverse_time"``, in iterations (the authors' library: 500).

    Attributes
    ----------
    weights_ : ndarray, shape (rows * cols, n_features)
        Unit weights; unit ``j`` sits at row ``j // cols``, column ``j % cols``.
    n_features_in_ : int
        Dimension of the training data.
    n_iter_ : int
        Online iterations (or batch epochs) run so far.

    Notes
    -----
    Other trainers (:class:`~som.hebbian.HebbianAssociation`, :mod:`som.growth`,
    the file format) drive the map through :meth:`initialize`,
    :meth:`online_plan` + :meth:`set_trained_weights`, :meth:`train_batch` and
    :meth:`set_fitted_state`, never through its private state.
    """

    _fitted_attribute = "weights_"

    def __init__(
        self,
        rows: int,
        cols: int,
        *,
        n_iterations: int = PAPER_TRAINING.n_iterations,
        learning_rate: float = PAPER_TRAINING.learning_rate,
        sigma: float = PAPER_TRAINING.sigma,
        random_state: RandomState = None,
        learning_rate_end: float = PAPER_TRAINING.learning_rate_end,
        sigma_end: float = PAPER_TRAINING.sigma_end,
        anneal_start: float = PAPER_TRAINING.anneal_start,
        neighborhood: str = "paper",
        update: str = "kohonen",
        topology: str = "rectangular",
        init: str = "random",
        training: str = "online",
        n_epochs: int = 10,
        schedule: str = PAPER_TRAINING.schedule,
        schedule_time_constant: float = PAPER_TRAINING.schedule_time_constant,
    ) -> None:
        self.rows = rows
        self.cols = cols
        self.n_iterations = n_iterations
        self.learning_rate = learning_rate
        self.sigma = sigma
        self.random_state = random_state
        self.learning_rate_end = learning_rate_end
        self.sigma_end = sigma_end
        self.anneal_start = anneal_start
        self.neighborhood = neighborhood
        self.update = update
        self.topology = topology
        self.init = init
        self.training = training
        self.n_epochs = n_epochs
        self.schedule = schedule
        self.schedule_time_constant = schedule_time_constant
        self.validate_params()

    # ------------------------------------------------------------------ params
    def validate_params(self) -> None:
        """Raise :class:`~som.errors.SomParameterError` if a parameter is invalid."""
        Grid(self.rows, self.cols, self.topology)
        check_schedule(self.n_iterations, self.learning_rate, self.learning_rate_end,
                       self.sigma, self.sigma_end, self.anneal_start)
        check_int(self.n_epochs, "n_epochs")
        check_schedule_kind(self.schedule, self.schedule_time_constant, SCHEDULES)
        check_option(self.neighborhood, "neighborhood", NEIGHBORHOODS)
        check_option(self.update, "update", UPDATES)
        check_option(self.topology, "topology", TOPOLOGIES)
        check_option(self.init, "init", INITS)
        check_option(self.training, "training", TRAININGS)
        check_random_state(self.random_state)
        if self.training == "batch" and "printed" in (self.neighborhood, self.update):
            raise SomParameterError(
                "training='batch' needs neighborhood in ['gaussian', 'paper'] and "
                "update='kohonen'; the printed forms are online rules"
            )

    @property
    def grid(self) -> Grid:
        """The map's :class:`~som.grid.Grid`."""
        return Grid(self.rows, self.cols, self.topology)

    @property
    def n_units(self) -> int:
        """Number of units, ``rows * cols``."""
        return self.rows * self.cols

    # ---------------------------------------------------------------- training
    def fit(self, X: object, y: object = None) -> SelfOrganizingMap:
        """Initialize from ``X`` and train (``y`` is ignored).

        Parameters
        ----------
        X : array-like, shape (n_samples, n_features)
            Training data, finite, at least one sample.

        Returns
        -------
        self
        """
        self.validate_params()
        X = check_data(X)
        rng = check_random_state(self.random_state)
        self.initialize(X, rng)
        if self.training == "batch":
            self.train_batch(X)
        else:
            self._train_online(X, rng.integers(0, X.shape[0], size=self.n_iterations))
        return self

    def partial_fit(self, X: object, y: object = None) -> SelfOrganizingMap:
        """Present every row of ``X`` once, in order, continuing the online schedule.

        An unfitted map is first initialized from ``X``. Iterations past
        ``n_iterations`` take the last iteration's values. Always online, whatever ``training``.

        Parameters
        ----------
        X : array-like, shape (n_samples, n_features)

        Returns
        -------
        self
        """
        self.validate_params()
        if not self.is_fitted:
            self.initialize(X, check_random_state(self.random_state))
        X = check_data(X, n_features=self.n_features_in_)
        self._train_online(X, np.arange(X.shape[0]))
        return self

    def initialize(self, X: object, rng: np.random.Generator) -> SelfOrganizingMap:
        """Set the initial weights from ``X`` (by ``init``) and ``n_iter_ = 0``; returns self.

        ``X`` (n_samples, n_features) is the data the map will be trained on;
        ``rng`` (a numpy Generator) is drawn from by ``init="random"`` and ``"sample"``.
        """
        X = check_data(X)
        self.weights_ = np.ascontiguousarray(
            initial_weights(X, self.grid, self.init, check_random_state(rng)))
        self.n_features_in_ = X.shape[1]
        self.n_iter_ = 0
        self._reference = reference_scale(X)
        return self

    def train_batch(self, X: object) -> SelfOrganizingMap:
        """Run ``n_epochs`` of the batch SOM on ``X`` (n_samples, n_features_in_); returns self."""
        self.check_fitted()
        X = check_data(X, n_features=self.n_features_in_)
        sigmas = self._values(self.sigma, self.sigma_end, self.n_epochs, np.arange(self.n_epochs))
        W = batch_epochs(self.weights_, X, self.grid.sq_distances(), sigmas, self._sigma_factor())
        self.set_trained_weights(W.T, self.n_epochs)
        return self

    def online_plan(self, n_steps: int) -> OnlinePlan:
        """The arguments of a compiled online kernel for the next ``n_steps`` (>= 1) iterations.

        The iterations continue the schedule at ``n_iter_``. Run the kernel on
        ``plan.weights`` (trained in place), then hand them to :meth:`set_trained_weights`.
        """
        self.check_fitted()
        steps = np.arange(self.n_iter_, self.n_iter_ + check_int(n_steps, "n_steps"))
        eta = self._values(self.learning_rate, self.learning_rate_end, self.n_iterations, steps)
        sigma = self._values(self.sigma, self.sigma_end, self.n_iterations, steps)
        mode = K.PRINTED if self.neighborhood == "printed" else K.GRID
        sign = -1.0 if self.update == "printed" else 1.0
        grid = self.grid
        return OnlinePlan(np.ascontiguousarray(self.weights_.T), eta,
                          1.0 / (self._sigma_factor() * sigma**2),
                          (grid.cols, grid.hexagonal, grid.y_step, mode, sign),
                          K.workspace(self.n_units, self.rows, self.cols))

    def set_trained_weights(self, weights_feature_major: np.ndarray, n_steps: int) -> None:
        """Store ``OnlinePlan.weights`` (n_features_in_, n_units) after a kernel ran ``n_steps``.

        Raises :class:`~som.errors.SomTrainingError` if the weights diverged:
        not finite, or farther from the data than :mod:`som.divergence` allows
        (the printed forms diverge).
        """
        self.check_fitted()
        shape = (self.n_features_in_, self.n_units)
        if np.shape(weights_feature_major) != shape:
            raise SomDataError(
                f"trained weights must have shape {shape} (feature-major), got "
                f"{np.shape(weights_feature_major)}"
            )
        self.weights_ = np.ascontiguousarray(weights_feature_major.T)
        self.n_iter_ += int(n_steps)
        check_diverged(self.weights_, self._reference, self.n_iter_,
                       f"neighborhood={self.neighborhood!r}, update={self.update!r}")

    def set_fitted_state(self, weights: object, n_iter: int = 0) -> SelfOrganizingMap:
        """Make the map fitted with the given weights (growth, loading a file).

        Parameters
        ----------
        weights : array-like, shape (rows * cols, n_features)
            Unit weights, finite; copied.
        n_iter : int >= 0, default 0
            Iterations already run (0: the schedule starts afresh).

        Returns
        -------
        self
        """
        W = check_data(weights, "weights")
        if W.shape[0] != self.n_units:
            raise SomDataError(
                f"weights have {W.shape[0]} rows but a {self.rows}x{self.cols} map has "
                f"{self.n_units} units"
            )
        self.weights_ = W.copy()
        self.n_features_in_ = W.shape[1]
        self.n_iter_ = check_int(n_iter, "n_iter", minimum=0)
        self._reference = reference_scale(W)
        return self

    def _values(self, start: float, end: float, length: int, steps: np.ndarray) -> np.ndarray:
        """The schedule's values at ``steps`` (:func:`som.schedule.schedule_values`)."""
        return schedule_values(self.schedule, start, end, length, steps, self.anneal_start,
                               self.schedule_time_constant)

    def _sigma_factor(self) -> float:
        return 2.0 if self.neighborhood == "gaussian" else 2.0 * np.pi

    def _train_online(self, X: np.ndarray, idx: np.ndarray) -> None:
        plan = self.online_plan(idx.shape[0])
        K.train_online(plan.weights, X, idx.astype(np.int64), plan.eta, plan.c, *plan.geometry,
                       plan.workspace)
        self.set_trained_weights(plan.weights, idx.shape[0])

    # ----------------------------------------------------------------- queries
    def _query(self, X: object) -> tuple[np.ndarray, np.ndarray]:
        """Validated ``X`` and the weights feature-major, for the kernels."""
        self.check_fitted()
        X = check_data(X, n_features=self.n_features_in_)
        return X, np.ascontiguousarray(self.weights_.T)

    def predict(self, X: object) -> np.ndarray:
        """Best-matching unit of each sample.

        Parameters
        ----------
        X : array-like, shape (n_samples, n_features)

        Returns
        -------
        ndarray of int64, shape (n_samples,)
            Unit indices into ``weights_`` (first one on ties).
        """
        X, W = self._query(X)
        return K.best_units(W, X)[0]

    def transform(self, X: object) -> np.ndarray:
        """Euclidean distance of each sample to every unit, shape (n_samples, n_units)."""
        X, W = self._query(X)
        return np.sqrt(K.all_sq_distances(W, X))

    def winner_distance(self, X: object) -> np.ndarray:
        """Distance of each sample to its best-matching unit's weights, shape (n_samples,)."""
        X, W = self._query(X)
        return np.sqrt(K.best_units(W, X)[1])

    def quantization_error(self, X: object) -> float:
        """Mean distance between the samples and their best-matching units' weights."""
        return float(self.winner_distance(X).mean())

    def topographic_error(self, X: object) -> float:
        """Fraction of samples whose two best-matching units are not grid neighbours.

        Neighbours: the 8 surrounding units on a rectangular grid, the 6 on a
        hexagonal one (:attr:`som.grid.Grid.neighbour_radius`). A one-unit map
        has no pairs and scores 0.
        """
        X, W = self._query(X)
        if self.n_units < 2:
            return 0.0
        first, second = K.two_best_units(W, X)
        return float(np.mean(~self.grid.are_neighbours(first, second)))

    # ------------------------------------------------------------- persistence
    def save(self, path: str | Path) -> Path:
        """Write the fitted map to ``path`` (``.npz`` with JSON metadata, atomic; :mod:`som.io`)."""
        return save_map_file(self, path)

    @classmethod
    def load(cls, path: str | Path) -> SelfOrganizingMap:
        """Read a map written by :meth:`save`, validating it."""
        return restore_map(cls, *read_model(path, MAP_KIND), path)
