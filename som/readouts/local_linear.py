"""The ``local_linear`` readout: per-input-unit affine maps from target to posture.

In the spirit of Ritter, Martinetz & Schulten's local linear maps: each input
unit ``i`` carries an affine map ``q = b_i + A_i (x - c_i)`` fitted by least
squares to the training pairs it wins (``c_i`` their mean target). The posture
varies continuously with the target inside a unit's cell instead of jumping
between unit weights. Units that won fewer than ``min_samples`` pairs fall
back to the ``winner`` readout.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from som._validation import check_data, check_float, check_int, check_paired
from som.errors import NotFittedError


class LocalLinearReadout:
    """Per-input-unit affine maps from target to posture (Ritter-style local linear maps).

    Parameters
    ----------
    ridge : float >= 0, default 0.0
        Tikhonov factor on the slopes, relative to the number of samples of
        the unit (0: plain least squares).
    min_samples : int >= 1, default 8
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
        self.ridge = check_float(ridge, "ridge", 0.0, np.inf, low_open=False, high_open=True)
        self.min_samples = check_int(min_samples, "min_samples")

    def fit(self, model: Any, X: object, Y: object) -> LocalLinearReadout:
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
        model.check_fitted()
        X = check_data(X, "X", model.input_map.n_features_in_)
        Y = check_data(Y, "Y", model.output_map.n_features_in_)
        check_paired(X, Y)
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
        """Posture for each target, shape (n, n_out_features).

        Raises
        ------
        NotFittedError
            Before :meth:`fit`.
        """
        if not hasattr(self, "model_"):
            raise NotFittedError(
                "this LocalLinearReadout is not fitted yet; call fit(model, X, Y) first"
            )
        model = self.model_
        X = check_data(X, "X", model.input_map.n_features_in_)
        w = model.input_winner(X)
        q = model.predict(X, readout="winner")
        ok = self.has_map_[w]
        dx = X[ok] - self.centers_[w[ok]]
        q[ok] = self.offsets_[w[ok]] + np.einsum("nk,nkd->nd", dx, self.slopes_[w[ok]])
        return q


__all__ = ["LocalLinearReadout"]
