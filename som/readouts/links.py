"""Which output unit each input unit reads out: its strongest Hebbian link."""

from __future__ import annotations

import numpy as np

from som.errors import UnlinkedUnitError

#: What an input unit without links reads out (``HebbianAssociation(unlinked=...)``).
UNLINKED = ("nearest", "raise")


def linked_outputs(links: np.ndarray, input_weights: np.ndarray, unlinked: str) -> np.ndarray:
    """The output unit each input unit reads out through its strongest link.

    Parameters
    ----------
    links : ndarray, shape (n_in, n_out)
        Non-negative link strengths.
    input_weights : ndarray, shape (n_in, n_features)
        Input-map weights, used to find a substitute for unlinked units.
    unlinked : {"nearest", "raise"}
        An input unit without links (it never won in training) borrows the
        strongest link of the nearest linked input unit in weight space
        (``"nearest"``), or is marked ``-1`` (``"raise"``: readout raises).

    Returns
    -------
    ndarray of int64, shape (n_in,)
    """
    best = links.argmax(axis=1).astype(np.int64)
    linked = links.max(axis=1) > 0.0
    if linked.all():
        return best
    if not linked.any():
        raise UnlinkedUnitError("no input unit has a Hebbian link; fit on more data")
    if unlinked == "raise":
        return np.where(linked, best, -1)
    donors = np.flatnonzero(linked)
    orphans = np.flatnonzero(~linked)
    d2 = ((input_weights[orphans, None, :] - input_weights[None, donors, :]) ** 2).sum(axis=-1)
    best[orphans] = best[donors[d2.argmin(axis=1)]]
    return best


__all__ = ["UNLINKED", "linked_outputs"]
