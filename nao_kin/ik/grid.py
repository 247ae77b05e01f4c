"""The grid of swivel angles of :mod:`nao_kin.ik.search` (numba): its table of postures.

For a target's elbow circle (:mod:`nao_kin.ik.swivel`), :func:`fill_grid`
computes the posture at each of ``K`` swivel angles on every root branch
(:func:`branch`) into a table ``(n_branches, 6, K)`` (rows ``TAB_*``: cost,
margin to the limits, the four angles), branch-free so that it vectorizes;
:func:`next_maximum` finds the margin's local maxima just outside the
limits, where arcs narrower than the grid step may hide.
"""

from __future__ import annotations

import numpy as np

from nao_kin.ik.geometry import G_NE, G_SIGNS_E, G_SIGNS_S, NG
from nao_kin.ik.jit import inline, inline_ir, values
from nao_kin.ik.refine import EXACT_TOL_RAD, W_COST, keep
from nao_kin.ik.swivel import NT, T_SE, T_SS, distance2, margin, posture

#: Grid margins below this (rad, negated) mark swivel angles with no root.
NO_ROOT_MARGIN = 5.0
#: Rows of a grid table ``(n_branches, 6, K)``: cost, margin, the posture's four angles.
TAB_COST, TAB_MARGIN, TAB_Q = 0, 1, 2


@inline
def branch(g, t, ib):  # pragma: no cover - jitted
    """Select root branch ``ib`` (shoulder-major) in the target array ``t``."""
    ne = int(g[G_NE])
    t[T_SS], t[T_SE] = g[G_SIGNS_S + ib // ne], g[G_SIGNS_E + ib % ne]


@inline_ir
def fill_grid(g, t, w, grid, tab):  # pragma: no cover - jitted
    """Postures at the swivel angles of ``grid = [cos, sin]`` (2, K), every branch, into ``tab``.

    ``tab``: rows :data:`TAB_COST`, :data:`TAB_MARGIN`, :data:`TAB_Q` per
    branch; the loop over angles is branch-free and vectorizes (the geometry
    and the target are values). Then makes the nearest in-limit posture the
    answer in ``w`` if it beats it, and returns its ``(k, branch)``, or ``(-1, -1)``.
    """
    gv, tv = values(g, NG), values(t, NT)
    cos_tab, sin_tab = grid[0], grid[1]
    ne = int(g[G_NE])
    nb, K = tab.shape[0], tab.shape[2]
    for ib in range(nb):
        sign_s, sign_e = g[G_SIGNS_S + ib // ne], g[G_SIGNS_E + ib % ne]
        for k in range(K):
            q, gap = posture(gv, tv, cos_tab[k], sin_tab[k], sign_s, sign_e)
            tab[ib, TAB_MARGIN, k] = margin(q, gv, gap)
            tab[ib, TAB_COST, k] = distance2(q, tv)
            tab[ib, TAB_Q, k] = q[0]
            tab[ib, TAB_Q + 1, k] = q[1]
            tab[ib, TAB_Q + 2, k] = q[2]
            tab[ib, TAB_Q + 3, k] = q[3]
    best_k, best_b = np.int64(-1), np.int64(-1)
    for ib in range(nb):
        for k in range(K):
            if tab[ib, TAB_MARGIN, k] >= -EXACT_TOL_RAD and tab[ib, TAB_COST, k] < w[W_COST]:
                keep(w, tab[ib, TAB_COST, k], (tab[ib, TAB_Q, k], tab[ib, TAB_Q + 1, k],
                                               tab[ib, TAB_Q + 2, k], tab[ib, TAB_Q + 3, k]))
                best_k, best_b = k, ib
    return best_k, best_b


@inline_ir
def next_maximum(tab, cost_bound, margin_bound):  # pragma: no cover - jitted
    """The highest local maximum of the margin in ``tab`` within ``(margin_bound, 0)``.

    Only samples cheaper than ``cost_bound`` count. Returns ``(k, branch)``,
    or ``(-1, -1)``.
    """
    nb, K = tab.shape[0], tab.shape[2]
    mk, mb, mv = np.int64(-1), np.int64(-1), margin_bound
    for ib in range(nb):
        for k in range(K):
            m = tab[ib, TAB_MARGIN, k]
            if (mv < m < 0.0 and m >= tab[ib, TAB_MARGIN, (k - 1) % K]
                    and m >= tab[ib, TAB_MARGIN, (k + 1) % K]
                    and tab[ib, TAB_COST, k] < cost_bound):
                mk, mb, mv = k, ib, m
    return mk, mb


__all__ = ["NO_ROOT_MARGIN", "TAB_COST", "TAB_MARGIN", "TAB_Q", "branch", "fill_grid",
           "next_maximum"]
