"""The divergence check of a map's training: non-finite weights, or weights far beyond the data.

The Kohonen update with ``eta * h <= 1`` moves every unit towards the sample,
so a map's weights stay within the hull of its initial weights and its data.
The printed update (``w += eta h (w - x)``) pushes them away, and how far
they get in 20,000 iterations depends on the map: on the babbling data a 5x5
pair overflows to inf/NaN, a 15x15 pair ends with finite weights of about
1e130 (measured, seeds 0-2; docs/som.md). Finiteness alone does not catch the
latter, so a map also counts as diverged when a weight lies more than
:data:`DIVERGENCE_FACTOR` times the data's extent away from the data's centre.

The reference (centre and extent) is taken from the training data when a map
is initialized, and from the weights themselves when a fitted state is set
(a loaded file), which lie within the data's range.
"""

from __future__ import annotations

import numpy as np

from som.errors import SomTrainingError

#: A weight farther than this many data extents from the data's centre means divergence.
DIVERGENCE_FACTOR = 1e3


def reference_scale(Z: np.ndarray) -> tuple[np.ndarray, float]:
    """Centre (n_features,) and extent (the largest per-dimension range, or 1 if 0) of ``Z``.

    ``Z`` has shape (n_samples, n_features), in the map's (model) units.
    """
    lo, hi = Z.min(axis=0), Z.max(axis=0)
    extent = float((hi - lo).max())
    return 0.5 * (lo + hi), extent if extent > 0.0 else 1.0


def check_diverged(
    weights: np.ndarray, reference: tuple[np.ndarray, float], n_iter: int, options: str
) -> None:
    """Raise :class:`SomTrainingError` if ``weights`` (n_units, n_features) diverged.

    ``reference`` is :func:`reference_scale`'s output; ``options`` names the
    map's update rules for the message.
    """
    finite = bool(np.isfinite(weights).all())
    centre, extent = reference
    if finite:
        offset = float(np.abs(weights - centre).max())
        if offset <= DIVERGENCE_FACTOR * extent:
            return
        what = (f"a weight lies {offset:.3g} from the data's centre, more than "
                f"{DIVERGENCE_FACTOR:g} x the data's extent {extent:.3g}")
    else:
        what = "non-finite weights"
    raise SomTrainingError(
        f"training diverged: {what} after {n_iter} iterations ({options}); the printed "
        "forms diverge, use neighborhood='paper' and update='kohonen'"
    )


__all__ = ["DIVERGENCE_FACTOR", "check_diverged", "reference_scale"]
