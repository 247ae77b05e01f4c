"""Scoring som's readouts on a body: reach and pointing errors of each on the same targets.

The readouts themselves (``winner``, ``weighted``, ``body``, ``local_linear``),
their registry and their order live in :mod:`som.readouts` (robot-free: the
body enters as a forward-kinematics callable). What stays here is the one
step that needs the robot and eval's measures: :func:`readout_errors`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from eval.experiments.metrics import REACH_FRAME, Errors, reach_errors
from som.readouts import READOUTS, postures_by_readout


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
        Names of :data:`som.readouts.READOUTS`.
    frame : str
        The judged point (the marker).

    Returns
    -------
    dict
        Readout name -> :class:`eval.experiments.metrics.Errors` (with the map's
        quantization error, the same for every readout).
    """
    chain = nao.chain(frame)

    def forward(q):
        return chain.positions(nao.check_arm(q, clip=True))

    postures = postures_by_readout(model, X_test, readouts, forward=forward,
                                   X_train=X_train, Y_train=Y_train)
    quant = 1000.0 * model.input_distance(X_test)
    out = {}
    for name, q in postures.items():
        _, reach_mm, angle = reach_errors(nao, q, X_test, frame)
        out[name] = Errors(reach_mm=reach_mm, pointing_deg=angle, quantization_mm=quant)
    return out


__all__ = ["readout_errors"]
