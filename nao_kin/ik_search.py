"""The search over the swivel circle, and along the pointing ray (numba kernels).

For each target the in-limit solutions form arcs of the swivel circle
(:mod:`nao_kin.ik_swivel`). :func:`solve_one` picks the one closest to the
preferred posture, ``min |q - q_pref|^2`` over the in-limit arcs:

1. a grid of ``K`` swivel angles, every allowed root branch, each posture
   exact; the in-limit ones are scored by ``|q - q_pref|^2``;
2. around the best sample (two grid steps wide): if a grid neighbour outside
   the limits has a lower cost, the minimum is on the arc's end, found by
   Illinois root finding on the signed margin to the limits (to 1e-13 rad,
   keeping the in-limit side); otherwise bounded Brent minimization of
   ``cost + penalty * violation``, which hands over to the same end search as
   soon as it meets a cheaper posture outside the limits;
3. when no grid sample is in limits every arc is shorter than the grid step
   (targets near the workspace boundary, postures on limits): Brent on the
   violation from its local minima, to 1e-7 rad, then golden sections to 1e-15,
   accepting postures within :data:`FEASIBLE_TOL_RAD` of the limits (clamped
   onto them), then step 2 there for an exactly in-limit one.

:func:`point_batch` walks the shoulder->target ray from the outer radius
inwards and bisects the last reachable radius.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin.ik_swivel import FASTMATH as _FAST
from nao_kin.ik_swivel import (
    distance2,
    inline,
    margin,
    posture,
    posture_at,
    preferred_swivel,
    swivel_frame,
)

#: Postures this far outside a limit (rad) count as in limits and are clamped onto it:
#: round-off, for a posture on a limit.
EXACT_TOL_RAD = 1e-12
#: The same where no swivel angle is found exactly in limits (the in-limit arc is a
#: point, step 3); the clamp then moves the hand by at most ~4e-11 m.
FEASIBLE_TOL_RAD = 1e-10
#: Weight of the limit violation beside the joint-space distance in step 2.
_PENALTY = 1e4
#: Objective of :func:`_refine`: penalized cost, or the violation alone.
MODE_COST, MODE_VIOL = 0, 1
#: Radius margin of the quick out-of-range test (m); only saves time.
_RADIUS_MARGIN_M = 1e-6
#: Violation below which a local minimum is refined to full precision (rad).
_NEAR_FEASIBLE_RAD = 1e-5
#: Swivel tolerance of step 2 (rad); the cost is flat to round-off within ~2e-8 rad.
_COST_XATOL_RAD = 1e-7
#: Swivel tolerance of an arc's end (rad).
_EDGE_XTOL_RAD = 1e-13
#: Step inwards from an arc's end to test whether the cost still falls there (rad).
_PROBE_RAD = 1e-6
#: Margin (rad, negated) within which a local maximum outside the limits is explored for
#: an arc the grid steps over: when an arc was found (only cheaper ones), and when not.
_EXPLORE_MARGIN_RAD, _HIDDEN_MARGIN_RAD = 0.2, 1.0
#: How many local maxima are explored at most, and in how many steps each (finer grid).
_N_EXPLORE, _N_SUB = 6, 16
#: How many local minima of the finer grid's violation are refined, below what violation (rad).
_N_SUB_MINIMA, _SUB_VIOLATION_RAD = 3, 0.05
#: Grid margins below this (rad, negated) mark swivel angles with no root.
_NO_ROOT_MARGIN = 5.0
_UNKNOWN3 = (np.nan, np.nan, np.nan)

_jit = numba.njit(cache=True, error_model="numpy", fastmath=_FAST)


@_jit
def _evaluate(phi, ctx, tol):  # pragma: no cover
    """The posture at swivel ``phi``: ``(cost, margin)``.

    ``ctx = (geo, circ, sign_s, sign_e, q_pref, q_tmp, best)``. Records in
    ``best`` the posture if it is the nearest to ``q_pref`` so far among those
    at most ``tol`` (rad) outside the limits.
    """
    geo, circ, sign_s, sign_e, q_pref, q_tmp, best = ctx
    vec, rot, lower, upper, _, _, _ = geo
    p, C, rho, u1, u2 = circ
    gap = posture_at(vec, rot, geo[6], p, C, rho, u1, u2, math.cos(phi), math.sin(phi),
                     sign_s, sign_e, q_tmp)
    m = margin(q_tmp, lower, upper, gap)
    cost = distance2(q_tmp, q_pref)
    if m >= -tol and cost < best[0]:
        best[0] = cost
        best[1:5] = q_tmp
    return cost, m


@inline
def _objective(mode, cost, m):  # pragma: no cover
    violation = max(-m, 0.0)
    return cost + _PENALTY * violation if mode == MODE_COST else violation


@_jit
def _refine(mode, lo, hi, f3, xatol, maxfun, ctx, tol,
            start=(np.nan, np.nan, np.nan)):  # pragma: no cover
    """Bounded Brent minimization (scipy's ``fminbound``) over swivel ``[lo, hi]``.

    The variable is the offset from the interval's middle, so ``xatol`` is
    absolute and can go down to ``1e-14``. ``f3`` holds the objective at
    ``lo``, the middle and ``hi`` when known (from the grid): if the middle
    is the lowest, the search starts from those three points with a
    parabolic step instead of golden sections. Unlike ``fminbound``, in
    :data:`MODE_COST` it stops as soon as the parabola's vertex is within
    ``xatol`` (the answer is the best posture seen, kept in ``best``, not a
    certified bracket; the violation's kinks need the full method). It also
    stops in :data:`MODE_VIOL` at the first posture within ``tol`` of the
    limits, and in :data:`MODE_COST` at the first posture outside the limits
    that is cheaper than the best in-limit one (``start``: the angle, cost and
    margin of that one when it is known beforehand, e.g. the grid's best).

    Returns
    -------
    t, f : float
        The lowest objective's swivel angle and value.
    edge : tuple of float
        ``(t_in, c_in, m_in, t_out, m_out)``: the swivel angle, cost and
        margin of the best in-limit posture (``start`` unless this search
        improved ``best``), and that cheaper angle outside the limits with its
        margin (NaN if none): the constrained minimum is then on an arc's end.
    """
    best = ctx[6]
    phi0, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    golden = 0.5 * (3.0 - math.sqrt(5.0))
    a, b = -half, half
    t_in, c_in, m_in = start
    t_out = m_out = np.nan
    if f3[1] <= f3[0] and f3[1] <= f3[2]:
        xf, fx = 0.0, f3[1]
        lo_first = f3[0] <= f3[2]
        nfc, fnfc = (a, f3[0]) if lo_first else (b, f3[2])
        fulc, ffulc = (b, f3[2]) if lo_first else (a, f3[0])
        rat = e = 2.0 * half
        x = xf
        known = True
    else:
        fulc = a + golden * (b - a)
        nfc = xf = x = fulc
        rat = e = 0.0
        fx = ffulc = fnfc = np.inf
        known = False
    for _ in range(maxfun):
        if not known:
            best_before = best[0]
            cost, m = _evaluate(phi0 + x, ctx, tol)
            fu = _objective(mode, cost, m)
            if best[0] < best_before:
                t_in, c_in, m_in = phi0 + x, cost, m
            if mode == MODE_VIOL and m >= -tol:
                xf, fx = x, fu
                break
            if mode == MODE_COST and m < -tol and cost < best[0]:
                t_out, m_out = phi0 + x, m
                break
            if fx == np.inf:
                fx = ffulc = fnfc = fu
            elif fu <= fx:
                if x >= xf:
                    a = xf
                else:
                    b = xf
                fulc, ffulc = nfc, fnfc
                nfc, fnfc = xf, fx
                xf, fx = x, fu
            else:
                if x < xf:
                    a = x
                else:
                    b = x
                if fu <= fnfc or nfc == xf:
                    fulc, ffulc = nfc, fnfc
                    nfc, fnfc = x, fu
                elif fu <= ffulc or fulc == xf or fulc == nfc:
                    fulc, ffulc = x, fu
        known = False
        xm = 0.5 * (a + b)
        tol1 = 1e-16 * abs(xf) + xatol / 3.0
        tol2 = 2.0 * tol1
        if abs(xf - xm) <= (tol2 - 0.5 * (b - a)):
            break
        use_golden = True
        if abs(e) > tol1:
            r = (xf - nfc) * (fx - ffulc)
            q = (xf - fulc) * (fx - fnfc)
            pp = (xf - fulc) * q - (xf - nfc) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                pp = -pp
            q = abs(q)
            if mode == MODE_COST and abs(pp) < tol1 * q:
                break  # the parabola's vertex is where we are: converged (smooth cost)
            r = e
            e = rat
            if abs(pp) < abs(0.5 * q * r) and q * (a - xf) < pp < q * (b - xf):
                use_golden = False
                rat = pp / q
                if (xf + rat - a) < tol2 or (b - xf - rat) < tol2:
                    rat = tol1 if xm >= xf else -tol1
        if use_golden:
            e = (a - xf) if xf >= xm else (b - xf)
            rat = golden * e
        step = max(abs(rat), tol1)
        x = xf + (step if rat >= 0.0 else -step)
    return phi0 + xf, fx, (t_in, c_in, m_in, t_out, m_out)


@_jit
def _to_edge(edge, ctx, tol):  # pragma: no cover
    """From an in-limit swivel angle to the arc's end, towards an angle outside the limits.

    ``edge = (t_in, c_in, m_in, t_out, m_out)`` with ``m_in >= 0 > m_out``
    (a NaN ``c_in`` or ``m_in`` is evaluated). Illinois (modified regula
    falsi) on the signed margin, to :data:`_EDGE_XTOL_RAD`; every in-limit
    posture met updates ``best``. Returns the in-limit end's angle and cost.
    """
    t_in, c_in, m_in, t_out, m_out = edge
    if m_in != m_in or c_in != c_in:
        c_in, m_in = _evaluate(t_in, ctx, tol)
    side = 0
    for _ in range(60):
        if abs(t_out - t_in) < _EDGE_XTOL_RAD or not m_in > 0.0 or not m_out < 0.0:
            break
        t = t_in + (t_out - t_in) * m_in / (m_in - m_out)
        c, m = _evaluate(t, ctx, tol)
        if m >= 0.0:
            t_in, c_in, m_in = t, c, m
            if side == 1:
                m_out *= 0.5
            side = 1
        else:
            t_out, m_out = t, m
            if side == -1:
                m_in *= 0.5
            side = -1
    return t_in, c_in


@_jit
def _settle_edge(edge, t_far, ctx, tol):  # pragma: no cover
    """Find the arc's end of ``edge``; if the cost still falls inwards, minimize up to ``t_far``."""
    t_e, c_e = _to_edge(edge, ctx, tol)
    inward = 1.0 if t_far > t_e else -1.0
    c_probe, _ = _evaluate(t_e + inward * _PROBE_RAD, ctx, tol)
    if c_probe < c_e:
        _refine(MODE_COST, min(t_e, t_far), max(t_e, t_far), _UNKNOWN3, _COST_XATOL_RAD, 40,
                ctx, tol)


@_jit
def _minimize_cost(phi0, half, c3, m3, ctx, tol):  # pragma: no cover
    """Step 2 on ``[phi0 - half, phi0 + half]``: the in-limit posture nearest ``q_pref``.

    ``c3``, ``m3``: cost and margin at ``phi0 - half, phi0, phi0 + half`` (NaN
    when unknown); the middle one is in limits when known. The answer goes
    into ``best`` (if it beats it).
    """
    side = 0
    if m3[0] < -tol and c3[0] < c3[1]:
        side = -1
    if m3[2] < -tol and c3[2] < c3[1] and (side == 0 or c3[2] < c3[0]):
        side = 1
    if side != 0:  # a cheaper grid neighbour outside the limits: the minimum is at the arc's end
        edge = (phi0, c3[1], m3[1], phi0 + side * half, m3[1 + side])
        _settle_edge(edge, phi0 - side * half, ctx, tol)
        return
    f3 = (_objective(MODE_COST, c3[0], m3[0]), _objective(MODE_COST, c3[1], m3[1]),
          _objective(MODE_COST, c3[2], m3[2]))
    _, _, edge = _refine(MODE_COST, phi0 - half, phi0 + half, f3, _COST_XATOL_RAD, 40, ctx, tol,
                         (phi0, c3[1], m3[1]))
    if edge[3] == edge[3] and edge[0] == edge[0]:
        _settle_edge(edge, 2.0 * edge[0] - edge[3], ctx, tol)


@inline
def _around(tab, ib, k):  # pragma: no cover
    """``tab[ib]`` at grid indices ``k - 1, k, k + 1`` (cyclic)."""
    K = tab.shape[1]
    return (tab[ib, (k - 1) % K], tab[ib, k], tab[ib, (k + 1) % K])


@_jit
def _golden_violation(lo, hi, ctx, tol):  # pragma: no cover
    """Golden-section search of the violation on ``[lo, hi]`` down to 1e-15 rad.

    For the kinked minimum of a point-like arc, where two joints' limits
    cross (slopes that can differ tenfold, which stalls parabolic steps).
    Stops at the first posture within ``tol`` of the limits. Returns ``(t, f)``.
    """
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1 = max(-_evaluate(x1, ctx, tol)[1], 0.0)
    f2 = max(-_evaluate(x2, ctx, tol)[1], 0.0)
    while hi - lo > 1e-15 and min(f1, f2) > tol:
        if f1 <= f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = max(-_evaluate(x1, ctx, tol)[1], 0.0)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = max(-_evaluate(x2, ctx, tol)[1], 0.0)
    return (x1, f1) if f1 <= f2 else (x2, f2)


@_jit
def _explore(phi0, half, m3, ctx, tol):  # pragma: no cover
    """Look for an arc shorter than the grid step near ``phi0`` (a local maximum of the margin).

    A finer grid of :data:`_N_SUB` steps over ``phi0 +/- half``, then Brent on
    the violation from its lowest local minima to 1e-7 rad, then golden sections to 1e-15 rad
    if it came within :data:`_NEAR_FEASIBLE_RAD`; accepts postures within
    ``tol`` of the limits. If one is found, step 2 there (exactly in limits).
    Returns whether one was found.
    """
    # a finer grid first: the violation need not be unimodal over two grid steps
    h = 2.0 * half / _N_SUB
    sub = np.empty(_N_SUB + 1)
    for j in range(_N_SUB + 1):
        if j == _N_SUB // 2 and m3[1] == m3[1]:  # the centre's margin, when known
            sub[j] = max(-m3[1], 0.0)
        else:
            sub[j] = max(-_evaluate(phi0 - half + j * h, ctx, tol)[1], 0.0)
    f = sub.min()
    for _ in range(_N_SUB_MINIMA):  # its local minima, lowest first
        if f <= tol:
            break
        j_min, f_min = -1, _SUB_VIOLATION_RAD
        for j in range(_N_SUB + 1):
            left = sub[j - 1] if j > 0 else np.inf
            right = sub[j + 1] if j < _N_SUB else np.inf
            if sub[j] < f_min and sub[j] <= left and sub[j] <= right:
                j_min, f_min = j, sub[j]
        if j_min < 0:
            break
        f3 = (sub[j_min - 1] if j_min > 0 else np.inf, f_min,
              sub[j_min + 1] if j_min < _N_SUB else np.inf)
        sub[j_min] = np.inf  # explored
        t = phi0 - half + j_min * h
        t, f, _ = _refine(MODE_VIOL, t - h, t + h, f3, 1e-7, 80, ctx, tol)
        if f > tol and f <= _NEAR_FEASIBLE_RAD:
            t, f = _golden_violation(t - 1e-6, t + 1e-6, ctx, tol)
    if f > tol:
        return False
    return _settle_point(phi0, half, ctx, tol)


@_jit
def _settle_point(phi0, half, ctx, tol=FEASIBLE_TOL_RAD):  # pragma: no cover
    """After an in-limit posture (within ``tol``) was found near ``phi0``: step 2 there.

    Prefers a posture exactly in limits (step 2 with :data:`EXACT_TOL_RAD`);
    keeps the one found when there is none (the arc is a point) or, when
    ``tol`` is exact already, when it is cheaper. Returns True.
    """
    best = ctx[6]
    kept = best.copy()
    best[0] = np.inf
    _minimize_cost(phi0, half, _UNKNOWN3, _UNKNOWN3, ctx, EXACT_TOL_RAD)
    if best[0] == np.inf or (tol <= EXACT_TOL_RAD and best[0] > kept[0]):
        best[:] = kept  # nothing (better) exactly in limits here: keep what we had
    return True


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
        m3 = _around(margin_tab, mb, mk)
        cost_tab[mb, mk] = np.inf  # explored
        ctx = (geo, circ, signs_s[mb // ne], signs_e[mb % ne], q_pref, q_tmp, best)
        if _explore(mk * step, step, m3, ctx, EXACT_TOL_RAD if found else FEASIBLE_TOL_RAD):
            found = True
    return found


@inline
def _inside(q, j, side, lower, upper):  # pragma: no cover
    """Signed distance of joint ``j`` inside its lower (``side`` 0) or upper (1) limit."""
    return q[j] - lower[j] if side == 0 else upper[j] - q[j]


@_jit
def _crossing(ctx, j, side, t_a, g_a, t_b, g_b, tol):  # pragma: no cover
    """Illinois on joint ``j`` meeting its limit between ``t_a`` and ``t_b``.

    ``g_a``, ``g_b``: :func:`_inside` there, of opposite signs.

    To 1e-15 rad; every posture met within ``tol`` of all limits updates
    ``best``. Returns whether one did.
    """
    geo, q_tmp = ctx[0], ctx[5]
    lower, upper = geo[2], geo[3]
    side_kept = 0
    for _ in range(60):
        if abs(t_b - t_a) < 1e-15:
            break
        t = t_a + (t_b - t_a) * g_a / (g_a - g_b)
        _, m = _evaluate(t, ctx, tol)
        if m >= -tol:
            return True
        g = _inside(q_tmp, j, side, lower, upper)
        if (g > 0.0) == (g_a > 0.0):
            t_a, g_a = t, g
            if side_kept == 1:
                g_b *= 0.5
            side_kept = 1
        else:
            t_b, g_b = t, g
            if side_kept == -1:
                g_a *= 0.5
            side_kept = -1
    return False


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
                    g_a = _inside(qa, j, side, lower, upper)
                    g_b = _inside(qb, j, side, lower, upper)
                    if (g_a > 0.0) == (g_b > 0.0) or abs(qb[j] - qa[j]) > math.pi:
                        continue
                    hopeless = False
                    for i in range(4):
                        reach = 2.0 * abs(qb[i] - qa[i])
                        for side_i in range(2):
                            if i != j or side_i != side:
                                a_i = _inside(qa, i, side_i, lower, upper)
                                b_i = _inside(qb, i, side_i, lower, upper)
                                hopeless = hopeless or max(a_i, b_i) < -reach
                    if not hopeless and _crossing(ctx, j, side, k * step, g_a, (k + 1) * step,
                                                  g_b, FEASIBLE_TOL_RAD):
                        return _settle_point(k * step, step, ctx)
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
        _minimize_cost(phi_p, step, (np.nan, c_p, np.nan), (np.nan, m_p, np.nan), ctx,
                       EXACT_TOL_RAD)
    elif best_k >= 0:
        ctx = (geo, circ, signs_s[best_b // ne], signs_e[best_b % ne], q_pref, q_tmp, best)
        _minimize_cost(best_k * step, step, _around(tabs[0], best_b, best_k),
                       _around(tabs[1], best_b, best_k), ctx, EXACT_TOL_RAD)
    if best[0] < np.inf:
        return _explore_maxima(geo, circ, signs_s, signs_e, q_pref, tabs, q_tmp, best)
    # every arc is shorter than the grid step: a finer grid, then its intervals that may hide one
    tabs = (scratch[3], scratch[4], scratch[5])
    _fill_grid(geo, circ, signs_s, signs_e, grids[1], q_pref, tabs, q_tmp, best)
    return _explore_crossings(geo, circ, signs_s, signs_e, q_pref, tabs, q_tmp, best)


@_jit
def _clamp_into(best, lower, upper, q_out):  # pragma: no cover
    for j in range(4):
        q_out[j] = min(max(best[1 + j], lower[j]), upper[j])


@_jit
def _workspace(signs_s, signs_e, grids):  # pragma: no cover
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
    scratch, q_tmp, best = _workspace(signs_s, signs_e, grids)
    for i in range(p.shape[0]):
        target = (p[i, 0], p[i, 1], p[i, 2])
        ok = solve_one(geo, signs_s, signs_e, grids, target, q_pref[i], scratch, q_tmp, best)
        ok_out[i] = ok
        if ok:
            _clamp_into(best, geo[2], geo[3], q_out[i])


@_jit
def _solve_on_ray(args, d, r, s, q_pref, work):  # pragma: no cover
    """:func:`solve_one` at radius ``s`` on the ray along ``d`` (length ``r``) from the shoulder."""
    geo, signs_s, signs_e, grids = args
    vec = geo[0]
    x = (vec[0][0] + s * d[0] / r, vec[0][1] + s * d[1] / r, vec[0][2] + s * d[2] / r)
    return solve_one(geo, signs_s, signs_e, grids, x, q_pref, work[0], work[1], work[2])


@_jit
def point_batch(args, p, q_pref, n_radii, n_bisect, q_out, ok_out, radius_out):  # pragma: no cover
    """The reachable point of largest radius on each shoulder->target ray.

    Radii from the outer workspace radius down to the inner one, ``n_radii``
    of them; the first reachable one and its outer neighbour bracket the
    largest reachable radius, refined by ``n_bisect`` bisections (each step
    an exact :func:`solve_one`). Writes ``q_out`` (n, 4) for the answer (the
    bracket's reachable end), ``radius_out`` (n,) its radius (m), and
    ``ok_out`` (n,): False where no radius of the ray is reachable or the
    target is at the shoulder centre.
    """
    geo = args[0]
    vec, r_range = geo[0], geo[5]
    work = _workspace(args[1], args[2], args[3])
    best = work[2]
    kept = np.empty(5)
    for i in range(p.shape[0]):
        d = (p[i, 0] - vec[0][0], p[i, 1] - vec[0][1], p[i, 2] - vec[0][2])
        r = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        ok_out[i] = False
        if r == 0.0:
            continue
        s_in = s_out = r_range[1]
        for j in range(n_radii):
            s = r_range[1] - j * (r_range[1] - r_range[0]) / (n_radii - 1)
            if _solve_on_ray(args, d, r, s, q_pref[i], work):
                ok_out[i] = True
                s_in = s
                kept[:] = best
                break
            s_out = s
        if not ok_out[i]:
            continue
        for _ in range(n_bisect):
            if s_out <= s_in:
                break
            s = 0.5 * (s_in + s_out)
            if _solve_on_ray(args, d, r, s, q_pref[i], work):
                s_in = s
                kept[:] = best
            else:
                s_out = s
        radius_out[i] = s_in
        _clamp_into(kept, geo[2], geo[3], q_out[i])
