"""The ``weighted`` readout: the ``top_k`` links best scored by activation times strength vote.

Every link ``(i, j)`` is scored by the input activation ``A_i(x)`` times its
strength ``L_ij``; the ``top_k`` best-scoring links vote, and the result is
their output units' weights averaged with the scores as weights. With a sharp
activation (``"gaussian"``) this blends the neighbours of the winner; with the
paper's ``1 / (1 + tanh(d))``, which is nearly flat, the strongest links
overall dominate.
"""

from __future__ import annotations

import numpy as np

_CHUNK = 4096


def weighted_readout(
    activation: np.ndarray,
    links: np.ndarray,
    output_weights: np.ndarray,
    top_k: int,
    fallback: np.ndarray,
) -> np.ndarray:
    """Score-weighted mean of the output weights over the ``top_k`` best links.

    Parameters
    ----------
    activation : ndarray, shape (n_samples, n_in)
        Input-map activations ``A_i(x)``.
    links : ndarray, shape (n_in, n_out)
    output_weights : ndarray, shape (n_out, n_out_features)
    top_k : int
        Number of links that vote (at most ``n_in * n_out``).
    fallback : ndarray, shape (n_samples, n_out_features)
        Used for samples whose scores are all zero.

    Returns
    -------
    ndarray, shape (n_samples, n_out_features)
    """
    n_in, n_out = links.shape
    k = min(top_k, n_in * n_out)
    per_row = min(k, n_out)
    # The k best scores A_i L_ij lie among each row's `per_row` strongest links.
    cand = np.argsort(-links, axis=1, kind="stable")[:, :per_row]
    cand_strength = np.take_along_axis(links, cand, axis=1).ravel()
    cand_unit = cand.ravel()
    out = np.empty_like(fallback)
    for lo in range(0, activation.shape[0], _CHUNK):
        a = activation[lo:lo + _CHUNK]
        score = np.repeat(a, per_row, axis=1) * cand_strength
        top = np.argpartition(-score, k - 1, axis=1)[:, :k]
        w = np.take_along_axis(score, top, axis=1)
        total = w.sum(axis=1)
        units = cand_unit[top]
        mean = np.einsum("nk,nkd->nd", w, output_weights[units])
        ok = total > 0.0
        mean[ok] /= total[ok, None]
        mean[~ok] = fallback[lo:lo + _CHUNK][~ok]
        out[lo:lo + _CHUNK] = mean
    return out


__all__ = ["weighted_readout"]
