"""The arguments of one run of a compiled online kernel, for one map.

:meth:`som.map.SelfOrganizingMap.online_plan` builds it; a trainer (the map
itself, :class:`som.hebbian.HebbianAssociation`) runs a kernel of
:mod:`som._kernels` on it and hands the trained weights back with
:meth:`~som.map.SelfOrganizingMap.set_trained_weights`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class OnlinePlan(NamedTuple):
    """What a compiled online kernel (:mod:`som._kernels`) takes for one map.

    Attributes
    ----------
    weights : ndarray, shape (n_features, n_units)
        Feature-major copy of the weights, trained in place by the kernel.
    eta : ndarray, shape (n_steps,)
        Learning rate at each iteration.
    c : ndarray, shape (n_steps,)
        Neighbourhood factor ``1 / (k sigma^2)`` at each iteration (``k`` is
        ``2 pi`` for ``"paper"``/``"printed"``, 2 for ``"gaussian"``).
    geometry : tuple
        ``(cols, hexagonal, y_step, mode, sign)``: the grid and the update rule.
    workspace : tuple of ndarray
        Scratch arrays of the kernel (:func:`som._kernels.workspace`).
    """

    weights: np.ndarray
    eta: np.ndarray
    c: np.ndarray
    geometry: tuple[int, bool, float, int, float]
    workspace: tuple[np.ndarray, ...]

    def without_learning(self) -> OnlinePlan:
        """The same plan with the map held still: ``eta = 0`` and the last step's ``c`` throughout.

        For links that grow on trained maps (batch training): the kernel then
        moves no unit, and a neighbourhood link scope uses the final spread.
        """
        return OnlinePlan(self.weights, np.zeros_like(self.eta), np.full_like(self.c, self.c[-1]),
                          self.geometry, self.workspace)


__all__ = ["OnlinePlan"]
