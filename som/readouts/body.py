"""The body-aware readout: among the output units linked to the input winner, the one
whose posture, run through the body's forward kinematics, lands nearest the target.

Robot-independent: the body enters only as ``forward``, a callable from
postures ``(m, n_joints)`` to points ``(m, n_features)`` (clamping to joint
limits is the callable's business). ``som`` never imports a robot.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from som._validation import check_data
from som.errors import SomDataError, UnlinkedUnitError

#: Forward kinematics as the body-aware readout takes it: postures (m, n_joints) -> points.
Forward = Callable[[np.ndarray], np.ndarray]

_CHUNK = 4096


def body_readout(model: Any, X: object, forward: Forward) -> np.ndarray:
    """Body-aware readout: the linked output unit whose forward kinematics lands nearest.

    Parameters
    ----------
    model : som.HebbianAssociation
        Fitted.
    X : array-like, shape (n, n_in_features)
        Targets, in the units of ``forward``'s points (e.g. m).
    forward : callable
        ``forward(q)`` -> points ``(m, n_in_features)`` for postures
        ``(m, n_out_features)``.

    Returns
    -------
    ndarray, shape (n, n_out_features)
        Rows of ``model.output_weights_``. A winner with no link of its own
        reads out as ``"winner"`` (its borrowed link).

    Raises
    ------
    SomDataError
        If ``X`` is not finite of the model's input dimension, or ``forward``
        returns points of the wrong shape.
    UnlinkedUnitError
        If a target wins an unlinked input unit and the model has ``unlinked="raise"``.
    """
    model.check_fitted()
    X = check_data(X, "X", model.input_map.n_features_in_)
    W = model.output_weights_
    p_units = np.asarray(forward(W))
    if p_units.shape != (W.shape[0], X.shape[1]):
        raise SomDataError(
            f"forward must map the {W.shape[0]} output-unit postures to points of shape "
            f"{(W.shape[0], X.shape[1])}, got {p_units.shape}"
        )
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
        if (best < 0).any():
            raise UnlinkedUnitError(
                f"{int(np.count_nonzero(best < 0))} target(s) won an input unit with no Hebbian "
                "link; pass unlinked='nearest' to borrow the nearest linked unit's link"
            )
        out[lo:lo + _CHUNK] = W[best]
    return out


__all__ = ["Forward", "body_readout"]
