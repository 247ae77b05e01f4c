"""The ray's farthest reachable point where the shoulder's limits keep it off the outer sphere.

Where :func:`nao_kin.ik.outer.outer_sphere` finds no in-limit root, the
farthest reachable point of the shoulder->target ray has the elbow bent. The
elbow's two angles ``x = (q3, q4)`` fix the hand vector ``u(x)`` in the
joint-1 frame (``R2 t3 + R2 R3 Rot(w3, q3) Rot(R4 w4, q4) R4 e``) and so the
radius ``|u(x)|``; the shoulder then turns ``u`` onto the ray, the
subproblem ``Rot(w1, q1) Rot(R2 w2, q2) u = |u| R1^T d`` (two roots, or
none). So the farthest point is

    max |u(x)|  over x within the elbow's limits, such that a shoulder root
    exists (``gamma^2 >= 0``, :func:`~nao_kin.ik.swivel.two_axes_plane`) and
    lies within the shoulder's limits,

a problem in two variables with nine smooth inequality constraints (on one
root branch), whose every point is exactly on the ray. :func:`farthest_on_ray`
solves it by

1. starts: each outer-sphere root's shoulder clamped onto its limits, the
   elbow then put on the ray in closed form
   (:func:`~nao_kin.ik.elbow.elbow_start`); where neither is in limits, the
   first row with a shoulder root in limits of the elbow table
   (:attr:`~nao_kin.ik.geometry.ArmGeometry.elbow_table`, a grid of elbow
   postures, largest radius first);
2. sequential quadratic programming from each start on its root branch
   (:func:`climb`): the objective's and the constraints' gradients and
   Hessians by central differences on a 3 x 3 stencil, the quadratic
   subproblem solved exactly in two variables (:mod:`nao_kin.ik.qp2`: every
   vertex, edge and the interior, in a box trust region), steps kept when
   they raise an exact-penalty merit, until the steps fall below
   :data:`STEP_TOL_RAD` with every limit met to
   :data:`~nao_kin.ik.refine.FEASIBLE_TOL_RAD`;
3. then from the best answer's mirror (:func:`mirror_yaw`: the same radius
   at the mirrored elbow yaw); of the answers within :data:`TIE_M` of the
   farthest, the root nearest the preferred posture.

It is a local search: a reachable sliver of the ray farther out than every
start's answer, and narrower than the grid, can be missed. Where it finds
nothing (no start, or no convergence) the caller searches the ray
(:func:`nao_kin.ik.search.solve_batch` without ``closed_form``). Measured against
that exact ray search: ``docs/ik.md``.
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin.ik.elbow import (
    NC,
    constraints_at,
    derivatives,
    elbow_start,
    hand_vector,
    in_shoulder_limits,
    mat_t,
    root_branch,
    shoulder_root,
    table_start,
    tuple3,
    tuple9,
)
from nao_kin.ik.geometry import (
    G_HI,
    G_LO,
    G_P2,
    G_P4,
    G_PU,
    G_R1,
    G_R2,
    G_R3,
    G_S,
    G_SUB_U,
    G_W1,
    G_W2P,
    G_W3,
    G_W4P,
)
from nao_kin.ik.jit import entry, inline, kernel
from nao_kin.ik.qp2 import N_TRUST_ROWS, merit, quadratic_step, subproblem_rows, violation
from nao_kin.ik.refine import FEASIBLE_TOL_RAD
from nao_kin.ik.swivel import cross, dot, mat_t_vec, rotate, two_axes

#: Within the limits, the search stops when a step is below this (rad), or when the
#: subproblem's model gains less than ``GAIN_TOL_M`` (m): the radius is then known to
#: round-off, the posture perhaps not (where a flat ridge of postures reaches that far).
STEP_TOL_RAD, GAIN_TOL_M = 1e-9, 1e-14
#: No step at all (rad): the search is stuck outside the limits.
_NO_STEP_RAD = 1e-15
#: Answers within this of the farthest (m) tie: the posture nearest the preferred one wins.
TIE_M = 1e-10
#: Iterations at most, the first trust region (rad), and the merit's penalty (m per unit
#: violation) as a multiple of the largest multiplier met so far.
MAX_ITERATIONS, TRUST_START_RAD, PENALTY = 60, 0.05, 2.0

@kernel
def climb(g, v, sign, x):  # pragma: no cover - jitted
    """The search's step 2 from the elbow ``x`` (2,) on root branch ``sign``: see the module.

    ``x`` is moved to the answer. Returns its radius (m), or -1.0 when the
    search did not converge within the limits.
    """
    fs, cs = np.empty((3, 3)), np.empty((3, 3, NC))
    grad, hess = np.empty((NC + 1, 2)), np.empty((NC + 1, 3))
    rows_max = NC + N_TRUST_ROWS
    A, b, idx = np.empty((rows_max, 2)), np.empty(rows_max), np.empty(rows_max, dtype=np.int64)
    lam, step = np.zeros(NC), np.empty(6)
    c, c_new, H = np.empty(NC), np.empty(NC), np.empty(3)
    f = constraints_at(g, v, sign, x[0], x[1], c)
    trust, penalty = TRUST_START_RAD, 0.0
    for _ in range(MAX_ITERATIONS):
        derivatives(g, v, sign, x, fs, cs, grad, hess)
        for k in range(3):
            H[k] = hess[0, k]
            for i in range(NC):
                H[k] += lam[i] * hess[i + 1, k]
        n_rows = subproblem_rows(c, grad, trust, A, b, idx)
        gain = quadratic_step(grad[0], H, A, b, n_rows, step)
        if gain < 0.0:
            return -1.0
        for i in range(NC):
            lam[i] = 0.0
        for m in range(2):
            row = int(step[4 + m])
            if row >= 0 and idx[row] >= 0:
                lam[idx[row]] = step[2 + m]
                penalty = max(penalty, PENALTY * step[2 + m])
        size = max(abs(step[0]), abs(step[1]))
        if violation(c) <= FEASIBLE_TOL_RAD and (size < STEP_TOL_RAD or gain < GAIN_TOL_M):
            return f
        if size < _NO_STEP_RAD:
            return -1.0
        f_new = constraints_at(g, v, sign, x[0] + step[0], x[1] + step[1], c_new)
        if merit(f_new, c_new, penalty) >= merit(f, c, penalty) - 1e-16:
            x[0] += step[0]
            x[1] += step[1]
            f = f_new
            for i in range(NC):
                c[i] = c_new[i]
            trust = max(trust, 2.0 * size)
        else:
            trust = 0.25 * size
    return -1.0


@inline
def mirror_yaw(g, q3, q4):  # pragma: no cover - jitted
    """The elbow yaw with the same radius as ``q3`` at roll ``q4``: ``2 phi - q3``, in (-pi, pi].

    ``|u|^2`` is ``A cos(q3) + B sin(q3) + C`` at a given roll (the yaw turns
    the forearm about the upper arm), symmetric about ``phi = atan2(B, A)``.
    """
    y = rotate(tuple3(g, G_W4P), math.cos(q4), math.sin(q4), tuple3(g, G_P4))
    a = mat_t(tuple9(g, G_R2), tuple9(g, G_R3), tuple3(g, G_P2))  # (R2 R3)^T R2 t3
    w3 = tuple3(g, G_W3)
    A = dot(a, y) - dot(w3, a) * dot(w3, y)
    B = dot(a, cross(w3, y))
    q = 2.0 * math.atan2(B, A) - q3
    return math.atan2(math.sin(q), math.cos(q))


@inline
def _keep(g, v, x, r, q_pref, best, q_row):  # pragma: no cover - jitted
    """Make the roots at elbow ``x`` (radius ``r``) the answer in ``q_row`` if nearer ``q_pref``.

    ``best``: the answer's squared distance to ``q_pref`` so far; returns the new one.
    """
    u = hand_vector(g, x[0], x[1])
    for s in (1.0, -1.0):
        g2, q1, q2 = shoulder_root(g, v, u, s)
        if not in_shoulder_limits(g, g2, q1, q2, FEASIBLE_TOL_RAD):
            continue
        q = (q1, q2, x[0], x[1])
        cost = 0.0
        for j in range(4):
            cost += (q[j] - q_pref[j]) ** 2
        if cost < best:
            best = cost
            for j in range(4):
                q_row[j] = min(max(q[j], g[G_LO + j]), g[G_HI + j])
    return best


@kernel
def farthest_on_ray(g, table, d, q_pref, q_row):  # pragma: no cover - jitted
    """The farthest reachable point of the ray ``d`` (unit, torso frame): see the module.

    The searches start from each outer-sphere root's shoulder clamped onto
    its limits (the elbow then put on the ray in closed form), else from the
    elbow table; then from the best answer's mirror (:func:`mirror_yaw`),
    whose radius is the same: of the answers within :data:`TIE_M` of the
    farthest, the posture nearest ``q_pref`` wins.

    Parameters
    ----------
    g : ndarray, shape (NG,)
        The geometry array.
    table : ndarray, shape (n, NE_COLS)
        :attr:`~nao_kin.ik.geometry.ArmGeometry.elbow_table`.
    d : 3-tuple
        The ray's unit direction (torso frame).
    q_pref : ndarray, shape (4,), rad
    q_row : ndarray, shape (4,), rad
        Written when found: the posture, clamped onto the limits.

    Returns
    -------
    float
        The answer's distance from the shoulder centre (m), or -1.0 when none was found.
    """
    v = mat_t_vec(tuple9(g, G_R1), d)
    q_sh, x = np.empty(2), np.empty(2)
    xs, rs = np.empty((3, 2)), np.full(3, -1.0)  # the answers: two starts, the mirror
    w1, w2p = tuple3(g, G_W1), tuple3(g, G_W2P)
    u_out = (g[G_PU], g[G_PU + 1], g[G_PU + 2])
    k_out = (g[G_SUB_U], g[G_SUB_U + 1], g[G_SUB_U + 2], g[G_SUB_U + 3], g[G_SUB_U + 4],
             g[G_SUB_U + 5], g[G_SUB_U + 6], g[G_SUB_U + 7])
    r_out = math.sqrt(k_out[6])
    for m, sign_out in enumerate((1.0, -1.0)):
        gap, q1, _, _, q2, _, _ = two_axes(w1, w2p, u_out, (r_out * v[0], r_out * v[1],
                                                            r_out * v[2]), sign_out, k_out)
        q_sh[0] = min(max(q1, g[G_LO]), g[G_HI])
        q_sh[1] = min(max(q2, g[G_LO + 1]), g[G_HI + 1])
        if elbow_start(g, v, q_sh, x):
            sign = root_branch(g, v, x, q_sh)
            if sign != 0.0:
                rs[m] = climb(g, v, sign, x)
                xs[m, 0], xs[m, 1] = x[0], x[1]
    if rs[0] < 0.0 and rs[1] < 0.0:
        sign = table_start(g, table, v, x)
        if sign == 0.0:
            return -1.0
        rs[0] = climb(g, v, sign, x)
        xs[0, 0], xs[0, 1] = x[0], x[1]
    top = 0 if rs[0] >= rs[1] else 1
    if rs[top] < 0.0:
        return -1.0
    x[0], x[1] = mirror_yaw(g, xs[top, 0], xs[top, 1]), xs[top, 1]
    if g[G_LO + 2] <= x[0] <= g[G_HI + 2]:
        sign = root_branch(g, v, x, q_sh)
        if sign != 0.0:
            rs[2] = climb(g, v, sign, x)
            xs[2, 0], xs[2, 1] = x[0], x[1]
    r_best = max(rs[0], max(rs[1], rs[2]))
    best = np.inf
    for m in range(3):
        if rs[m] >= r_best - TIE_M:
            best = _keep(g, v, xs[m], rs[m], q_pref, best, q_row)
    return r_best if best < np.inf else -1.0


@entry
def farthest_batch(g, table, p, q_pref, rows, q_out, found_out,
                   radius_out):  # pragma: no cover - jitted
    """:func:`farthest_on_ray` for the rays through the targets ``p[rows]`` (from the shoulder).

    Parameters
    ----------
    g, table : ndarray
        As :func:`farthest_on_ray`'s.
    p : ndarray, shape (n, 3), m
        Targets (torso frame), none at the shoulder centre.
    q_pref : ndarray, shape (n, 4), rad
    rows : ndarray of int64, shape (m,)
        The rows to answer.
    q_out, found_out, radius_out : ndarray, shapes (n, 4), (n,) int8, (n,)
        As :func:`nao_kin.ik.search.solve_batch`'s: where an answer is found,
        the posture, 2 and its radius (m); the other rows are not written.
    """
    for k in range(rows.shape[0]):
        i = rows[k]
        d = (p[i, 0] - g[G_S], p[i, 1] - g[G_S + 1], p[i, 2] - g[G_S + 2])
        r = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        r_far = farthest_on_ray(g, table, (d[0] / r, d[1] / r, d[2] / r), q_pref[i], q_out[i])
        if r_far > 0.0:
            found_out[i], radius_out[i] = 2, r_far


__all__ = ["climb", "farthest_batch", "farthest_on_ray", "hand_vector", "mirror_yaw",
           "shoulder_root"]
