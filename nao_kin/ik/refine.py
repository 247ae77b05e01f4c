"""Local searches on one target's swivel circle (numba kernels).

The pieces :mod:`nao_kin.ik.search` assembles: every swivel angle evaluated
is an exact posture (:mod:`nao_kin.ik.swivel`), and every posture within the
tolerance of the limits that is nearer ``q_pref`` than the best so far is kept
in the work array (``w[W_COST]``, ``w[W_Q:W_Q + 4]``). The searches only decide
where to look:

- :func:`refine`: bounded Brent minimization of the joint-space distance
  with a penalty for the limits, or of the violation alone;
- :func:`_to_edge`: Illinois root finding of an arc's end on the signed margin
  to the limits;
- :func:`minimize_cost`: the nearest in-limit posture near a grid sample
  (Brent, handing over to the arc's end when a cheaper posture lies outside);
- :func:`explore`: an arc shorter than the grid step near a grid sample
  (a finer grid, Brent and golden sections on the violation), then step 2
  there (:func:`settle_point`).

Every kernel takes ``(g, t, w)``: the geometry array
(:attr:`~nao_kin.ik.geometry.ArmGeometry.kernel_array`), the target array
(:mod:`nao_kin.ik.swivel`'s ``T_*`` offsets: the swivel circle, the
preference, the root branches searched) and the work array (``W_*``
offsets: the answer and scratch), all float64: one type each, so every kernel
compiles once.
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin.ik.geometry import NG
from nao_kin.ik.jit import inline, inline_ir, kernel, values
from nao_kin.ik.swivel import NT, T_SE, T_SS, distance2, margin, posture

#: Postures this far outside a limit (rad) count as in limits and are clamped onto it:
#: round-off, for a posture on a limit.
EXACT_TOL_RAD = 1e-12
#: The same where no swivel angle is found exactly in limits (the in-limit arc is a
#: point); the clamp then moves the hand by at most ~4e-11 m.
FEASIBLE_TOL_RAD = 1e-10
#: Weight of the limit violation beside the joint-space distance in :func:`refine`.
_PENALTY = 1e4
#: Objective of :func:`refine`: penalized cost, or the violation alone (floats: an int
#: constant argument would compile a kernel once per value).
MODE_COST, MODE_VIOL = 0.0, 1.0
#: Evaluation budget of :func:`refine` in each mode.
_MAXFUN_COST, _MAXFUN_VIOL = 40, 80
#: Violation below which a local minimum is refined to full precision (rad).
_NEAR_FEASIBLE_RAD = 1e-5
#: Swivel tolerance of :func:`refine` (rad); the cost is flat to round-off within
#: ~2e-8 rad.
_XATOL_RAD = 1e-7
#: Swivel tolerance of an arc's end (rad).
_EDGE_XTOL_RAD = 1e-13
#: Step inwards from an arc's end to test whether the cost still falls there (rad).
_PROBE_RAD = 1e-6
#: Steps of :func:`explore`'s finer grid.
_N_SUB = 16
#: How many local minima of that grid's violation are refined, below what violation (rad).
_N_SUB_MINIMA, _SUB_VIOLATION_RAD = 3, 0.05
#: Unknown objective values (no grid values to start from).
UNKNOWN3 = (np.nan, np.nan, np.nan)

#: Offsets in the work array: the answer ``[cost, q1, q2, q3, q4]``, the last posture
#: evaluated, a saved answer, :func:`explore`'s finer grid; ``NW`` entries.
W_COST, W_Q, W_TMP, W_KEPT, W_SUB = 0, 1, 5, 9, 14
NW = W_SUB + _N_SUB + 1


@inline
def keep(w, cost, q):  # pragma: no cover - jitted
    """Make the posture ``q`` (4-tuple) of cost ``cost`` the answer in ``w``."""
    w[W_COST] = cost
    w[W_Q], w[W_Q + 1], w[W_Q + 2], w[W_Q + 3] = q


@inline_ir
def save_answer(w, src, dst):  # pragma: no cover - jitted
    """Copy the 5 entries ``w[src:src + 5]`` (an answer) to ``w[dst:dst + 5]``."""
    for j in range(5):
        w[dst + j] = w[src + j]


@kernel
def evaluate(g, t, w, phi, tol):  # pragma: no cover - jitted
    """The posture at swivel ``phi`` (into ``w[W_TMP:W_TMP + 4]``): ``(cost, margin)``.

    Makes it the answer if it is the nearest to the preferred posture so far
    among those at most ``tol`` (rad) outside the limits.
    """
    gv, tv = values(g, NG), values(t, NT)
    q, gap = posture(gv, tv, math.cos(phi), math.sin(phi), tv[T_SS], tv[T_SE])
    w[W_TMP], w[W_TMP + 1], w[W_TMP + 2], w[W_TMP + 3] = q
    m = margin(q, gv, gap)
    cost = distance2(q, tv)
    if m >= -tol and cost < w[W_COST]:
        keep(w, cost, q)
    return cost, m


@inline
def _objective(mode, cost, m):  # pragma: no cover - jitted
    violation = max(-m, 0.0)
    return cost + _PENALTY * violation if mode == MODE_COST else violation


@kernel
def refine(g, t, w, mode, lo, hi, f3, tol, start):  # pragma: no cover - jitted
    """Bounded Brent minimization (scipy's ``fminbound``) over swivel ``[lo, hi]``.

    The variable is the offset from the interval's middle, so the tolerance
    (:data:`_XATOL_RAD`) is absolute. ``f3`` holds the objective at ``lo``,
    the middle and ``hi`` when known (from the grid; else NaN): if the middle
    is the lowest, the search starts from those three points with a
    parabolic step instead of golden sections. Unlike ``fminbound``, in
    :data:`MODE_COST` it stops as soon as the parabola's vertex is within
    the tolerance (the answer is the best posture seen, kept in ``w``, not a
    certified bracket; the violation's kinks need the full method). It also
    stops in :data:`MODE_VIOL` at the first posture within ``tol`` of the
    limits, and in :data:`MODE_COST` at the first posture outside the limits
    that is cheaper than the best in-limit one (``start``: the angle, cost and
    margin of that one when it is known beforehand, e.g. the grid's best;
    else NaN).

    Returns
    -------
    tuple of float
        ``(t, f, t_in, c_in, m_in, t_out, m_out)``: the lowest objective's
        swivel angle and value; the swivel angle, cost and margin of the best
        in-limit posture (``start`` unless this search improved the answer),
        and that cheaper angle outside the limits with its margin (NaN if
        none): the constrained minimum is then on an arc's end.
    """
    maxfun = _MAXFUN_COST if mode == MODE_COST else _MAXFUN_VIOL
    xatol = _XATOL_RAD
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
            best_before = w[W_COST]
            cost, m = evaluate(g, t, w, phi0 + x, tol)
            fu = _objective(mode, cost, m)
            if w[W_COST] < best_before:
                t_in, c_in, m_in = phi0 + x, cost, m
            if mode == MODE_VIOL and m >= -tol:
                xf, fx = x, fu
                break
            if mode == MODE_COST and m < -tol and cost < w[W_COST]:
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
    return phi0 + xf, fx, t_in, c_in, m_in, t_out, m_out


@inline_ir
def _to_edge(g, t, w, edge, tol):  # pragma: no cover - jitted
    """From an in-limit swivel angle to the arc's end, towards an angle outside the limits.

    ``edge = (t_in, c_in, m_in, t_out, m_out)`` with ``m_in >= 0 > m_out``
    (a NaN ``c_in`` or ``m_in`` is evaluated). Illinois (modified regula
    falsi) on the signed margin, to :data:`_EDGE_XTOL_RAD`; every in-limit
    posture met may become the answer. Returns the in-limit end's angle and cost.
    """
    t_in, c_in, m_in, t_out, m_out = edge
    if m_in != m_in or c_in != c_in:
        c_in, m_in = evaluate(g, t, w, t_in, tol)
    side = np.int64(0)  # not a literal: one compilation of illinois
    for _ in range(60):
        if abs(t_out - t_in) < _EDGE_XTOL_RAD or not m_in > 0.0 or not m_out < 0.0:
            break
        phi = t_in + (t_out - t_in) * m_in / (m_in - m_out)
        c, m = evaluate(g, t, w, phi, tol)
        t_in, m_in, t_out, m_out, side = illinois(t_in, m_in, t_out, m_out, phi, m, side)
        if t_in == phi:
            c_in = c
    return t_in, c_in


@inline
def illinois(t_a, g_a, t_b, g_b, t, g, side):  # pragma: no cover - jitted
    """One Illinois update of the bracket ``(t_a, g_a), (t_b, g_b)`` by the point ``(t, g)``.

    The new point replaces the end whose ``g`` has its sign; the other end's
    ``g`` is halved when the same end was replaced last time (``side``).
    Returns the bracket and the side replaced (1: ``a``, -1: ``b``).
    """
    if (g >= 0.0) == (g_a >= 0.0):
        return t, g, t_b, g_b * (0.5 if side == 1 else 1.0), 1
    return t_a, g_a * (0.5 if side == -1 else 1.0), t, g, -1


@kernel
def minimize_cost(g, t, w, phi0, half, c3, m3, tol):  # pragma: no cover - jitted
    """Step 2 on ``[phi0 - half, phi0 + half]``: the in-limit posture nearest ``q_pref``.

    ``c3``, ``m3``: cost and margin at ``phi0 - half, phi0, phi0 + half`` (NaN
    when unknown); the middle one is in limits when known. The answer goes
    into ``w`` (if it beats it). When the minimum lies on an arc's end (a
    cheaper grid neighbour, or a cheaper posture met, outside the limits),
    the end is found (:func:`_to_edge`); if the cost still falls inwards
    from it, Brent again between the end and the far side.
    """
    side = 0
    if m3[0] < -tol and c3[0] < c3[1]:
        side = -1
    if m3[2] < -tol and c3[2] < c3[1] and (side == 0 or c3[2] < c3[0]):
        side = 1
    if side != 0:  # a cheaper grid neighbour outside the limits: the minimum is at the arc's end
        edge = (phi0, c3[1], m3[1], phi0 + side * half, m3[1 + side])
        t_far = phi0 - side * half
    else:
        f3 = (_objective(MODE_COST, c3[0], m3[0]), _objective(MODE_COST, c3[1], m3[1]),
              _objective(MODE_COST, c3[2], m3[2]))
        edge = refine(g, t, w, MODE_COST, phi0 - half, phi0 + half, f3, tol,
                      (phi0, c3[1], m3[1]))[2:]
        if not (edge[3] == edge[3] and edge[0] == edge[0]):
            return
        t_far = 2.0 * edge[0] - edge[3]
    t_e, c_e = _to_edge(g, t, w, edge, tol)
    inward = 1.0 if t_far > t_e else -1.0
    c_probe, _ = evaluate(g, t, w, t_e + inward * _PROBE_RAD, tol)
    if c_probe < c_e:
        refine(g, t, w, MODE_COST, min(t_e, t_far), max(t_e, t_far), UNKNOWN3, tol, UNKNOWN3)


@inline
def around(row, k):  # pragma: no cover - jitted
    """``row`` (a grid table's row) at indices ``k - 1, k, k + 1`` (cyclic)."""
    K = row.shape[0]
    return (row[(k - 1) % K], row[k], row[(k + 1) % K])


@inline_ir
def _golden_violation(g, t, w, lo, hi, tol):  # pragma: no cover - jitted
    """Golden-section search of the violation on ``[lo, hi]`` down to 1e-15 rad.

    For the kinked minimum of a point-like arc, where two joints' limits
    cross (slopes that can differ tenfold, which stalls parabolic steps).
    Stops at the first posture within ``tol`` of the limits. Returns ``(t, f)``.
    """
    r = 0.5 * (math.sqrt(5.0) - 1.0)
    x1, x2 = hi - r * (hi - lo), lo + r * (hi - lo)
    f1 = max(-evaluate(g, t, w, x1, tol)[1], 0.0)
    f2 = max(-evaluate(g, t, w, x2, tol)[1], 0.0)
    while hi - lo > 1e-15 and min(f1, f2) > tol:
        if f1 <= f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - r * (hi - lo)
            f1 = max(-evaluate(g, t, w, x1, tol)[1], 0.0)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + r * (hi - lo)
            f2 = max(-evaluate(g, t, w, x2, tol)[1], 0.0)
    return (x1, f1) if f1 <= f2 else (x2, f2)


@inline_ir
def explore(g, t, w, phi0, half, m3, tol):  # pragma: no cover - jitted
    """Look for an arc shorter than the grid step near ``phi0`` (a local maximum of the margin).

    A finer grid of :data:`_N_SUB` steps over ``phi0 +/- half``, then Brent on
    the violation from its lowest local minima to 1e-7 rad, then golden sections to 1e-15 rad
    if it came within :data:`_NEAR_FEASIBLE_RAD`; accepts postures within
    ``tol`` of the limits. If one is found, step 2 there (exactly in limits).
    Returns whether one was found.
    """
    # a finer grid first: the violation need not be unimodal over two grid steps
    h = 2.0 * half / _N_SUB
    f = np.inf
    for j in range(_N_SUB + 1):
        if j == _N_SUB // 2 and m3[1] == m3[1] and m3[1] < -tol:  # the centre's, when known
            v = -m3[1]  # (and outside: one within tol is evaluated, to be kept as the answer)
        else:
            v = max(-evaluate(g, t, w, phi0 - half + j * h, tol)[1], 0.0)
        w[W_SUB + j] = v
        f = min(f, v)
    for _ in range(_N_SUB_MINIMA):  # its local minima, lowest first
        if f <= tol:
            break
        j_min, f_min = -1, _SUB_VIOLATION_RAD
        for j in range(_N_SUB + 1):
            left = w[W_SUB + j - 1] if j > 0 else np.inf
            right = w[W_SUB + j + 1] if j < _N_SUB else np.inf
            if w[W_SUB + j] < f_min and w[W_SUB + j] <= left and w[W_SUB + j] <= right:
                j_min, f_min = j, w[W_SUB + j]
        if j_min < 0:
            break
        f3 = (w[W_SUB + j_min - 1] if j_min > 0 else np.inf, f_min,
              w[W_SUB + j_min + 1] if j_min < _N_SUB else np.inf)
        w[W_SUB + j_min] = np.inf  # explored
        phi = phi0 - half + j_min * h
        phi, f, _, _, _, _, _ = refine(g, t, w, MODE_VIOL, phi - h, phi + h, f3, tol, UNKNOWN3)
        if f > tol and f <= _NEAR_FEASIBLE_RAD:
            phi, f = _golden_violation(g, t, w, phi - 1e-6, phi + 1e-6, tol)
    if f > tol:
        return False
    return settle_point(g, t, w, phi0, half, tol)


@inline_ir
def settle_point(g, t, w, phi0, half, tol):  # pragma: no cover - jitted
    """After an in-limit posture (within ``tol``) was found near ``phi0``: step 2 there.

    Prefers a posture exactly in limits (step 2 with :data:`EXACT_TOL_RAD`);
    keeps the one found when there is none (the arc is a point) or, when
    ``tol`` is exact already, when it is cheaper. Returns whether ``w`` holds
    an answer (the posture found may have been dearer than none: never a
    stale one).
    """
    save_answer(w, W_COST, W_KEPT)
    w[W_COST] = np.inf
    minimize_cost(g, t, w, phi0, half, UNKNOWN3, UNKNOWN3, EXACT_TOL_RAD)
    if w[W_COST] == np.inf or (tol <= EXACT_TOL_RAD and w[W_COST] > w[W_KEPT]):
        save_answer(w, W_KEPT, W_COST)  # nothing (better) exactly in limits here: keep what we had
    return w[W_COST] < np.inf
