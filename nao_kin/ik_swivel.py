"""The arm posture for one target and one swivel angle, in closed form (numba).

Derivation (see also ``docs/ik.md``). With the notation of
:mod:`nao_kin.ik_geometry`, every posture puts the elbow centre ``E`` at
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
(:func:`nao_kin.ik_geometry._feasible_signs`). Angles come from ``atan2`` (a
branch-free one, :func:`atan2`, so that grids of swivel angles vectorize), so
every posture is exact to round-off: its hand point is ``p``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin.ik_geometry import (
    R_1,
    R_2,
    R_3,
    V_P2,
    V_P4,
    V_SHOULDER,
    V_W1,
    V_W2,
    V_W2P,
    V_W3,
    V_W4P,
)

#: A subproblem whose squared gap exceeds this (relative to |p|^2) has no root.
_GAP_TOL = 1e-12
#: Margin (rad, negated) of a swivel angle whose subproblem has no root.
_NO_ROOT_PENALTY = 10.0

#: LLVM fast-math flags: reassociation and contraction only (no NaN/inf assumptions, exact
#: library functions).
FASTMATH = {"nsz", "arcp", "contract", "reassoc"}
_FAST = FASTMATH
_jit = numba.njit(cache=True, error_model="numpy", fastmath=_FAST)
inline = numba.njit(cache=True, error_model="numpy", inline="always", fastmath=_FAST)

# atan2 without branches, so that loops over swivel angles vectorize (numba's math.atan2 is
# a libm call, which does not): reduction of |y|/|x| (or its inverse) to one of four
# intervals around tan((2i + 1) pi / 16), then 11 Taylor terms of atan on |u| <= tan(pi/16),
# where the truncation error is below 1e-17; measured against libm: within 4.5e-16 rad.
_ATAN_EDGES = tuple(math.tan(j * math.pi / 8) for j in (1, 2, 3))
_ATAN_CENTRES = tuple(math.tan((2 * i + 1) * math.pi / 16) for i in range(4))
_ATAN_TAYLOR = tuple((-1) ** k / (2 * k + 1) for k in range(1, 12))
_E1, _E2, _E3 = _ATAN_EDGES
_C0, _C1, _C2, _C3 = _ATAN_CENTRES
_T1, _T2, _T3, _T4, _T5, _T6, _T7, _T8, _T9, _T10, _T11 = _ATAN_TAYLOR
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
    poly = _T11
    poly = poly * z + _T10
    poly = poly * z + _T9
    poly = poly * z + _T8
    poly = poly * z + _T7
    poly = poly * z + _T6
    poly = poly * z + _T5
    poly = poly * z + _T4
    poly = poly * z + _T3
    poly = poly * z + _T2
    poly = poly * z + _T1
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
def row(m, i):  # pragma: no cover - jitted
    """Row ``i`` (a 3-tuple) of the geometry's vectors (a tuple of 3-tuples)."""
    return m[i]


@inline
def mat_t_vec(rot, k, x):  # pragma: no cover - jitted
    """``rot[k]^T x``: a vector from a joint's parent frame into its own frame.

    ``rot`` is a tuple of 3x3 nested tuples.
    """
    R0, R1, R2 = rot[k]
    return (
        R0[0] * x[0] + R1[0] * x[1] + R2[0] * x[2],
        R0[1] * x[0] + R1[1] * x[1] + R2[1] * x[2],
        R0[2] * x[0] + R1[2] * x[1] + R2[2] * x[2],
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
def two_axes(w1, w2, p, q, sign, k):  # pragma: no cover - jitted
    """Angles with ``Rot(w1, t1) Rot(w2, t2) p = q`` (Paden-Kahan subproblem 2).

    The intermediate point ``z = Rot(w2, t2) p`` satisfies ``w1.z = w1.q``,
    ``w2.z = w2.p`` and ``|z| = |p|``: ``z = alpha w1 + beta w2 + gamma (w1 x w2)``
    with ``gamma = sign * sqrt(...)``. ``k``: the constants of ``(w1, w2, p)``,
    a row of :attr:`~nao_kin.ik_geometry.ArmGeometry.subproblems`.

    Returns
    -------
    gap : float
        0 when a root exists; else how far ``|p|^2`` is from reaching the
        two planes' line (the root is then the closest miss).
    t1, c1, s1, t2, c2, s2 : float
        The angles with their cosines and sines.
    """
    c12, inv_den, n, inv_nn, pp, w2p = k[0], k[1], (k[2], k[3], k[4]), k[5], k[6], k[7]
    w1q = dot(w1, q)
    alpha = (c12 * w2p - w1q) * inv_den
    beta = (c12 * w1q - w2p) * inv_den
    g2 = (pp - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12) * inv_nn
    gap = -g2 * np.float64(g2 < -_GAP_TOL * pp)
    g2 = max(g2, 0.0)
    z = axpy(sign * math.sqrt(g2), n, axpy(alpha, w1, (beta * w2[0], beta * w2[1], beta * w2[2])))
    t2, c2, s2 = angle_about(w2, p, z)
    t1, c1, s1 = angle_about(w1, z, q)
    return gap, t1, c1, s1, t2, c2, s2


@_jit
def swivel_frame(vec, a, b, p):  # pragma: no cover - jitted
    """The elbow circle for target ``p``: ``(ok, C, rho, u1, u2)``.

    ``ok`` is False when no posture, whatever the limits, reaches ``p``
    (``r`` outside ``[|a - b|, a + b]``, or ``p`` at the shoulder centre);
    the distance is then clamped so that the circle stays defined.
    """
    S = row(vec, V_SHOULDER)
    d = diff(p, S)
    r = math.sqrt(dot(d, d))
    ok = abs(a - b) <= r <= a + b and r > 0.0
    if r > 0.0:
        dh = (d[0] / r, d[1] / r, d[2] / r)
    else:
        dh = (1.0, 0.0, 0.0)
    r = min(max(r, abs(a - b)), a + b)
    x = (r * r + a * a - b * b) / (2.0 * r)
    rho = math.sqrt(max(a * a - x * x, 0.0))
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
    return ok, C, rho, u1, u2


@_jit
def preferred_swivel(vec, rot, q, C, u1, u2):  # pragma: no cover - jitted
    """Swivel angle of the elbow of posture ``q`` (4,), projected on the circle ``(C, u1, u2)``.

    The elbow is ``S + R1 A1(q1) Rot(R2 w2, q2) (R2 t3)``; when ``q`` itself
    reaches the circle's target, the posture at this angle is ``q``.
    """
    w1 = row(vec, V_W1)
    upper = rotate(row(vec, V_W2P), math.cos(q[1]), math.sin(q[1]), row(vec, V_P2))
    upper = rotate(w1, math.cos(q[0]), math.sin(q[0]), upper)
    R0, R1, R2 = rot[R_1]
    S = row(vec, V_SHOULDER)
    E = (S[0] + dot(R0, upper), S[1] + dot(R1, upper), S[2] + dot(R2, upper))
    d = diff(E, C)
    return atan2(dot(u2, d), dot(u1, d))


@_jit
def posture_at(vec, rot, sub, p, C, rho, u1, u2, cphi, sphi, sign_s, sign_e,
               q_out):  # pragma: no cover
    """:func:`posture`, written into ``q_out`` (4,); returns the gap."""
    q, gap = posture(vec, rot, sub, p, C, rho, u1, u2, cphi, sphi, sign_s, sign_e)
    q_out[0] = q[0]
    q_out[1] = q[1]
    q_out[2] = q[2]
    q_out[3] = q[3]
    return gap


@inline
def posture(vec, rot, sub, p, C, rho, u1, u2, cphi, sphi, sign_s, sign_e):  # pragma: no cover
    """The posture with the elbow at swivel ``phi`` on the circle of target ``p``.

    Branch-free, so that a loop over swivel angles vectorizes.

    Parameters
    ----------
    vec, rot, sub : ndarray
        :attr:`ArmGeometry.vectors`, :attr:`ArmGeometry.rotations` and
        :attr:`ArmGeometry.subproblems`.
    p, C, u1, u2 : 3-tuples
        Target (torso, m) and the circle from :func:`swivel_frame`.
    rho : float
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
    S = row(vec, V_SHOULDER)
    E = axpy(rho * cphi, u1, axpy(rho * sphi, u2, C))
    w1 = row(vec, V_W1)
    w2 = row(vec, V_W2)
    gap_s, q1, c1, s1, q2, c2, s2 = two_axes(
        w1, row(vec, V_W2P), row(vec, V_P2), mat_t_vec(rot, R_1, diff(E, S)), sign_s, sub[0]
    )
    y = rotate(w1, c1, -s1, mat_t_vec(rot, R_1, diff(p, E)))
    y = rotate(w2, c2, -s2, mat_t_vec(rot, R_2, y))
    gap_e, q3, _, _, q4, _, _ = two_axes(
        row(vec, V_W3), row(vec, V_W4P), row(vec, V_P4), mat_t_vec(rot, R_3, y), sign_e, sub[1]
    )
    return (q1, q2, q3, q4), gap_s + gap_e


@inline
def margin(q, lower, upper, gap):  # pragma: no cover - jitted
    """Signed distance of ``q`` inside the limits (rad): >= 0 exactly when in limits.

    ``-margin`` is the largest violation of a limit; a swivel angle whose
    subproblem has no root (``gap > 0``) gets a large negative margin.
    """
    m0 = min(q[0] - lower[0], upper[0] - q[0])
    m1 = min(q[1] - lower[1], upper[1] - q[1])
    m2 = min(q[2] - lower[2], upper[2] - q[2])
    m3 = min(q[3] - lower[3], upper[3] - q[3])
    m = min(min(m0, m1), min(m2, m3))
    no_root = np.float64(gap > 0.0)
    return m - no_root * (m + _NO_ROOT_PENALTY + gap)


@inline
def distance2(q, q_pref):  # pragma: no cover - jitted
    """Squared joint-space distance ``|q - q_pref|^2`` (rad^2), the redundancy cost."""
    d0, d1, d2, d3 = q[0] - q_pref[0], q[1] - q_pref[1], q[2] - q_pref[2], q[3] - q_pref[3]
    return d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3
