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
   shorter than the grid step (:func:`_explore_arcs`);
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

import numpy as np

from nao_kin.ik_geometry import (
    G_HI,
    G_LO,
    G_NE,
    G_NS,
    G_RMAX,
    G_RMIN,
    G_S,
    G_SIGNS_E,
    G_SIGNS_S,
    NG,
)
from nao_kin.ik_refine import (
    EXACT_TOL_RAD,
    FEASIBLE_TOL_RAD,
    NW,
    W_COST,
    W_Q,
    around,
    crossing,
    evaluate,
    explore,
    inside,
    keep,
    minimize_cost,
    settle_point,
)
from nao_kin.ik_swivel import (
    NT,
    T_QP,
    T_SE,
    T_SS,
    distance2,
    entry,
    inline_ir,
    kernel,
    margin,
    posture,
    preferred_swivel,
    swivel_frame,
    values,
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
#: Rows of a grid table ``(n_branches, 6, K)``: cost, margin, the posture's four angles.
TAB_COST, TAB_MARGIN, TAB_Q = 0, 1, 2


@inline_ir
def branch(g, t, ib):  # pragma: no cover - jitted
    """Select root branch ``ib`` (shoulder-major) in the target array ``t``."""
    ne = int(g[G_NE])
    t[T_SS], t[T_SE] = g[G_SIGNS_S + ib // ne], g[G_SIGNS_E + ib % ne]


@kernel
def _fill_grid(g, t, w, grid, tab):  # pragma: no cover - jitted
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
    best_k, best_b = -1, -1
    for ib in range(nb):
        for k in range(K):
            if tab[ib, TAB_MARGIN, k] >= -EXACT_TOL_RAD and tab[ib, TAB_COST, k] < w[W_COST]:
                keep(w, tab[ib, TAB_COST, k], (tab[ib, TAB_Q, k], tab[ib, TAB_Q + 1, k],
                                               tab[ib, TAB_Q + 2, k], tab[ib, TAB_Q + 3, k]))
                best_k, best_b = k, ib
    return best_k, best_b


@inline_ir
def _explore_crossings(g, t, w, tab):  # pragma: no cover - jitted
    """Step 3 when no grid posture is in limits: where the joints meet their limits.

    An in-limit arc ends where a joint meets a limit, so an arc shorter than
    the fine grid's step (a point, at a corner of the workspace) lies on
    such a crossing: a sign change of ``q_j - limit`` between two fine-grid
    postures, refined by :func:`~nao_kin.ik_refine.crossing`. Crossings where
    another joint is further outside its limits than it moves across the
    interval (twice over) cannot be in limits and are skipped. Answers within
    :data:`FEASIBLE_TOL_RAD`; returns whether there is one (if not, limits
    may still be touched without crossing, e.g. on the workspace's outer
    sphere: the maxima in :func:`_explore_arcs`).
    """
    nb, K = tab.shape[0], tab.shape[2]
    step = 2.0 * math.pi / K
    for ib in range(nb):
        branch(g, t, ib)
        for k in range(K):
            k1 = (k + 1) % K
            if min(tab[ib, TAB_MARGIN, k], tab[ib, TAB_MARGIN, k1]) < -_NO_ROOT_MARGIN:
                continue
            for j in range(4):
                qa, qb = tab[ib, TAB_Q + j, k], tab[ib, TAB_Q + j, k1]
                for side in range(2):
                    g_a, g_b = inside(qa, j, side, g), inside(qb, j, side, g)
                    if (g_a > 0.0) == (g_b > 0.0) or abs(qb - qa) > math.pi:
                        continue
                    hopeless = False
                    for i in range(4):
                        qa_i, qb_i = tab[ib, TAB_Q + i, k], tab[ib, TAB_Q + i, k1]
                        reach = 2.0 * abs(qb_i - qa_i)
                        for side_i in range(2):
                            if i != j or side_i != side:
                                a_i, b_i = inside(qa_i, i, side_i, g), inside(qb_i, i, side_i, g)
                                hopeless = hopeless or max(a_i, b_i) < -reach
                    if not hopeless and crossing(g, t, w, j, side, k * step, g_a, (k + 1) * step,
                                                 g_b, FEASIBLE_TOL_RAD):
                        return settle_point(g, t, w, k * step, step, FEASIBLE_TOL_RAD)
    return False


@kernel
def _explore_arcs(g, t, w, tab, crossings):  # pragma: no cover - jitted
    """Step 3 (and its use beside step 2): arcs the grid ``tab`` steps over.

    With ``crossings`` (no posture of the fine grid ``tab`` is in limits),
    :func:`_explore_crossings` first. Then explores, highest first, the local
    maxima of the margin outside the limits that are cheaper than the
    answer: within :data:`_EXPLORE_MARGIN_RAD` of the limits when there is
    an answer (exact answers only), within :data:`_HIDDEN_MARGIN_RAD` when
    not (answers within :data:`FEASIBLE_TOL_RAD`). Returns whether there is
    an answer.
    """
    if crossings and _explore_crossings(g, t, w, tab):
        return True
    nb, K = tab.shape[0], tab.shape[2]
    step = 2.0 * math.pi / K
    found = w[W_COST] < np.inf
    for _ in range(_N_EXPLORE):
        mk, mb, mv = -1, -1, -(_EXPLORE_MARGIN_RAD if found else _HIDDEN_MARGIN_RAD)
        for ib in range(nb):
            for k in range(K):
                m = tab[ib, TAB_MARGIN, k]
                if (mv < m < 0.0 and m >= tab[ib, TAB_MARGIN, (k - 1) % K]
                        and m >= tab[ib, TAB_MARGIN, (k + 1) % K]
                        and tab[ib, TAB_COST, k] < w[W_COST]):
                    mk, mb, mv = k, ib, m
        if mk < 0:
            break
        m3 = around(tab[mb, TAB_MARGIN], mk)
        tab[mb, TAB_COST, mk] = np.inf  # explored
        branch(g, t, mb)
        if explore(g, t, w, mk * step, step, m3, EXACT_TOL_RAD if found else FEASIBLE_TOL_RAD):
            found = True
    return found


@inline_ir
def solve_one(g, t, w, grid, grid_fine, tab, tab_fine, p, q_pref):  # pragma: no cover - jitted
    """The in-limit posture closest to ``q_pref`` with the hand on ``p``, if any.

    Parameters
    ----------
    g : ndarray, shape (NG,)
        :attr:`~nao_kin.ik_geometry.ArmGeometry.kernel_array`.
    t : ndarray, shape (NT,)
        Scratch for the target array (:mod:`nao_kin.ik_swivel`).
    w : ndarray, shape (NW,)
        The work array; written: the answer ``w[W_COST]`` (inf if none) and
        ``w[W_Q:W_Q + 4]``, up to :data:`FEASIBLE_TOL_RAD` outside the limits
        (clamp it).
    grid, grid_fine : ndarray, shape (2, K) and (2, K_fine)
        Cosines and sines of the swivel angles of the grid, and of the finer
        one searched when no grid posture is in limits.
    tab, tab_fine : ndarray, shape (n_branches, 6, K) and (n_branches, 6, K_fine)
        Scratch: their grid tables (see :func:`_fill_grid`).
    p : 3-tuple
        Target, torso frame (m).
    q_pref : ndarray, shape (4,)

    Returns
    -------
    bool
        Whether an in-limit posture reaches ``p``.
    """
    w[W_COST] = np.inf
    ok = swivel_frame(g, p, t)
    dx, dy, dz = p[0] - g[G_S], p[1] - g[G_S + 1], p[2] - g[G_S + 2]
    r = math.sqrt(dx * dx + dy * dy + dz * dz)
    if not ok or r < g[G_RMIN] - _RADIUS_MARGIN_M or r > g[G_RMAX] + _RADIUS_MARGIN_M:
        return False
    for j in range(4):
        t[T_QP + j] = q_pref[j]
    best_k, best_b = _fill_grid(g, t, w, grid, tab)
    step = 2.0 * math.pi / tab.shape[2]
    # the preferred posture's own elbow on the circle: q_pref itself when it reaches p
    # (tracking), whatever the grid sees
    phi_p = preferred_swivel(values(g, NG), values(t, NT))
    best_pb, c_p, m_p = -1, np.inf, np.nan
    for ib in range(tab.shape[0]):
        branch(g, t, ib)
        before = w[W_COST]
        cost, m = evaluate(g, t, w, phi_p, FEASIBLE_TOL_RAD)  # q_pref on a limit may round outside
        if w[W_COST] < before:
            best_pb, c_p, m_p = ib, cost, m
    # step 2 from the preferred posture's angle, else from the grid's best
    phi0, ib, c3, m3 = phi_p, best_pb, (np.nan, c_p, np.nan), (np.nan, m_p, np.nan)
    if ib < 0 and best_k >= 0:
        phi0, ib = best_k * step, best_b
        c3, m3 = around(tab[ib, TAB_COST], best_k), around(tab[ib, TAB_MARGIN], best_k)
    if ib >= 0:
        branch(g, t, ib)
        minimize_cost(g, t, w, phi0, step, c3, m3, EXACT_TOL_RAD)
    crossings = w[W_COST] == np.inf
    if crossings:
        # every arc is shorter than the grid step: a finer grid, its intervals that may hide one
        _fill_grid(g, t, w, grid_fine, tab_fine)
        tab = tab_fine
    return _explore_arcs(g, t, w, tab, crossings)


@inline_ir
def clamp_into(g, w, q_out):  # pragma: no cover - jitted
    """The answer in ``w``, clamped onto the limits, into ``q_out`` (4,)."""
    for j in range(4):
        q_out[j] = min(max(w[W_Q + j], g[G_LO + j]), g[G_HI + j])


def workspace(g: np.ndarray, grid: np.ndarray, grid_fine: np.ndarray) -> tuple:
    """Scratch arrays for :func:`solve_batch`: ``(tab, tab_fine, t, w)``."""
    nb = int(g[G_NS] * g[G_NE])
    return (np.empty((nb, 6, grid.shape[1])), np.empty((nb, 6, grid_fine.shape[1])),
            np.empty(NT), np.empty(NW))


@entry
def solve_batch(g, grid, grid_fine, tab, tab_fine, t, w, p, q_pref, n_radii, n_bisect, q_out,
                ok_out, radius_out):  # pragma: no cover - jitted
    """:func:`solve_one` for every row of ``p`` (n, 3) and ``q_pref`` (n, 4), or along its ray.

    The arguments up to ``w`` as :func:`solve_one` takes them (the scratch
    from :func:`workspace`). With ``n_radii == 0``, each target itself: writes
    ``ok_out`` (n,) and, where True, ``q_out`` (n, 4), clamped onto the
    limits. Otherwise (pointing, :mod:`nao_kin.pointing`) the reachable
    point of largest radius on each shoulder->target ray: ``n_radii`` radii
    from the outer workspace radius down to the inner one; the first
    reachable one and its outer neighbour bracket the largest reachable
    radius, refined by ``n_bisect`` bisections (each step an exact
    :func:`solve_one`). Writes ``q_out`` for the answer (the bracket's
    reachable end), ``radius_out`` (n,) its radius (m), and ``ok_out``:
    False where no radius of the ray is reachable or the target is at the
    shoulder centre. One kernel for both, so that :func:`solve_one` is
    compiled once.
    """
    ray = n_radii > 0
    r_in, r_out = g[G_RMIN], g[G_RMAX]
    for i in range(p.shape[0]):
        x = (p[i, 0], p[i, 1], p[i, 2])
        d = (x[0] - g[G_S], x[1] - g[G_S + 1], x[2] - g[G_S + 2])
        r = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        ok_out[i] = False
        if ray and r == 0.0:
            continue
        scanning, j, bisections = True, 0, n_bisect
        s = s_in = s_out = r_out
        while True:
            if ray:
                if scanning:
                    s = r_out - j * (r_out - r_in) / (n_radii - 1)
                elif bisections == 0 or s_out <= s_in:
                    break
                else:
                    bisections -= 1
                    s = 0.5 * (s_in + s_out)
                x = (g[G_S] + s * d[0] / r, g[G_S + 1] + s * d[1] / r, g[G_S + 2] + s * d[2] / r)
            ok = solve_one(g, t, w, grid, grid_fine, tab, tab_fine, x, q_pref[i])
            if ok:
                ok_out[i] = True
                clamp_into(g, w, q_out[i])
            if not ray:
                break
            if scanning and ok:
                s_in, scanning = s, False
            elif scanning:
                s_out, j = s, j + 1
                if j == n_radii:
                    break
            elif ok:
                s_in = s
            else:
                s_out = s
        radius_out[i] = s_in
