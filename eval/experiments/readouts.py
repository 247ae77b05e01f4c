"""Scoring som's readouts on a body: reach and pointing errors of each on the same targets.

The readouts themselves (``winner``, ``weighted``, ``body``, ``local_linear``),
their registry and their order live in :mod:`som.readouts` (robot-free: the
body enters as a forward-kinematics callable). What stays here is the one
step that needs the robot and eval's measures: :func:`readout_errors`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from eval.experiments.metrics import Errors, reach_errors
from nao_kin.body import Body
from som.readouts import READOUTS, postures_by_readout


def readout_errors(
    body: Body, model, X_test: np.ndarray, X_train: np.ndarray, Y_train: np.ndarray,
    readouts: Sequence[str] = READOUTS, frame: str | None = None,
) -> dict[str, Errors]:
    """Errors of each readout of one trained pair on the same test targets.

    Parameters
    ----------
    body : nao_kin.body.Body
        The body the pair was trained on (``get_body(name)``).
    model : som.HebbianAssociation
        Fitted on ``(X_train, Y_train)``.
    X_test : ndarray, shape (n, 3), m
    X_train, Y_train : ndarray
        The training pairs (the local linear maps are fitted on them).
    readouts : sequence of str
        Names of :data:`som.readouts.READOUTS`.
    frame : str, optional
        The judged point: the body's marker frame (the point babbling taught
        the maps) by default.

    Returns
    -------
    dict
        Readout name -> :class:`eval.experiments.metrics.Errors` (with the map's
        quantization error, the same for every readout).
    """
    frame = body.marker_frame if frame is None else frame
    chain = body.chain(frame)

    def forward(q):
        return chain.positions(body.check_arm(q, clip=True))

    postures = postures_by_readout(model, X_test, readouts, forward=forward,
                                   X_train=X_train, Y_train=Y_train)
    quant = 1000.0 * model.input_distance(X_test)
    out = {}
    for name, q in postures.items():
        _, reach_mm, angle = reach_errors(body, q, X_test, frame)
        out[name] = Errors(reach_mm=reach_mm, pointing_deg=angle, quantization_mm=quant)
    return out


__all__ = ["readout_errors"]
