"""The paper's readout (section 4): the input winner's strongest link names one output unit,
whose weights are the answer."""

from __future__ import annotations

import numpy as np

from som.errors import UnlinkedUnitError


def winner_readout(
    winners: np.ndarray, linked: np.ndarray, output_weights: np.ndarray
) -> np.ndarray:
    """Output weights of the unit linked to each winner.

    Parameters
    ----------
    winners : ndarray of int, shape (n_samples,)
        Input-map winner of each sample.
    linked : ndarray of int, shape (n_in,)
        Output unit of each input unit (:func:`som.readouts.links.linked_outputs`);
        ``-1`` marks an unlinked unit.
    output_weights : ndarray, shape (n_out, n_out_features)

    Returns
    -------
    ndarray, shape (n_samples, n_out_features)

    Raises
    ------
    UnlinkedUnitError
        If a sample won an input unit marked ``-1``.
    """
    units = linked[winners]
    if (units < 0).any():
        n_bad = int(np.count_nonzero(units < 0))
        raise UnlinkedUnitError(
            f"{n_bad} sample(s) won an input unit with no Hebbian link; "
            "pass unlinked='nearest' to borrow the nearest linked unit's link"
        )
    return output_weights[units]


__all__ = ["winner_readout"]
