"""The arm posture for one target and one swivel angle, in closed form (numba).

Derivation (see also ``docs/ik.md``). With the notation of
:mod:`nao_kin.ik.geometry`, every posture puts the elbow centre ``E`` at
``|E - S| = a`` from the shoulder and the hand point at ``|p - E| = b`` from the
elbow (``a = |t_3|``, ``b = |e|``: the 15 mm elbow offset and the hand's 12 mm
drop are inside these vectors, not approximated). For a target ``p`` at
``r = |p - S|`` the elbow therefore lies on the circle where the two spheres
meet: centre ``C = S + x d``, ``d = (p - S) / r``, ``x = (r^2 + a^2 - b^2) / (2 r)``,
radius ``rho = sqrt(a^2 - x^2)``; the swivel angle ``phi`` picks
``E(phi) = C + rho (cos(phi) u1 + sin(phi) u2)`` on it. Given ``E``:

1. shoulder pitch and roll turn the upper-arm vector onto ``E - S``:
   ``A1(q1) Rot(R2 w2, q2) (R2 t3) = R1^T (E - S)``, a rotation about two
   axes (Paden-Kahan subproblem 2, :func:`two_axes`);
2. elbow yaw and roll turn the hand vector onto ``p - E`` seen from the roll
   frame: ``A3(q3) Rot(R4 w4, q4) (R4 e) = R3^T M^T (p - E)``, subproblem 2
   again.

Each subproblem has two roots (a sign); the limits keep one of each on the Nao
(:func:`nao_kin.ik.geometry._feasible_signs`). Angles come from ``atan2`` (a
branch-free one, :func:`atan2`, so that grids of swivel angles vectorize), so
every posture is exact to round-off: its hand point is ``p``.

The kernels take the geometry as values, ``gv``
(:attr:`~nao_kin.ik.geometry.ArmGeometry.kernel_array` as a tuple, offsets
``G_*``), and the target as values, ``tv`` (the target array as a tuple,
offsets ``T_*``): loop invariants that stay in registers. The helpers are
inlined by LLVM (:data:`nao_kin.ik.jit.inline`).
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin.ik.geometry import (
    G_A,
    G_B,
    G_HI,
    G_LO,
    G_P2,
    G_P4,
    G_R1,
    G_R2,
    G_R3,
    G_S,
    G_SUB_E,
    G_SUB_S,
    G_W1,
    G_W2,
    G_W2P,
    G_W3,
    G_W4P,
)
from nao_kin.ik.jit import inline

#: A subproblem whose squared gap exceeds this (relative to |p|^2) has no root.
_GAP_TOL = 1e-12
#: Margin (rad, negated) of a swivel angle whose subproblem has no root.
_NO_ROOT_PENALTY = 10.0

#: Offsets in a target array (float, ``NT`` entries): the target ``p`` (torso, m), the
#: elbow circle's centre ``C``, radius ``rho`` and axes ``u1``, ``u2``
#: (:func:`swivel_frame`), the preferred posture, and the root branches searched.
T_P, T_C, T_RHO, T_U1, T_U2, T_QP, T_SS, T_SE, NT = 0, 3, 6, 7, 10, 13, 17, 18, 19

# numba slices tuples by constants only: the pieces of the geometry and target tuples
_S, _W1, _W2P, _W2, _P2, _W3, _W4P, _P4 = (
    slice(i, i + 3) for i in (G_S, G_W1, G_W2P, G_W2, G_P2, G_W3, G_W4P, G_P4))
_R1, _R2, _R3 = (slice(i, i + 9) for i in (G_R1, G_R2, G_R3))
_LO, _HI = slice(G_LO, G_LO + 4), slice(G_HI, G_HI + 4)
_SUB_S, _SUB_E = slice(G_SUB_S, G_SUB_S + 8), slice(G_SUB_E, G_SUB_E + 8)
_P, _C, _U1, _U2 = (slice(i, i + 3) for i in (T_P, T_C, T_U1, T_U2))

# atan2 without branches, so that loops over swivel angles vectorize (numba's math.atan2 is
# a libm call, which does not): reduction of |y|/|x| (or its inverse) to one of four
# intervals around tan((2i + 1) pi / 16), then 11 Taylor terms of atan on |u| <= tan(pi/16),
# where the truncation error is below 1e-17; measured against libm: within 4.5e-16 rad.
_E1, _E2, _E3 = (math.tan(j * math.pi / 8) for j in (1, 2, 3))
_C0, _C1, _C2, _C3 = (math.tan((2 * i + 1) * math.pi / 16) for i in range(4))
#: Taylor coefficients of atan, highest first (Horner).
_TAYLOR = tuple((-1) ** k / (2 * k + 1) for k in range(11, 0, -1))
_PI16 = math.pi / 16


@inline
def atan2(y, x):  # pragma: no cover - jitted
    """``math.atan2(y, x)`` in (-pi, pi], branch-free (selects by arithmetic)."""
    ax, ay = abs(x), abs(y)
    t = min(ax, ay) / max(max(ax, ay), 1e-300)
    s1, s2, s3 = np.float64(t > _E1), np.float64(t > _E2), np.float64(t > _E3)
    c = _C0 + s1 * (_C1 - _C0) + s2 * (_C2 - _C1) + s3 * (_C3 - _C2)
    u = (t - c) / (1.0 + t * c)
    z = u * u
    poly = 0.0
    for coefficient in _TAYLOR:  # a constant tuple: unrolled by LLVM
        poly = poly * z + coefficient
    a = _PI16 * (1.0 + 2.0 * (s1 + s2 + s3)) + (u + u * z * poly)
    a = a + np.float64(ay > ax) * (0.5 * math.pi - 2.0 * a)
    a = a + np.float64(x < 0.0) * (math.pi - 2.0 * a)
    return a * (1.0 - 2.0 * np.float64(y < 0.0))


@inline
def dot(a, b):  # pragma: no cover - jitted
    """Dot product of two 3-tuples."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@inline
def cross(a, b):  # pragma: no cover - jitted
    """Cross product of two 3-tuples."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@inline
def axpy(alpha, x, y):  # pragma: no cover - jitted
    """``alpha x + y`` for 3-tuples."""
    return (alpha * x[0] + y[0], alpha * x[1] + y[1], alpha * x[2] + y[2])


@inline
def diff(a, b):  # pragma: no cover - jitted
    """``a - b`` for 3-tuples."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@inline
def mat_t_vec(R, x):  # pragma: no cover - jitted
    """``R^T x`` for a row-major 9-tuple ``R``: from a joint's parent frame into its own."""
    return (
        R[0] * x[0] + R[3] * x[1] + R[6] * x[2],
        R[1] * x[0] + R[4] * x[1] + R[7] * x[2],
        R[2] * x[0] + R[5] * x[1] + R[8] * x[2],
    )


@inline
def rotate(w, c, s, x):  # pragma: no cover - jitted
    """``Rot(w, theta) x`` by Rodrigues, from ``c = cos(theta)`` and ``s = sin(theta)``."""
    k = dot(w, x) * (1.0 - c)
    wx = cross(w, x)
    return (
        c * x[0] + s * wx[0] + k * w[0],
        c * x[1] + s * wx[1] + k * w[1],
        c * x[2] + s * wx[2] + k * w[2],
    )


@inline
def angle_about(w, u, v):  # pragma: no cover - jitted
    """The angle about unit axis ``w`` that turns ``u`` onto ``v`` (subproblem 1).

    Returns ``(theta, cos(theta), sin(theta))``; 0 when either vector lies on
    the axis (the angle is then free). Branch-free.
    """
    y = dot(w, cross(u, v))
    x = dot(u, v) - dot(w, u) * dot(w, v)
    h = math.sqrt(x * x + y * y)
    inv = 1.0 / max(h, 1e-300)
    return atan2(y, x), x * inv + np.float64(h == 0.0), y * inv


@inline
def two_axes_plane(w1, q, k):  # pragma: no cover - jitted
    """The two planes' line of :func:`two_axes`: ``alpha``, ``beta`` and ``gamma^2`` (signed).

    ``gamma^2 >= 0`` exactly when the subproblem has a root; its two roots
    (``sign`` +1, -1) meet where it is 0.
    """
    c12, inv_den, inv_nn, pp, w2p = k[0], k[1], k[5], k[6], k[7]
    w1q = dot(w1, q)
    alpha = (c12 * w2p - w1q) * inv_den
    beta = (c12 * w1q - w2p) * inv_den
    g2 = (pp - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12) * inv_nn
    return alpha, beta, g2


@inline
def two_axes(w1, w2, p, q, sign, k):  # pragma: no cover - jitted
    """Angles with ``Rot(w1, t1) Rot(w2, t2) p = q`` (Paden-Kahan subproblem 2).

    The intermediate point ``z = Rot(w2, t2) p`` satisfies ``w1.z = w1.q``,
    ``w2.z = w2.p`` and ``|z| = |p|``: ``z = alpha w1 + beta w2 + gamma (w1 x w2)``
    with ``gamma = sign * sqrt(...)``. ``k``: the constants of ``(w1, w2, p)``,
    a row of :attr:`~nao_kin.ik.geometry.ArmGeometry.subproblems` (an 8-tuple).

    Returns
    -------
    gap : float
        0 when a root exists; else how far ``|p|^2`` is from reaching the
        two planes' line (the root is then the closest miss).
    t1, c1, s1, t2, c2, s2 : float
        The angles with their cosines and sines.
    """
    n, pp = (k[2], k[3], k[4]), k[6]
    alpha, beta, g2 = two_axes_plane(w1, q, k)
    gap = -g2 * np.float64(g2 < -_GAP_TOL * pp)
    g2 = max(g2, 0.0)
    z = axpy(sign * math.sqrt(g2), n, axpy(alpha, w1, (beta * w2[0], beta * w2[1], beta * w2[2])))
    t2, c2, s2 = angle_about(w2, p, z)
    t1, c1, s1 = angle_about(w1, z, q)
    return gap, t1, c1, s1, t2, c2, s2


@inline
def swivel_frame(g, p, t):  # pragma: no cover - jitted
    """Write the elbow circle for target ``p`` (3-tuple) into the target array ``t``.

    ``g``: the geometry array (``a``, ``b`` at ``G_A``, ``G_B``). Returns
    False when no posture, whatever the limits, reaches ``p`` (``r`` outside
    ``[|a - b|, a + b]``, or ``p`` at the shoulder centre); the distance is
    then clamped so that the circle stays defined.
    """
    a, b = g[G_A], g[G_B]
    S = (g[G_S], g[G_S + 1], g[G_S + 2])
    d = diff(p, S)
    r = math.sqrt(dot(d, d))
    ok = abs(a - b) <= r <= a + b and r > 0.0
    if r > 0.0:
        dh = (d[0] / r, d[1] / r, d[2] / r)
    else:
        dh = (1.0, 0.0, 0.0)
    r = min(max(r, abs(a - b)), a + b)
    x = (r * r + a * a - b * b) / (2.0 * r)
    # u1: the coordinate axis least aligned with d, made orthogonal to d
    k = 0
    if abs(dh[1]) < abs(dh[k]):
        k = 1
    if abs(dh[2]) < abs(dh[k]):
        k = 2
    e = (1.0 if k == 0 else 0.0, 1.0 if k == 1 else 0.0, 1.0 if k == 2 else 0.0)
    u = axpy(-dh[k], dh, e)
    nu = math.sqrt(dot(u, u))
    u1 = (u[0] / nu, u[1] / nu, u[2] / nu)
    u2 = cross(dh, u1)
    C = axpy(x, dh, S)
    t[T_RHO] = math.sqrt(max(a * a - x * x, 0.0))
    for i in range(3):
        t[T_P + i], t[T_C + i], t[T_U1 + i], t[T_U2 + i] = p[i], C[i], u1[i], u2[i]
    return ok


@inline
def preferred_swivel(gv, tv):  # pragma: no cover - jitted
    """Swivel angle of the elbow of the preferred posture, projected on the target's circle.

    The elbow is ``S + R1 A1(q1) Rot(R2 w2, q2) (R2 t3)``; when the preferred
    posture itself reaches the target, the posture at this angle is it.
    """
    q0, q1 = tv[T_QP], tv[T_QP + 1]
    upper = rotate(gv[_W2P], math.cos(q1), math.sin(q1), gv[_P2])
    upper = rotate(gv[_W1], math.cos(q0), math.sin(q0), upper)
    R = gv[_R1]
    S = gv[_S]
    E = (S[0] + dot(R[0:3], upper), S[1] + dot(R[3:6], upper), S[2] + dot(R[6:9], upper))
    d = diff(E, tv[_C])
    return atan2(dot(tv[_U2], d), dot(tv[_U1], d))


@inline
def posture(gv, tv, cphi, sphi, sign_s, sign_e):  # pragma: no cover - jitted
    """The posture with the elbow at swivel ``phi`` on the circle of the target ``tv``.

    Branch-free, so that a loop over swivel angles vectorizes.

    Parameters
    ----------
    gv, tv : tuple of float
        The geometry and the target (offsets ``G_*``, ``T_*``).
    cphi, sphi : float
        ``cos(phi)``, ``sin(phi)``.
    sign_s, sign_e : float
        Root branches of the shoulder and elbow subproblems.

    Returns
    -------
    q : 4-tuple
        The posture (rad), not yet checked against the limits.
    gap : float
        The subproblems' gap (0 when the posture is exact).
    """
    p, C, rho = tv[_P], tv[_C], tv[T_RHO]
    E = axpy(rho * cphi, tv[_U1], axpy(rho * sphi, tv[_U2], C))
    w1, w2 = gv[_W1], gv[_W2]
    R1 = gv[_R1]
    gap_s, q1, c1, s1, q2, c2, s2 = two_axes(w1, gv[_W2P], gv[_P2],
                                             mat_t_vec(R1, diff(E, gv[_S])), sign_s,
                                             gv[_SUB_S])
    y = rotate(w1, c1, -s1, mat_t_vec(R1, diff(p, E)))
    y = rotate(w2, c2, -s2, mat_t_vec(gv[_R2], y))
    gap_e, q3, _, _, q4, _, _ = two_axes(gv[_W3], gv[_W4P],
                                         gv[_P4], mat_t_vec(gv[_R3], y),
                                         sign_e, gv[_SUB_E])
    return (q1, q2, q3, q4), gap_s + gap_e


@inline
def margin(q, gv, gap):  # pragma: no cover - jitted
    """Signed distance of ``q`` (4-tuple) inside the limits (rad): >= 0 exactly when in limits.

    ``-margin`` is the largest violation of a limit; a swivel angle whose
    subproblem has no root (``gap > 0``) gets a large negative margin.
    """
    lo, hi = gv[_LO], gv[_HI]
    m0 = min(q[0] - lo[0], hi[0] - q[0])
    m1 = min(q[1] - lo[1], hi[1] - q[1])
    m2 = min(q[2] - lo[2], hi[2] - q[2])
    m3 = min(q[3] - lo[3], hi[3] - q[3])
    m = min(min(m0, m1), min(m2, m3))
    no_root = np.float64(gap > 0.0)
    return m - no_root * (m + _NO_ROOT_PENALTY + gap)


@inline
def distance2(q, tv):  # pragma: no cover - jitted
    """Squared joint-space distance of ``q`` (4-tuple) to the preferred posture (rad^2)."""
    d0, d1 = q[0] - tv[T_QP], q[1] - tv[T_QP + 1]
    d2, d3 = q[2] - tv[T_QP + 2], q[3] - tv[T_QP + 3]
    return d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3
