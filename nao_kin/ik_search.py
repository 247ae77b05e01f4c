"""The search over one target's swivel circle for the nearest in-limit posture (numba).

For each target the in-limit solutions form arcs of the swivel circle
(:mod:`nao_kin.ik_swivel`). :func:`solve_one` picks the one closest to the
preferred posture, ``min |q - q_pref|^2`` over the in-limit arcs:

1. a grid of ``K`` swivel angles (a branch-free loop that vectorizes), every
   allowed root branch, each posture exact, and the angle of ``q_pref``'s own
   elbow (so that ``q_pref`` comes back when it reaches ``p``: tracking); the
   in-limit ones are scored by ``|q - q_pref|^2``;
2. around the best one (two grid steps wide): if a grid neighbour outside
   the limits has a lower cost, the minimum is on the arc's end, found by
   Illinois root finding on the signed margin to the limits (to 1e-13 rad,
   keeping the in-limit side); otherwise bounded Brent minimization of
   ``cost + penalty * violation``, which hands over to the same end search as
   soon as it meets a cheaper posture outside the limits
   (:func:`nao_kin.ik_refine.minimize_cost`); then the local maxima of the
   margin just outside the limits that are cheaper are explored for arcs
   shorter than the grid step (:func:`_explore_maxima`);
3. when no grid posture is in limits, every arc is shorter than the grid step
   (targets on the workspace's boundary, e.g. made by postures with two or
   three joints on limits, where the arc is one point): a finer grid, then
   every crossing of a joint with a limit between two of its samples
   (:func:`_explore_crossings`) and the margin's local maxima, accepting
   postures within :data:`~nao_kin.ik_refine.FEASIBLE_TOL_RAD` of the limits
   (clamped onto them).

The local searches are in :mod:`nao_kin.ik_refine`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin.ik_refine import (
    EXACT_TOL_RAD,
    FEASIBLE_TOL_RAD,
    around,
    crossing,
    explore,
    inside,
    minimize_cost,
    settle_point,
)
from nao_kin.ik_swivel import FASTMATH as _FAST
from nao_kin.ik_swivel import (
    distance2,
    margin,
    posture,
    posture_at,
    preferred_swivel,
    swivel_frame,
)

#: Radius margin of the quick out-of-range test (m); only saves time.
_RADIUS_MARGIN_M = 1e-6
#: Margin (rad, negated) within which a local maximum outside the limits is explored for
#: an arc the grid steps over: when an arc was found (only cheaper ones), and when not.
_EXPLORE_MARGIN_RAD, _HIDDEN_MARGIN_RAD = 0.2, 1.0
#: How many local maxima are explored at most.
_N_EXPLORE = 6
#: Grid margins below this (rad, negated) mark swivel angles with no root.
_NO_ROOT_MARGIN = 5.0

_jit = numba.njit(cache=True, error_model="numpy", fastmath=_FAST)


@_jit
def _fill_grid(geo, circ, signs_s, signs_e, trig, q_pref, tabs, q_tmp, best):  # pragma: no cover
    """Postures at the swivel angles of ``trig = (cos, sin)``, every branch, into ``tabs``.

    ``tabs = (cost_tab, margin_tab, q_tab)``, shapes ``(n_branches, K)``
    twice and ``(n_branches, 4, K)``; the loop over angles is branch-free and
    vectorizes. Then updates ``best`` with the nearest in-limit posture and
    returns its ``(k, branch)``, or ``(-1, -1)``.
    """
    vec, rot, lower, upper, _, _, sub = geo
    p, C, rho, u1, u2 = circ
    cos_tab, sin_tab = trig
    cost_tab, margin_tab, q_tab = tabs
    ne = signs_e.shape[0]
    K = cos_tab.shape[0]
    for ib in range(cost_tab.shape[0]):
        sign_s, sign_e = signs_s[ib // ne], signs_e[ib % ne]
        for k in range(K):
            q, gap = posture(vec, rot, sub, p, C, rho, u1, u2, cos_tab[k], sin_tab[k],
                             sign_s, sign_e)
            margin_tab[ib, k] = margin(q, lower, upper, gap)
            cost_tab[ib, k] = distance2(q, q_pref)
            q_tab[ib, 0, k] = q[0]
            q_tab[ib, 1, k] = q[1]
            q_tab[ib, 2, k] = q[2]
            q_tab[ib, 3, k] = q[3]
    best_k, best_b = -1, -1
    for ib in range(cost_tab.shape[0]):
        for k in range(K):
            if margin_tab[ib, k] >= -EXACT_TOL_RAD and cost_tab[ib, k] < best[0]:
                best[0] = cost_tab[ib, k]
                best[1:5] = q_tab[ib, :, k]
                best_k, best_b = k, ib
    return best_k, best_b


@_jit
def _explore_maxima(geo, circ, signs_s, signs_e, q_pref, tabs, q_tmp, best):  # pragma: no cover
    """Step 3 (and its use beside step 2): arcs the grid ``tabs`` steps over.

    Explores, highest first, the local maxima of the margin outside the
    limits that are cheaper than ``best``: within :data:`_EXPLORE_MARGIN_RAD`
    of the limits when ``best`` holds an answer (exact answers only), within
    :data:`_HIDDEN_MARGIN_RAD` when not (answers within
    :data:`FEASIBLE_TOL_RAD`). Returns whether ``best`` holds an answer.
    """
    cost_tab, margin_tab = tabs[0], tabs[1]
    K = margin_tab.shape[1]
    step = 2.0 * math.pi / K
    ne = signs_e.shape[0]
    found = best[0] < np.inf
    for _ in range(_N_EXPLORE):
        mk, mb, mv = -1, -1, -(_EXPLORE_MARGIN_RAD if found else _HIDDEN_MARGIN_RAD)
        for ib in range(margin_tab.shape[0]):
            for k in range(K):
                m = margin_tab[ib, k]
                if (mv < m < 0.0 and m >= margin_tab[ib, (k - 1) % K]
                        and m >= margin_tab[ib, (k + 1) % K] and cost_tab[ib, k] < best[0]):
                    mk, mb, mv = k, ib, m
        if mk < 0:
            break
        m3 = around(margin_tab, mb, mk)
        cost_tab[mb, mk] = np.inf  # explored
        ctx = (geo, circ, signs_s[mb // ne], signs_e[mb % ne], q_pref, q_tmp, best)
        if explore(mk * step, step, m3, ctx, EXACT_TOL_RAD if found else FEASIBLE_TOL_RAD):
            found = True
    return found


@_jit
def _explore_crossings(geo, circ, signs_s, signs_e, q_pref, tabs, q_tmp, best):  # pragma: no cover
    """Step 3 when no grid posture is in limits: where the joints meet their limits.

    An in-limit arc ends where a joint meets a limit, so an arc shorter than
    the fine grid's step (a point, at a corner of the workspace) lies on
    such a crossing: a sign change of ``q_j - limit`` between two fine-grid
    postures, refined by :func:`_crossing`. Crossings where another joint is
    further outside its limits than it moves across the interval (twice
    over) cannot be in limits and are skipped. Then, for limits touched
    without crossing (the workspace's outer sphere), the local maxima of the
    margin (:func:`_explore_maxima`). Answers within :data:`FEASIBLE_TOL_RAD`.
    """
    _, margin_tab, q_tab = tabs
    lower, upper = geo[2], geo[3]
    nb, K = margin_tab.shape
    step = 2.0 * math.pi / K
    ne = signs_e.shape[0]
    for ib in range(nb):
        ctx = (geo, circ, signs_s[ib // ne], signs_e[ib % ne], q_pref, q_tmp, best)
        for k in range(K):
            qa, qb = q_tab[ib, :, k], q_tab[ib, :, (k + 1) % K]
            if min(margin_tab[ib, k], margin_tab[ib, (k + 1) % K]) < -_NO_ROOT_MARGIN:
                continue
            for j in range(4):
                for side in range(2):
                    g_a = inside(qa, j, side, lower, upper)
                    g_b = inside(qb, j, side, lower, upper)
                    if (g_a > 0.0) == (g_b > 0.0) or abs(qb[j] - qa[j]) > math.pi:
                        continue
                    hopeless = False
                    for i in range(4):
                        reach = 2.0 * abs(qb[i] - qa[i])
                        for side_i in range(2):
                            if i != j or side_i != side:
                                a_i = inside(qa, i, side_i, lower, upper)
                                b_i = inside(qb, i, side_i, lower, upper)
                                hopeless = hopeless or max(a_i, b_i) < -reach
                    if not hopeless and crossing(ctx, j, side, k * step, g_a, (k + 1) * step,
                                                  g_b, FEASIBLE_TOL_RAD):
                        return settle_point(k * step, step, ctx)
    return _explore_maxima(geo, circ, signs_s, signs_e, q_pref, tabs, q_tmp, best)


@_jit
def solve_one(geo, signs_s, signs_e, grids, p, q_pref, scratch, q_tmp, best):  # pragma: no cover
    """The in-limit posture closest to ``q_pref`` with the hand on ``p``, if any.

    Parameters
    ----------
    geo : tuple
        ``(vectors, rotations, lower, upper, lengths, radius_range, subproblems)`` of
        :class:`~nao_kin.ik_geometry.ArmGeometry` (``lengths = (a, b)``).
    signs_s, signs_e : ndarray
        Allowed root branches of the shoulder and elbow subproblems.
    grids : tuple
        ``((cos, sin), (cos_fine, sin_fine))``: the swivel grid (K angles) and
        the finer one searched when no grid posture is in limits.
    p : 3-tuple
        Target, torso frame (m).
    q_pref : ndarray, shape (4,)
    scratch : tuple of ndarray
        Grid tables (see :func:`_fill_grid`) for the two grids.
    q_tmp : ndarray, shape (4,)
        Scratch.
    best : ndarray, shape (5,)
        Written: ``[cost, q1, q2, q3, q4]`` of the answer (up to
        :data:`FEASIBLE_TOL_RAD` outside the limits: clamp it).

    Returns
    -------
    bool
        Whether an in-limit posture reaches ``p``.
    """
    vec, rot, lower, upper, lengths, r_range, _ = geo
    best[0] = np.inf
    ok, C, rho, u1, u2 = swivel_frame(vec, lengths[0], lengths[1], p)
    dx, dy, dz = p[0] - vec[0][0], p[1] - vec[0][1], p[2] - vec[0][2]
    r = math.sqrt(dx * dx + dy * dy + dz * dz)
    if not ok or r < r_range[0] - _RADIUS_MARGIN_M or r > r_range[1] + _RADIUS_MARGIN_M:
        return False
    circ = (p, C, rho, u1, u2)
    q_pref = (q_pref[0], q_pref[1], q_pref[2], q_pref[3])  # a value: no reloads in the loops
    tabs = (scratch[0], scratch[1], scratch[2])
    best_k, best_b = _fill_grid(geo, circ, signs_s, signs_e, grids[0], q_pref, tabs, q_tmp, best)
    ne = signs_e.shape[0]
    step = 2.0 * math.pi / grids[0][0].shape[0]
    # the preferred posture's own elbow on the circle: q_pref itself when it reaches p
    # (tracking), whatever the grid sees
    phi_p = preferred_swivel(vec, rot, q_pref, C, u1, u2)
    best_pb, c_p, m_p = -1, np.inf, np.nan
    for ib in range(tabs[0].shape[0]):
        gap = posture_at(vec, rot, geo[6], p, C, rho, u1, u2, math.cos(phi_p), math.sin(phi_p),
                         signs_s[ib // ne], signs_e[ib % ne], q_tmp)
        m = margin(q_tmp, lower, upper, gap)
        cost = distance2(q_tmp, q_pref)
        if m >= -FEASIBLE_TOL_RAD and cost < best[0]:  # q_pref on a limit may round outside
            best[0] = cost
            best[1:5] = q_tmp
            best_pb, c_p, m_p = ib, cost, m
    if best_pb >= 0:
        ctx = (geo, circ, signs_s[best_pb // ne], signs_e[best_pb % ne], q_pref, q_tmp, best)
        minimize_cost(phi_p, step, (np.nan, c_p, np.nan), (np.nan, m_p, np.nan), ctx,
                       EXACT_TOL_RAD)
    elif best_k >= 0:
        ctx = (geo, circ, signs_s[best_b // ne], signs_e[best_b % ne], q_pref, q_tmp, best)
        minimize_cost(best_k * step, step, around(tabs[0], best_b, best_k),
                       around(tabs[1], best_b, best_k), ctx, EXACT_TOL_RAD)
    if best[0] < np.inf:
        return _explore_maxima(geo, circ, signs_s, signs_e, q_pref, tabs, q_tmp, best)
    # every arc is shorter than the grid step: a finer grid, then its intervals that may hide one
    tabs = (scratch[3], scratch[4], scratch[5])
    _fill_grid(geo, circ, signs_s, signs_e, grids[1], q_pref, tabs, q_tmp, best)
    return _explore_crossings(geo, circ, signs_s, signs_e, q_pref, tabs, q_tmp, best)


@_jit
def clamp_into(best, lower, upper, q_out):  # pragma: no cover
    for j in range(4):
        q_out[j] = min(max(best[1 + j], lower[j]), upper[j])


@_jit
def workspace(signs_s, signs_e, grids):  # pragma: no cover
    """Scratch arrays for :func:`solve_one`: ``(scratch, q_tmp, best)``."""
    nb = signs_s.shape[0] * signs_e.shape[0]
    K, K_fine = grids[0][0].shape[0], grids[1][0].shape[0]
    scratch = (np.empty((nb, K)), np.empty((nb, K)), np.empty((nb, 4, K)),
               np.empty((nb, K_fine)), np.empty((nb, K_fine)), np.empty((nb, 4, K_fine)))
    return scratch, np.empty(4), np.empty(5)


@_jit
def solve_batch(args, p, q_pref, q_out, ok_out):  # pragma: no cover
    """:func:`solve_one` for every row of ``p`` (n, 3) and ``q_pref`` (n, 4).

    ``args = (geo, signs_s, signs_e, grids)`` as :func:`solve_one` takes them.
    Writes ``q_out`` (n, 4), clamped onto the limits, and ``ok_out`` (n,).
    """
    geo, signs_s, signs_e, grids = args
    scratch, q_tmp, best = workspace(signs_s, signs_e, grids)
    for i in range(p.shape[0]):
        target = (p[i, 0], p[i, 1], p[i, 2])
        ok = solve_one(geo, signs_s, signs_e, grids, target, q_pref[i], scratch, q_tmp, best)
        ok_out[i] = ok
        if ok:
            clamp_into(best, geo[2], geo[3], q_out[i])
