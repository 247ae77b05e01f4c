"""Two self-organizing maps trained together and linked by Hebbian weights (paper, 3.1-3.2)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from som import _kernels as K
from som._base import ParamsMixin
from som._format import ASSOCIATION_KIND, read_model, restore_association, save_association_file
from som._validation import (
    RandomState,
    check_bool,
    check_data,
    check_float,
    check_int,
    check_option,
    check_paired,
    check_random_state,
)
from som.errors import SomDataError, SomParameterError
from som.map import SelfOrganizingMap
from som.readouts.links import UNLINKED, linked_outputs
from som.readouts.registry import MODEL_READOUTS
from som.readouts.weighted import weighted_readout
from som.readouts.winner import winner_readout
from som.rules import ACTIVATIONS, HEBBIAN_RULES, LINK_NORMALIZATIONS, LINK_SCOPES
from som.scaling import Standardizer
from som.training import PAPER_TRAINING


class HebbianAssociation(ParamsMixin):
    """An input map and an output map associated by Hebbian links.

    Training (``fit``, the paper's section 3.2): ``n_iterations`` times, one
    training pair ``(x, y)`` is drawn at random from the whole set; ``x``
    updates the input map and ``y`` the output map (each with its own
    schedule, :class:`~som.map.SelfOrganizingMap`); then the link between the
    two winners ``i`` and ``j`` grows::

        L_ij += hebbian_rate * A(|x - w_i|) * A(|y - w_j|),   A(d) = 1 / (1 + tanh(d))

    the activations taken after the local update (``hebbian_rule="positive"``;
    the options and their sources: :mod:`som.rules`). Links start at zero.
    Readout (``predict``): the input winner's strongest link names an output
    unit whose weights are returned (``readout="winner"``, the paper).

    With ``training="batch"`` maps, both maps are trained first and the links
    then grow over ``n_iterations`` random draws presented to the trained maps
    (with the maps' final neighbourhood for ``link_scope="neighborhood"``).

    Parameters
    ----------
    input_map, output_map : SelfOrganizingMap
        Unfitted maps for ``X`` and ``Y``; ``fit`` trains them in place. Both
        need the same ``n_iterations`` and ``training``.
    hebbian_rate : float > 0, default 0.01
        ``eta_h``, the paper's scaling factor (default read from
        :data:`som.training.PAPER_TRAINING`).
    readout : {"winner", "weighted"}, default "winner"
        The model's own readouts (:data:`som.readouts.MODEL_READOUTS`); see
        :mod:`som.readouts` for those that build on a fitted model.
    random_state : None, int, SeedSequence or Generator
        Seeds the sample draws and the initialization of any map whose own
        ``random_state`` is None. Same int, same data: identical maps and links.
    activation : {"tanh", "authors_tanh", "gaussian", "constant"}, default "tanh"
        ``A(d)``: the paper's ``1 / (1 + tanh(d))`` (in (0.5, 1] for ``d >= 0``,
        nearly flat on data in metres); the authors' library's
        ``1 / (1 + 2 tanh|d|)`` (in (1/3, 1]); ``exp(-d^2 / (2 width^2))``; or 1
        (links count co-wins).
    activation_width : None, float or (float, float), default None
        Width of the Gaussian activation for the input and output maps, in
        their data units. None: ``sqrt(total variance) / sqrt(n_units)`` of each
        map's training data, about one unit spacing on a 2-D sheet.
    link_scope : {"winners", "neighborhood"}, default "winners"
        ``"winners"``: only the winners' link grows (paper). ``"neighborhood"``:
        every ``L_ij`` grows by ``hebbian_rate * h_x(i) A_i(x) * h_y(j) A_j(y)``,
        ``h`` the maps' current neighbourhoods around their winners (the
        authors' library's winners-and-neighbours variant).
    link_normalization : {"none", "row", "column"}, default "none"
        Applied to ``links_`` after training: rows sum to 1 (the strongest link
        per input unit is unchanged), or columns sum to 1 (discounts output units
        that won often).
    top_k : int >= 1, default 4
        Links that vote in the ``"weighted"`` readout.
    unlinked : {"nearest", "raise"}, default "nearest"
        What an input unit that never won reads out (:func:`som.readouts.linked_outputs`).
    standardize : bool, default False
        Standard-score ``X`` and ``Y`` per dimension with the training data's
        mean and SD (:mod:`som.scaling`): the winner search, the Hebbian update
        and the activation then work on standard scores, as in the authors'
        own SOM library. Whether the paper's runs did is not known.
    hebbian_rule : {"positive", "oja"}, default "positive"
        ``"positive"``: ``L_ij += hebbian_rate a_i b_j`` (the paper). ``"oja"``:
        ``L_ij += hebbian_rate b_j (a_i - b_j L_ij)``, Oja's rule (an option of
        the authors' library), which bounds every link by ``max A / min A``.

    Attributes
    ----------
    links_ : ndarray, shape (n_in, n_out)
        Link strengths (after ``link_normalization``).
    activation_widths_ : ndarray, shape (2,)
        Gaussian widths used for the input and output maps (model units).
    n_iter_ : int
        Training iterations run so far.
    """

    _fitted_attribute = "links_"

    def __init__(
        self,
        input_map: SelfOrganizingMap,
        output_map: SelfOrganizingMap,
        *,
        hebbian_rate: float = PAPER_TRAINING.hebbian_rate,
        readout: str = "winner",
        random_state: RandomState = None,
        activation: str = PAPER_TRAINING.activation,
        activation_width: float | tuple[float, float] | None = None,
        link_scope: str = "winners",
        link_normalization: str = "none",
        top_k: int = 4,
        unlinked: str = "nearest",
        standardize: bool = PAPER_TRAINING.standardize,
        hebbian_rule: str = PAPER_TRAINING.hebbian_rule,
    ) -> None:
        self.input_map = input_map
        self.output_map = output_map
        self.hebbian_rate = hebbian_rate
        self.readout = readout
        self.random_state = random_state
        self.activation = activation
        self.activation_width = activation_width
        self.link_scope = link_scope
        self.link_normalization = link_normalization
        self.top_k = top_k
        self.unlinked = unlinked
        self.standardize = standardize
        self.hebbian_rule = hebbian_rule
        self.validate_params()

    def validate_params(self) -> None:
        """Raise :class:`~som.errors.SomParameterError` if a parameter (or a map's) is invalid."""
        for name in ("input_map", "output_map"):
            m = getattr(self, name)
            if not isinstance(m, SelfOrganizingMap):
                raise SomParameterError(
                    f"{name} must be a SelfOrganizingMap, got {type(m).__name__}"
                )
            m.validate_params()
        a, b = self.input_map, self.output_map
        for attr in ("n_iterations", "training"):
            if getattr(a, attr) != getattr(b, attr):
                raise SomParameterError(
                    f"input_map.{attr}={getattr(a, attr)!r} but output_map.{attr}="
                    f"{getattr(b, attr)!r}; both maps see the same sample each iteration"
                )
        check_float(self.hebbian_rate, "hebbian_rate")
        check_option(self.readout, "readout", MODEL_READOUTS)
        check_option(self.activation, "activation", list(ACTIVATIONS))
        check_option(self.link_scope, "link_scope", LINK_SCOPES)
        check_option(self.hebbian_rule, "hebbian_rule", HEBBIAN_RULES)
        check_option(self.link_normalization, "link_normalization", LINK_NORMALIZATIONS)
        check_option(self.unlinked, "unlinked", UNLINKED)
        check_int(self.top_k, "top_k")
        check_random_state(self.random_state)
        check_bool(self.standardize, "standardize")
        w = self.activation_width
        if w is not None:
            for v in np.broadcast_to(np.asarray(w, dtype=object), (2,)):
                check_float(v, "activation_width")

    # ---------------------------------------------------------------- training
    def fit(self, X: object, Y: object) -> HebbianAssociation:
        """Train both maps and the links on paired samples.

        Parameters
        ----------
        X : array-like, shape (n_samples, n_in_features)
            Inputs (e.g. marker positions, metres).
        Y : array-like, shape (n_samples, n_out_features)
            Outputs (e.g. joint angles, radians), row-paired with ``X``.

        Returns
        -------
        self
        """
        self.validate_params()
        X, Y = self._check_pairs(X, Y)
        rng = check_random_state(self.random_state)
        Xm, Ym = self._start(X, Y, rng)
        idx = rng.integers(0, X.shape[0], size=self.input_map.n_iterations)
        if self.input_map.training == "batch":
            self.input_map.train_batch(Xm)
            self.output_map.train_batch(Ym)
            self._train(Xm, Ym, idx, learn=False)
        else:
            self._train(Xm, Ym, idx, learn=True)
        return self

    def partial_fit(self, X: object, Y: object) -> HebbianAssociation:
        """Present every pair once, in order, continuing the maps' schedules and the links.

        An unfitted model is first initialized from this data (including the
        standardization). Always online.
        """
        self.validate_params()
        if not self.is_fitted:
            X, Y = self._check_pairs(X, Y)
            Xm, Ym = self._start(X, Y, check_random_state(self.random_state))
        else:
            X = check_data(X, "X", self.input_map.n_features_in_)
            Y = check_data(Y, "Y", self.output_map.n_features_in_)
            check_paired(X, Y)
            Xm, Ym = self.x_scaler_.transform(X), self.y_scaler_.transform(Y)
        self._train(Xm, Ym, np.arange(X.shape[0]), learn=True)
        return self

    @staticmethod
    def _check_pairs(X: object, Y: object) -> tuple[np.ndarray, np.ndarray]:
        X, Y = check_data(X, "X"), check_data(Y, "Y")
        check_paired(X, Y)
        return X, Y

    def _start(self, X: np.ndarray, Y: np.ndarray, rng: np.random.Generator):
        """Fit the scalers, initialize both maps and zero the links; data in model units."""
        if self.standardize:
            self.x_scaler_, self.y_scaler_ = Standardizer.fit(X), Standardizer.fit(Y)
        else:
            self.x_scaler_ = Standardizer.identity(X.shape[1])
            self.y_scaler_ = Standardizer.identity(Y.shape[1])
        Xm, Ym = self.x_scaler_.transform(X), self.y_scaler_.transform(Y)
        for m, Z in ((self.input_map, Xm), (self.output_map, Ym)):
            own = m.random_state is not None
            m.initialize(Z, check_random_state(m.random_state) if own else rng)
        self.activation_widths_ = self._widths(Xm, Ym)
        self.raw_links_ = np.zeros((self.input_map.n_units, self.output_map.n_units))
        self.n_iter_ = 0
        self._refresh_links()
        return Xm, Ym

    def _widths(self, Xm: np.ndarray, Ym: np.ndarray) -> np.ndarray:
        if self.activation_width is not None:
            return np.broadcast_to(np.asarray(self.activation_width, dtype=float), (2,)).copy()
        if self.activation != "gaussian":
            return np.ones(2)
        spread = [np.sqrt(Z.var(axis=0).sum() / m.n_units)
                  for Z, m in ((Xm, self.input_map), (Ym, self.output_map))]
        return np.where(np.array(spread) > 0.0, spread, 1.0)

    def _train(self, Xm: np.ndarray, Ym: np.ndarray, idx: np.ndarray, learn: bool) -> None:
        """Run the paired kernel; with ``learn=False`` the maps stay put and only links grow."""
        a, b = self.input_map, self.output_map
        n = idx.shape[0]
        pa, pb = (m.online_plan(n) if learn else m.online_plan(n).without_learning()
                  for m in (a, b))
        K.train_pair(pa.weights, pb.weights, Xm, Ym, idx.astype(np.int64), (pa.eta, pa.c),
                     (pb.eta, pb.c), pa.geometry, pb.geometry, pa.workspace, pb.workspace,
                     self.raw_links_, float(self.hebbian_rate), ACTIVATIONS[self.activation],
                     self.activation_widths_, self.link_scope == "neighborhood",
                     self.hebbian_rule == "oja")
        if learn:
            a.set_trained_weights(pa.weights, n)
            b.set_trained_weights(pb.weights, n)
        self.n_iter_ += idx.shape[0]
        self._refresh_links()

    def set_fitted_state(
        self,
        *,
        raw_links: object,
        activation_widths: object,
        x_scaler: Standardizer,
        y_scaler: Standardizer,
        n_iter: int = 0,
    ) -> HebbianAssociation:
        """Make the association fitted from given state (growth, loading a file).

        Both maps must be fitted already (:meth:`SelfOrganizingMap.set_fitted_state`).

        Parameters
        ----------
        raw_links : array-like, shape (n_in, n_out)
            Link strengths before ``link_normalization``, finite and >= 0; copied.
        activation_widths : array-like, shape (2,)
            Gaussian widths of the input and output activations (model units), > 0.
        x_scaler, y_scaler : Standardizer
            Original units to model units, of ``n_features_in_`` dimensions each.
        n_iter : int >= 0, default 0

        Returns
        -------
        self
        """
        a, b = self.input_map, self.output_map
        a.check_fitted()
        b.check_fitted()
        links = check_data(raw_links, "raw_links")
        if links.shape != (a.n_units, b.n_units) or (links < 0).any():
            raise SomDataError(f"raw_links must be >= 0 with shape {(a.n_units, b.n_units)}, "
                               f"got shape {links.shape}")
        widths = np.asarray(activation_widths, dtype=np.float64)
        if widths.shape != (2,) or not (np.isfinite(widths) & (widths > 0)).all():
            raise SomDataError(f"activation_widths must be two numbers > 0, got {widths}")
        for name, scaler, m in (("x_scaler", x_scaler, a), ("y_scaler", y_scaler, b)):
            if not isinstance(scaler, Standardizer) or scaler.mean.shape != (m.n_features_in_,):
                raise SomDataError(f"{name} must be a Standardizer of {m.n_features_in_} "
                                   "dimensions, matching its map")
        self.raw_links_, self.activation_widths_ = links.copy(), widths.copy()
        self.x_scaler_, self.y_scaler_ = x_scaler, y_scaler
        self.n_iter_ = check_int(n_iter, "n_iter", minimum=0)
        self._refresh_links()
        return self

    def _refresh_links(self) -> None:
        raw = self.raw_links_
        if self.link_normalization == "none":
            self.links_ = raw.copy()
            return
        axis = 1 if self.link_normalization == "row" else 0
        total = raw.sum(axis=axis, keepdims=True)
        self.links_ = np.divide(raw, total, out=np.zeros_like(raw), where=total > 0.0)

    # ----------------------------------------------------------------- queries
    @property
    def input_weights_(self) -> np.ndarray:
        """Input-map weights in the original units of ``X``, shape (n_in, n_in_features)."""
        self.check_fitted()
        return self.x_scaler_.inverse_transform(self.input_map.weights_)

    @property
    def output_weights_(self) -> np.ndarray:
        """Output-map weights in the original units of ``Y``, shape (n_out, n_out_features)."""
        self.check_fitted()
        return self.y_scaler_.inverse_transform(self.output_map.weights_)

    def _model_x(self, X: object) -> np.ndarray:
        self.check_fitted()
        X = check_data(X, "X", self.input_map.n_features_in_)
        return self.x_scaler_.transform(X)

    def input_winner(self, X: object) -> np.ndarray:
        """Input-map winner of each sample, int64 array of shape (n_samples,)."""
        return self.input_map.predict(self._model_x(X))

    def input_distance(self, X: object) -> np.ndarray:
        """Distance from each sample to its input winner's weights, in ``X``'s units, shape (n,).

        Its mean over a test set is the paper's Table 1 measure.
        """
        X = check_data(X, "X", getattr(self.input_map, "n_features_in_", None))
        w = self.input_weights_[self.input_winner(X)]
        return np.linalg.norm(X - w, axis=1)

    def linked_output_units(self) -> np.ndarray:
        """Output unit read out by each input unit (strongest link), shape (n_in,).

        Unlinked input units follow ``unlinked``: the nearest linked unit's
        choice, or ``-1`` with ``unlinked="raise"``.
        """
        self.check_fitted()
        return linked_outputs(self.links_, self.input_map.weights_, self.unlinked)

    def predict(self, X: object, readout: str | None = None) -> np.ndarray:
        """Output vector for each input.

        Parameters
        ----------
        X : array-like, shape (n_samples, n_in_features)
        readout : {"winner", "weighted"}, optional
            Overrides the ``readout`` parameter for this call.

        Returns
        -------
        ndarray, shape (n_samples, n_out_features)
            In ``Y``'s original units. With ``"winner"`` each row is exactly a row
            of :attr:`output_weights_`.
        """
        mode = check_option(self.readout if readout is None else readout, "readout",
                            MODEL_READOUTS)
        Xm = self._model_x(X)
        winners = self.input_map.predict(Xm)
        out_w = self.output_map.weights_
        pred = winner_readout(winners, self.linked_output_units(), out_w)
        if mode == "weighted":
            d = np.sqrt(K.all_sq_distances(np.ascontiguousarray(self.input_map.weights_.T), Xm))
            act = K.activations(d, ACTIVATIONS[self.activation], self.activation_widths_[0])
            pred = weighted_readout(act, self.links_, out_w, self.top_k, pred)
        return self.y_scaler_.inverse_transform(pred)

    # ------------------------------------------------------------- persistence
    def save(self, path: str | Path) -> Path:
        """Write the fitted model to ``path`` (``.npz`` with JSON metadata, atomic)."""
        return save_association_file(self, path)

    @classmethod
    def load(cls, path: str | Path) -> HebbianAssociation:
        """Read a model written by :meth:`save`, validating it."""
        return restore_association(cls, SelfOrganizingMap, *read_model(path, ASSOCIATION_KIND),
                                   path)
