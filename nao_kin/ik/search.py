"""The search over a target's swivel circle for the nearest in-limit posture (numba).

For each target the in-limit solutions form arcs of the swivel circle
(:mod:`nao_kin.ik.swivel`). :func:`solve_batch` picks, for each target, the
one closest to the preferred posture, ``min |q - q_pref|^2`` over the
in-limit arcs:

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
   (:func:`nao_kin.ik.refine.minimize_cost`); then the local maxima of the
   margin just outside the limits that are cheaper are explored for arcs
   shorter than the grid step (:func:`~nao_kin.ik.grid.next_maximum`,
   :func:`nao_kin.ik.refine.explore`);
3. when no grid posture is in limits, every arc is shorter than the grid step
   (targets on the workspace's boundary, e.g. made by postures with two or
   three joints on limits, where the arc is one point): a finer grid, then
   every crossing of a joint with a limit between two of its samples
   (:func:`_explore_crossings`) and the margin's local maxima, accepting
   postures within :data:`~nao_kin.ik.refine.FEASIBLE_TOL_RAD` of the limits
   (clamped onto them).

The local searches are in :mod:`nao_kin.ik.refine`; :func:`solve_batch` also
follows pointing rays (:mod:`nao_kin.ik.pointing`). How the kernels are compiled:
:mod:`nao_kin.ik.jit`.
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin.ik.geometry import (
    G_HI,
    G_LO,
    G_NE,
    G_NS,
    G_RMAX,
    G_RMIN,
    G_S,
    NG,
)
from nao_kin.ik.grid import (
    NO_ROOT_MARGIN,
    TAB_COST,
    TAB_MARGIN,
    TAB_Q,
    branch,
    fill_grid,
    next_maximum,
)
from nao_kin.ik.jit import entry, inline, inline_ir, values
from nao_kin.ik.outer import outer_sphere
from nao_kin.ik.refine import (
    EXACT_TOL_RAD,
    FEASIBLE_TOL_RAD,
    NW,
    W_COST,
    W_Q,
    W_TMP,
    around,
    evaluate,
    explore,
    illinois,
    minimize_cost,
    settle_point,
)
from nao_kin.ik.swivel import (
    NT,
    T_QP,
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
@inline
def _inside(qj, j, side, g):  # pragma: no cover - jitted
    """Signed distance of joint ``j`` at ``qj`` inside its lower (``side`` 0) or upper (1) limit."""
    return qj - g[G_LO + j] if side == 0 else g[G_HI + j] - qj


@inline_ir
def _crossing(g, t, w, j, side, t_a, g_a, t_b, g_b, tol):  # pragma: no cover - jitted
    """Illinois on joint ``j`` meeting its limit between ``t_a`` and ``t_b``.

    ``g_a``, ``g_b``: :func:`_inside` there, of opposite signs.

    To 1e-15 rad; every posture met within ``tol`` of all limits may become
    the answer. Returns whether one did.
    """
    replaced = np.int64(0)
    for _ in range(60):
        if abs(t_b - t_a) < 1e-15:
            break
        phi = t_a + (t_b - t_a) * g_a / (g_a - g_b)
        _, m = evaluate(g, t, w, phi, tol)
        if m >= -tol:
            return True
        g_phi = _inside(w[W_TMP + j], j, side, g)
        t_a, g_a, t_b, g_b, replaced = illinois(t_a, g_a, t_b, g_b, phi, g_phi, replaced)
    return False


@inline_ir
def _explore_crossings(g, t, w, tab):  # pragma: no cover - jitted
    """Step 3 when no grid posture is in limits: where the joints meet their limits.

    An in-limit arc ends where a joint meets a limit, so an arc shorter than
    the fine grid's step (a point, at a corner of the workspace) lies on
    such a crossing: a sign change of ``q_j - limit`` between two fine-grid
    postures, refined by :func:`_crossing`. Crossings where
    another joint is further outside its limits than it moves across the
    interval (twice over) cannot be in limits and are skipped. Answers within
    :data:`FEASIBLE_TOL_RAD`; returns whether there is one (if not, limits
    may still be touched without crossing, e.g. on the workspace's outer
    sphere: the margin's local maxima).
    """
    nb, K = tab.shape[0], tab.shape[2]
    step = 2.0 * math.pi / K
    for ib in range(nb):
        branch(g, t, ib)
        for k in range(K):
            k1 = (k + 1) % K
            if min(tab[ib, TAB_MARGIN, k], tab[ib, TAB_MARGIN, k1]) < -NO_ROOT_MARGIN:
                continue
            for j in range(4):
                qa, qb = tab[ib, TAB_Q + j, k], tab[ib, TAB_Q + j, k1]
                for side in range(2):
                    g_a, g_b = _inside(qa, j, side, g), _inside(qb, j, side, g)
                    if (g_a > 0.0) == (g_b > 0.0) or abs(qb - qa) > math.pi:
                        continue
                    hopeless = False
                    for i in range(4):
                        qa_i, qb_i = tab[ib, TAB_Q + i, k], tab[ib, TAB_Q + i, k1]
                        reach = 2.0 * abs(qb_i - qa_i)
                        for side_i in range(2):
                            if i != j or side_i != side:
                                a_i, b_i = _inside(qa_i, i, side_i, g), _inside(qb_i, i, side_i, g)
                                hopeless = hopeless or max(a_i, b_i) < -reach
                    if not hopeless and _crossing(g, t, w, j, side, k * step, g_a, (k + 1) * step,
                                                 g_b, FEASIBLE_TOL_RAD):
                        return settle_point(g, t, w, k * step, step, FEASIBLE_TOL_RAD)
    return False


@inline_ir
def _on_circle(g, t, p):  # pragma: no cover - jitted
    """The elbow circle of target ``p`` into ``t``; whether ``p`` is within the radius range."""
    ok = swivel_frame(g, p, t)
    dx, dy, dz = p[0] - g[G_S], p[1] - g[G_S + 1], p[2] - g[G_S + 2]
    r = math.sqrt(dx * dx + dy * dy + dz * dz)
    return ok and g[G_RMIN] - _RADIUS_MARGIN_M <= r <= g[G_RMAX] + _RADIUS_MARGIN_M


@inline_ir
def _grid_steps(g, t, w, grid, grid_fine, tab, tab_fine):  # pragma: no cover - jitted
    """Steps 1 and 2 on the grid, or, when no posture of it is in limits, step 1 on the finer one.

    The answer goes into ``w``. Returns whether the finer grid was filled.
    """
    step = 2.0 * math.pi / tab.shape[2]
    # the preferred posture's own elbow on the circle: q_pref itself when it reaches p
    # (tracking), whatever the grid sees
    phi_p = preferred_swivel(values(g, NG), values(t, NT))
    crossings = False
    while True:
        best_k, best_b = fill_grid(g, t, w, grid, tab)
        if crossings:
            return True
        best_pb, c_p, m_p = np.int64(-1), np.inf, np.nan
        for ib in range(tab.shape[0]):
            branch(g, t, ib)
            before = w[W_COST]
            cost, m = evaluate(g, t, w, phi_p, FEASIBLE_TOL_RAD)  # q_pref on a limit: may round out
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
        if w[W_COST] < np.inf:
            return False
        # every arc is shorter than the grid step: a finer grid, its intervals that may hide one
        grid, tab, crossings = grid_fine, tab_fine, True


@inline
def clamp_into(g, w, q_out):  # pragma: no cover - jitted
    """The answer in ``w``, clamped onto the limits, into ``q_out`` (4,)."""
    for j in range(4):
        q_out[j] = min(max(w[W_Q + j], g[G_LO + j]), g[G_HI + j])


def workspace(g: np.ndarray, grid: np.ndarray, grid_fine: np.ndarray) -> tuple:
    """Scratch arrays for :func:`solve_batch`: ``(tab, tab_fine, t, w)``.

    ``w`` starts as NaN, not as whatever memory ``np.empty`` hands out: an
    answer read before any was kept would then be the same in every process.
    """
    nb = int(g[G_NS] * g[G_NE])
    return (np.empty((nb, 6, grid.shape[1])), np.empty((nb, 6, grid_fine.shape[1])),
            np.empty(NT), np.full(NW, np.nan))


@entry
def solve_batch(g, grid, grid_fine, tab, tab_fine, t, w, p, q_pref, n_radii, n_bisect,
                closed_form, track, start, q_out, found_out,
                radius_out):  # pragma: no cover - jitted
    """The search for every row of ``p`` (n, 3) and ``q_pref`` (n, 4), then along its ray.

    Parameters
    ----------
    g : ndarray, shape (NG,)
        :attr:`~nao_kin.ik.geometry.ArmGeometry.kernel_array`.
    grid, grid_fine : ndarray, shape (2, K) and (2, K_fine)
        Cosines and sines of the swivel angles of the grid, and of the finer
        one searched when no grid posture is in limits.
    tab, tab_fine, t, w : ndarray
        Scratch (:func:`workspace`): the grid tables (see :func:`_fill_grid`),
        the target and the work arrays.
    p : ndarray, shape (n, 3), m
    q_pref : ndarray, shape (n, 4), rad
        Preferred postures; with ``track``, row ``i + 1`` is overwritten by
        the answer of row ``i``.
    n_radii, n_bisect : int
        0, 0: each target itself. Else (pointing, :mod:`nao_kin.ik.pointing`)
        each target, and where it is missed the reachable point of largest
        radius on its shoulder->target ray: ``n_radii`` radii from the outer
        workspace radius down to the inner one; the first reachable one and
        its outer neighbour bracket the largest reachable radius, refined by
        ``n_bisect`` bisections.
    closed_form : bool
        Pointing: the ray's point on the outer sphere in closed form
        (:func:`nao_kin.ik.outer.outer_sphere`); where it is out of the
        limits the row is left to the caller (``found_out`` 3: the elbow's
        search, :func:`nao_kin.ik.farthest.farthest_batch`, a kernel of its
        own, compiled only when needed). False: the exact search along the
        ray (the reference, and the fallback).
    track : bool
        Tracking: each row prefers the previous row's answer, and the batch
        stops at the first row where nothing is found or that is left to the
        caller (who answers it, then goes on from the next row).
    start : int
        The first row solved.
    q_out : ndarray, shape (n, 4), rad
        Written where ``found_out > 0``: the answer, clamped onto the limits.
    found_out : ndarray of int8, shape (n,)
        Written: 1 where the target is reached, 2 where a point of its ray is
        (never for a ray from the shoulder centre), 3 where the row is left
        to the caller (``closed_form``), 0 where nothing is found.
    radius_out : ndarray, shape (n,), m
        Written: the answer's distance from the shoulder centre, for rays.

    Returns
    -------
    int
        With ``track``, the first row (from ``start``) where nothing was
        found or that is left to the caller, or ``n``; else ``n``.

    Notes
    -----
    The search for one point (the module's steps) is written out here, not
    called: numba compiles every kernel into each kernel that calls it again,
    and inlining a large function copies its IR at a cost that grows with the
    square of its size, so the few large pieces are called once from here.
    Every search is a function of its point and preferred posture alone, so
    a row's answer does not depend on the rows solved before it in the batch.
    """
    r_in, r_out = g[G_RMIN], g[G_RMAX]
    n = p.shape[0]
    for i in range(start, n):
        x0 = (p[i, 0], p[i, 1], p[i, 2])
        d = (x0[0] - g[G_S], x0[1] - g[G_S + 1], x0[2] - g[G_S + 2])
        r = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        found_out[i] = 0
        radius_out[i] = r
        for j in range(4):
            t[T_QP + j] = q_pref[i, j]
        for attempt in range(2 if n_radii > 0 else 1):
            ray = attempt == 1
            if found_out[i] > 0 or (ray and r == 0.0):
                break
            if ray and closed_form:
                unit = (d[0] / r, d[1] / r, d[2] / r)
                if outer_sphere(g, unit, q_pref[i], q_out[i]):
                    found_out[i], radius_out[i] = 2, r_out
                    break
                found_out[i] = 3
                break
            x = x0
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
                    x = (g[G_S] + s * d[0] / r, g[G_S + 1] + s * d[1] / r,
                         g[G_S + 2] + s * d[2] / r)
                # the search for x: steps 1 and 2, then step 3 (see the module's docstring)
                w[W_COST] = np.inf
                ok = _on_circle(g, t, x)
                if ok:
                    crossings = _grid_steps(g, t, w, grid, grid_fine, tab, tab_fine)
                    tab_x = tab_fine if crossings else tab
                    ok = crossings and _explore_crossings(g, t, w, tab_x)
                    if not ok:  # arcs the grid steps over, at the margin's local maxima
                        step = 2.0 * math.pi / tab_x.shape[2]
                        ok = w[W_COST] < np.inf
                        for _ in range(_N_EXPLORE):
                            bound = -(_EXPLORE_MARGIN_RAD if ok else _HIDDEN_MARGIN_RAD)
                            mk, mb = next_maximum(tab_x, w[W_COST], bound)
                            if mk < 0:
                                break
                            m3 = around(tab_x[mb, TAB_MARGIN], mk)
                            tab_x[mb, TAB_COST, mk] = np.inf  # explored
                            branch(g, t, mb)
                            tol = EXACT_TOL_RAD if ok else FEASIBLE_TOL_RAD
                            ok = explore(g, t, w, mk * step, step, m3, tol) or ok
                if ok:
                    found_out[i] = 2 if ray else 1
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
            if ray and found_out[i] > 0:
                radius_out[i] = s_in
        if track:
            if found_out[i] == 0 or found_out[i] == 3:
                return i
            if i + 1 < n:
                for j in range(4):
                    q_pref[i + 1, j] = q_out[i, j]
    return n
