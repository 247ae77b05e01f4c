"""Readouts of a trained pair: how a target becomes a posture, and how much that choice costs.

The maps and links are fixed; only the last step differs:

``winner`` (the paper)
    The input winner's strongest link names one output unit; its weights are
    the posture.
``weighted``
    The ``top_k`` links scored by input activation times link strength vote
    (:func:`som.readout.weighted_readout`, the model's own activation).
``body``
    Uses the body: among the output units linked to the input winner (link
    > 0), the one whose posture, run through forward kinematics, puts the
    judged point nearest the target.
``local_linear``
    Continuous, in the spirit of Ritter, Martinetz & Schulten's local linear
    maps: each input unit ``i`` carries an affine map
    ``q = b_i + A_i (x - c_i)`` fitted by least squares to the training pairs
    it wins (``c_i`` their mean target). The posture varies continuously with
    the target inside a unit's cell instead of jumping between unit weights.
    Units that won fewer than ``min_samples`` pairs fall back to ``winner``.

:func:`readout_errors` runs all of them on one test set, so the difference
between the map's error and the readout's shows in one table.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from eval.errors import EvalInputError
from eval.experiments.metrics import REACH_FRAME, Errors, reach_errors

READOUTS = ("winner", "weighted", "body", "local_linear")
_CHUNK = 4096

Forward = Callable[[np.ndarray], np.ndarray]


def _points(x: object, name: str, n_features: int) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise EvalInputError(f"{name} must be numeric: {exc}") from None
    if a.ndim != 2 or a.shape[1] != n_features or not np.isfinite(a).all():
        raise EvalInputError(
            f"{name} must be a finite array of shape (n, {n_features}), got {a.shape}"
        )
    return a


def body_readout(model, X: object, forward: Forward) -> np.ndarray:
    """Body-aware readout: the linked output unit whose forward kinematics lands nearest.

    Parameters
    ----------
    model : som.HebbianAssociation
        Fitted.
    X : array-like, shape (n, 3), m
        Targets.
    forward : callable
        ``forward(q)`` -> points ``(m, 3)`` for postures ``(m, n_joints)``
        (clamping to the joint limits is the callable's business).

    Returns
    -------
    ndarray, shape (n, n_joints)
        Rows of ``model.output_weights_``.
    """
    X = _points(X, "X", model.input_map.n_features_in_)
    W = model.output_weights_
    p_units = np.asarray(forward(W))
    winners = model.input_winner(X)
    linked = model.links_ > 0.0
    fallback = model.linked_output_units()
    out = np.empty((X.shape[0], W.shape[1]))
    for lo in range(0, X.shape[0], _CHUNK):
        x, w = X[lo:lo + _CHUNK], winners[lo:lo + _CHUNK]
        d2 = ((p_units[None, :, :] - x[:, None, :]) ** 2).sum(axis=-1)
        mask = linked[w]
        d2[~mask] = np.inf
        best = d2.argmin(axis=1)
        best = np.where(mask.any(axis=1), best, fallback[w])
        out[lo:lo + _CHUNK] = W[best]
    return out


class LocalLinearReadout:
    """Per-input-unit affine maps from target to posture (Ritter-style local linear maps).

    Parameters
    ----------
    ridge : float >= 0, default 0.0
        Tikhonov factor on the slopes, relative to the number of samples of
        the unit (0: plain least squares).
    min_samples : int, default 8
        A unit needs this many training pairs (and at least ``n_in + 1``) for
        its own map; otherwise it reads out as ``winner``.

    Attributes
    ----------
    centers_ : ndarray, shape (n_in, n_in_features)
        Mean training target of each unit (NaN where it has no map).
    offsets_ : ndarray, shape (n_in, n_out_features)
        ``b_i``, the posture at the centre.
    slopes_ : ndarray, shape (n_in, n_in_features, n_out_features)
        ``A_i`` transposed: ``q = b_i + (x - c_i) @ slopes_[i]``.
    has_map_ : ndarray of bool, shape (n_in,)
    """

    def __init__(self, ridge: float = 0.0, min_samples: int = 8) -> None:
        if not (np.isfinite(ridge) and ridge >= 0):
            raise EvalInputError(f"ridge must be a finite number >= 0, got {ridge!r}")
        if int(min_samples) != min_samples or min_samples < 1:
            raise EvalInputError(f"min_samples must be an integer >= 1, got {min_samples!r}")
        self.ridge = float(ridge)
        self.min_samples = int(min_samples)

    def fit(self, model, X: object, Y: object) -> LocalLinearReadout:
        """Fit every input unit's map on the training pairs it wins.

        Parameters
        ----------
        model : som.HebbianAssociation
            Fitted; its input map assigns the pairs to units.
        X : array-like, shape (n, n_in_features)
        Y : array-like, shape (n, n_out_features)

        Returns
        -------
        self
        """
        X = _points(X, "X", model.input_map.n_features_in_)
        Y = _points(Y, "Y", model.output_map.n_features_in_)
        if X.shape[0] != Y.shape[0]:
            raise EvalInputError(f"X has {X.shape[0]} rows but Y has {Y.shape[0]}")
        self.model_ = model
        n_units, d = model.input_map.n_units, X.shape[1]
        w = model.input_winner(X)
        count = np.bincount(w, minlength=n_units).astype(float)
        safe = np.maximum(count, 1.0)
        centers = np.stack([np.bincount(w, X[:, k], n_units) for k in range(d)], 1) / safe[:, None]
        Z = np.concatenate([np.ones((X.shape[0], 1)), X - centers[w]], axis=1)
        ZtZ = np.zeros((n_units, d + 1, d + 1))
        ZtY = np.zeros((n_units, d + 1, Y.shape[1]))
        np.add.at(ZtZ, w, Z[:, :, None] * Z[:, None, :])
        np.add.at(ZtY, w, Z[:, :, None] * Y[:, None, :])
        has = count >= max(self.min_samples, d + 1)
        reg = np.diag(np.r_[0.0, np.ones(d)])[None] * (self.ridge * count)[:, None, None]
        ZtZ[~has] = np.eye(d + 1)
        coef = np.linalg.solve(ZtZ + reg, ZtY)  # (n_units, d + 1, n_out)
        self.has_map_ = has & np.isfinite(coef).all(axis=(1, 2))
        self.centers_ = np.where(self.has_map_[:, None], centers, np.nan)
        self.offsets_ = coef[:, 0, :]
        self.slopes_ = coef[:, 1:, :]
        return self

    def predict(self, X: object) -> np.ndarray:
        """Posture for each target, shape (n, n_out_features)."""
        if not hasattr(self, "model_"):
            raise EvalInputError("this LocalLinearReadout is not fitted; call fit(model, X, Y)")
        model = self.model_
        X = _points(X, "X", model.input_map.n_features_in_)
        w = model.input_winner(X)
        q = model.predict(X, readout="winner")
        ok = self.has_map_[w]
        dx = X[ok] - self.centers_[w[ok]]
        q[ok] = self.offsets_[w[ok]] + np.einsum("nk,nkd->nd", dx, self.slopes_[w[ok]])
        return q


def readout_postures(
    model, X: object, readout: str, *, forward: Forward | None = None,
    local_linear: LocalLinearReadout | None = None,
) -> np.ndarray:
    """Postures of one readout for targets ``X`` (n, 3) m.

    Parameters
    ----------
    model : som.HebbianAssociation
    X : array-like, shape (n, 3)
    readout : one of :data:`READOUTS`
    forward : callable, optional
        Needed by ``"body"`` (see :func:`body_readout`).
    local_linear : LocalLinearReadout, optional
        Fitted; needed by ``"local_linear"``.

    Raises
    ------
    EvalInputError
        On an unknown readout or a missing ingredient.
    """
    if readout in ("winner", "weighted"):
        return model.predict(X, readout=readout)
    if readout == "body":
        if forward is None:
            raise EvalInputError("the 'body' readout needs forward (the body's kinematics)")
        return body_readout(model, X, forward)
    if readout == "local_linear":
        if local_linear is None:
            raise EvalInputError("the 'local_linear' readout needs a fitted LocalLinearReadout")
        return local_linear.predict(X)
    raise EvalInputError(f"unknown readout {readout!r}; choose one of {list(READOUTS)}")


def readout_errors(
    nao, model, X_test: np.ndarray, X_train: np.ndarray, Y_train: np.ndarray,
    readouts: Sequence[str] = READOUTS, frame: str = REACH_FRAME,
) -> dict[str, Errors]:
    """Errors of each readout of one trained Nao pair on the same test targets.

    Parameters
    ----------
    nao : nao_kin.NaoModel
    model : som.HebbianAssociation
        Fitted on ``(X_train, Y_train)``.
    X_test : ndarray, shape (n, 3), m
    X_train, Y_train : ndarray
        The training pairs (the local linear maps are fitted on them).
    readouts : sequence of str
    frame : str
        The judged point (the marker).

    Returns
    -------
    dict
        Readout name -> :class:`eval.metrics.Errors` (with the map's
        quantization error, the same for every readout).
    """
    chain = nao.chain(frame)

    def forward(q):
        return chain.positions(nao.check_arm(q, clip=True))

    llm = LocalLinearReadout().fit(model, X_train, Y_train) if "local_linear" in readouts else None
    quant = 1000.0 * model.input_distance(X_test)
    out = {}
    for name in readouts:
        q = readout_postures(model, X_test, name, forward=forward, local_linear=llm)
        _, reach_mm, angle = reach_errors(nao, q, X_test, frame)
        out[name] = Errors(reach_mm=reach_mm, pointing_deg=angle, quantization_mm=quant)
    return out


__all__ = [
    "READOUTS",
    "LocalLinearReadout",
    "body_readout",
    "readout_errors",
    "readout_postures",
]
