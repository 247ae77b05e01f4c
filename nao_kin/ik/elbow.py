"""The elbow's problem behind :mod:`nao_kin.ik.farthest`, and its starts (numba).

The elbow's angles ``x = (q3, q4)`` fix the hand vector ``u(x)``
(:func:`hand_vector`, joint-1 frame, shoulder at 0); the shoulder's root
(:func:`shoulder_root`) turns it onto a ray. :func:`constraints_at` gives
the radius ``|u|`` and the nine constraints (>= 0 where met) at ``x`` on one
root branch, :func:`derivatives` their gradients and Hessians by central
differences; :func:`elbow_start` and :func:`table_start` give the searches'
starting elbows.
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin.ik.geometry import (
    G_B,
    G_HI,
    G_LO,
    G_P2,
    G_P4,
    G_R2,
    G_R3,
    G_SUB_E,
    G_SUB_S,
    G_W1,
    G_W2P,
    G_W3,
    G_W4P,
)
from nao_kin.ik.jit import inline
from nao_kin.ik.refine import FEASIBLE_TOL_RAD
from nao_kin.ik.swivel import axpy, dot, mat_t_vec, rotate, two_axes, two_axes_plane

#: Columns of :attr:`~nao_kin.ik.geometry.ArmGeometry.elbow_table`: elbow yaw and roll (rad),
#: the hand vector ``u`` (joint-1 frame, m) and its length (m).
E_Q3, E_Q4, E_U, E_R, NE_COLS = 0, 1, 2, 5, 6
#: Constraints: ``gamma^2 / |u|^2``, then lower and upper limit of q1, q2, q3, q4 (rad).
NC = 9
#: Central-difference step of the gradients and Hessians (rad).
FD_STEP_RAD = 1e-5


@inline
def mat_vec(R, x):  # pragma: no cover - jitted
    """``R x`` for a row-major 9-tuple ``R``."""
    return (R[0] * x[0] + R[1] * x[1] + R[2] * x[2],
            R[3] * x[0] + R[4] * x[1] + R[5] * x[2],
            R[6] * x[0] + R[7] * x[1] + R[8] * x[2])


@inline
def tuple3(g, i):  # pragma: no cover - jitted
    """``g[i:i + 3]`` as a tuple."""
    return (g[i], g[i + 1], g[i + 2])


@inline
def tuple9(g, i):  # pragma: no cover - jitted
    """``g[i:i + 9]`` as a tuple (a row-major rotation)."""
    return (g[i], g[i + 1], g[i + 2], g[i + 3], g[i + 4], g[i + 5], g[i + 6], g[i + 7], g[i + 8])


@inline
def hand_vector(g, q3, q4):  # pragma: no cover - jitted
    """``u(q3, q4)``: the hand relative to the shoulder centre, joint-1 frame, shoulder at 0 (m)."""
    return hand_vector_cs(g, math.cos(q3), math.sin(q3), math.cos(q4), math.sin(q4))


@inline
def hand_vector_cs(g, c3, s3, c4, s4):  # pragma: no cover - jitted
    """:func:`hand_vector` from the cosines and sines of the elbow's angles."""
    y = rotate(tuple3(g, G_W4P), c4, s4, tuple3(g, G_P4))
    y = rotate(tuple3(g, G_W3), c3, s3, y)
    y = mat_vec(tuple9(g, G_R2), mat_vec(tuple9(g, G_R3), y))
    return axpy(1.0, y, tuple3(g, G_P2))


@inline
def shoulder_constants(g, u):  # pragma: no cover - jitted
    """The constants ``k`` of :func:`~nao_kin.ik.swivel.two_axes` for the shoulder and ``u``."""
    w2p = tuple3(g, G_W2P)
    return (g[G_SUB_S], g[G_SUB_S + 1], g[G_SUB_S + 2], g[G_SUB_S + 3], g[G_SUB_S + 4],
            g[G_SUB_S + 5], dot(u, u), dot(w2p, u))


@inline
def shoulder_root(g, v, u, sign):  # pragma: no cover - jitted
    """``(gamma^2 / |u|^2, q1, q2)``: the shoulder root turning ``u`` onto the unit ray ``v``.

    ``v`` in the joint-1 frame; the angles are the closest miss where
    ``gamma^2 < 0`` (no root).
    """
    k = shoulder_constants(g, u)
    r = math.sqrt(k[6])
    q = (r * v[0], r * v[1], r * v[2])
    w1 = tuple3(g, G_W1)
    _, _, g2 = two_axes_plane(w1, q, k)
    _, q1, _, _, q2, _, _ = two_axes(w1, tuple3(g, G_W2P), u, q, sign, k)
    return g2 / k[6], q1, q2


@inline
def constraints_at(g, v, sign, q3, q4, c):  # pragma: no cover - jitted
    """The radius (m) at elbow ``(q3, q4)``, the constraints into ``c`` (NC,) (>= 0: met)."""
    return constraints_cs(g, v, sign, q3, q4, math.cos(q3), math.sin(q3), math.cos(q4),
                        math.sin(q4), c)


@inline
def constraints_cs(g, v, sign, q3, q4, c3, s3, c4, s4, c):  # pragma: no cover - jitted
    """:func:`_evaluate` given the cosines and sines of the elbow's angles too."""
    u = hand_vector_cs(g, c3, s3, c4, s4)
    g2, q1, q2 = shoulder_root(g, v, u, sign)
    c[0] = g2
    c[1], c[2] = q1 - g[G_LO], g[G_HI] - q1
    c[3], c[4] = q2 - g[G_LO + 1], g[G_HI + 1] - q2
    c[5], c[6] = q3 - g[G_LO + 2], g[G_HI + 2] - q3
    c[7], c[8] = q4 - g[G_LO + 3], g[G_HI + 3] - q4
    return math.sqrt(dot(u, u))


@inline
def derivatives(g, v, sign, x, fs, cs, grad, hess):  # pragma: no cover - jitted
    """Gradients (NC + 1, 2) and Hessians (NC + 1, 3: xx, xy, yy) at ``x``, row 0 the radius.

    Central differences on the 3 x 3 stencil of step :data:`FD_STEP_RAD`;
    ``fs`` (3, 3) and ``cs`` (3, 3, NC) scratch.
    """
    h = FD_STEP_RAD
    ch, sh = math.cos(h), math.sin(h)
    c3, s3, c4, s4 = math.cos(x[0]), math.sin(x[0]), math.cos(x[1]), math.sin(x[1])
    for a in range(3):
        # cos and sin of x + (a - 1) h by the angle sum: two calls, not eighteen
        sa = np.float64(a - 1)
        ca3, sa3 = c3 * ch - sa * s3 * sh, s3 * ch + sa * c3 * sh
        if a == 1:
            ca3, sa3 = c3, s3
        for b in range(3):
            sb = np.float64(b - 1)
            cb4, sb4 = c4 * ch - sb * s4 * sh, s4 * ch + sb * c4 * sh
            if b == 1:
                cb4, sb4 = c4, s4
            fs[a, b] = constraints_cs(g, v, sign, x[0] + sa * h, x[1] + sb * h, ca3, sa3, cb4,
                                    sb4, cs[a, b])
    for i in range(NC + 1):
        if i == 0:
            f00, f01, f02 = fs[0, 0], fs[0, 1], fs[0, 2]
            f10, f11, f12 = fs[1, 0], fs[1, 1], fs[1, 2]
            f20, f21, f22 = fs[2, 0], fs[2, 1], fs[2, 2]
        else:
            f00, f01, f02 = cs[0, 0, i - 1], cs[0, 1, i - 1], cs[0, 2, i - 1]
            f10, f11, f12 = cs[1, 0, i - 1], cs[1, 1, i - 1], cs[1, 2, i - 1]
            f20, f21, f22 = cs[2, 0, i - 1], cs[2, 1, i - 1], cs[2, 2, i - 1]
        grad[i, 0] = (f21 - f01) / (2.0 * h)
        grad[i, 1] = (f12 - f10) / (2.0 * h)
        hess[i, 0] = (f21 - 2.0 * f11 + f01) / (h * h)
        hess[i, 1] = (f22 - f20 - f02 + f00) / (4.0 * h * h)
        hess[i, 2] = (f12 - 2.0 * f11 + f10) / (h * h)


@inline
def elbow_start(g, v, q_shoulder, x):  # pragma: no cover - jitted
    """An elbow putting the hand on the ray ``v`` with the shoulder at ``q_shoulder`` (2,).

    In closed form: the hand on the ray at ``s v'`` (``v'`` the ray in the
    upper arm's frame) at the forearm's length from the elbow (the farther
    root), the elbow's angles by subproblem 2. Writes them into ``x`` (2,);
    returns whether they are within the elbow's limits.
    """
    w1, w2p = tuple3(g, G_W1), tuple3(g, G_W2P)
    q1, q2 = q_shoulder[0], q_shoulder[1]
    y = rotate(w1, math.cos(q1), -math.sin(q1), v)
    y = rotate(w2p, math.cos(q2), -math.sin(q2), y)
    p2 = tuple3(g, G_P2)
    bp = dot(p2, y)
    disc = bp * bp - dot(p2, p2) + g[G_B] * g[G_B]
    if disc < 0.0:
        return False
    s_ = bp + math.sqrt(disc)
    e = mat_t(tuple9(g, G_R2), tuple9(g, G_R3),
              axpy(-1.0, p2, (s_ * y[0], s_ * y[1], s_ * y[2])))
    k = (g[G_SUB_E], g[G_SUB_E + 1], g[G_SUB_E + 2], g[G_SUB_E + 3], g[G_SUB_E + 4],
         g[G_SUB_E + 5], g[G_SUB_E + 6], g[G_SUB_E + 7])
    for sign in (1.0, -1.0):
        gap, q3, _, _, q4, _, _ = two_axes(tuple3(g, G_W3), tuple3(g, G_W4P), tuple3(g, G_P4),
                                           e, sign, k)
        if (gap <= 0.0 and g[G_LO + 2] <= q3 <= g[G_HI + 2]
                and g[G_LO + 3] <= q4 <= g[G_HI + 3]):
            x[0], x[1] = q3, q4
            return True
    return False


@inline
def mat_t(R2, R3, x):  # pragma: no cover - jitted
    """``(R2 R3)^T x``."""
    return mat_t_vec(R3, mat_t_vec(R2, x))


@inline
def in_shoulder_limits(g, g2, q1, q2, tol):  # pragma: no cover - jitted
    """Whether a shoulder root (``gamma^2 / |u|^2``, q1, q2) exists in the limits, to ``tol``."""
    return (g2 >= -tol and g[G_LO] - tol <= q1 <= g[G_HI] + tol
            and g[G_LO + 1] - tol <= q2 <= g[G_HI + 1] + tol)


@inline
def root_branch(g, v, x, q_shoulder):  # pragma: no cover - jitted
    """The root branch (+1, -1) at elbow ``x`` nearest ``q_shoulder``; 0 where none is in limits."""
    u = hand_vector(g, x[0], x[1])
    best, out = np.inf, 0.0
    for sign in (1.0, -1.0):
        g2, q1, q2 = shoulder_root(g, v, u, sign)
        if in_shoulder_limits(g, g2, q1, q2, FEASIBLE_TOL_RAD):
            e = (q1 - q_shoulder[0]) ** 2 + (q2 - q_shoulder[1]) ** 2
            if e < best:
                best, out = e, sign
    return out


@inline
def table_start(g, table, v, x):  # pragma: no cover - jitted
    """The first row of ``table`` with a shoulder root in limits into ``x``; its branch, or 0."""
    for row in range(table.shape[0]):
        u = (table[row, E_U], table[row, E_U + 1], table[row, E_U + 2])
        k = shoulder_constants(g, u)
        r = table[row, E_R]
        if two_axes_plane(tuple3(g, G_W1), (r * v[0], r * v[1], r * v[2]), k)[2] < 0.0:
            continue  # no shoulder root: the atan2s spared
        for sign in (1.0, -1.0):
            g2, q1, q2 = shoulder_root(g, v, u, sign)
            if in_shoulder_limits(g, g2, q1, q2, 0.0):
                x[0], x[1] = table[row, E_Q3], table[row, E_Q4]
                return sign
    return 0.0


__all__ = ["NC", "NE_COLS", "constraints_at", "derivatives", "elbow_start", "hand_vector",
           "in_shoulder_limits", "root_branch", "shoulder_root", "table_start"]
