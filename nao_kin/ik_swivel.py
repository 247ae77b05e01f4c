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
(:func:`nao_kin.ik_geometry._feasible_signs`). Angles come from ``atan2``, so
every posture is exact to round-off: its hand point is ``p``.
"""

from __future__ import annotations

import math

import numba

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
def sub(a, b):  # pragma: no cover - jitted
    """``a - b`` for 3-tuples."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@inline
def row(m, i):  # pragma: no cover - jitted
    """Row ``i`` of a (k, 3) array as a 3-tuple."""
    return (m[i, 0], m[i, 1], m[i, 2])


@inline
def mat_t_vec(rot, k, x):  # pragma: no cover - jitted
    """``rot[k]^T x``: a vector from a joint's parent frame into its own frame."""
    R = rot[k]
    return (
        R[0, 0] * x[0] + R[1, 0] * x[1] + R[2, 0] * x[2],
        R[0, 1] * x[0] + R[1, 1] * x[1] + R[2, 1] * x[2],
        R[0, 2] * x[0] + R[1, 2] * x[1] + R[2, 2] * x[2],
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
    the axis (the angle is then free).
    """
    y = dot(w, cross(u, v))
    x = dot(u, v) - dot(w, u) * dot(w, v)
    h = math.sqrt(x * x + y * y)
    if h > 0.0:
        return math.atan2(y, x), x / h, y / h
    return 0.0, 1.0, 0.0


@inline
def two_axes(w1, w2, p, q, sign):  # pragma: no cover - jitted
    """Angles with ``Rot(w1, t1) Rot(w2, t2) p = q`` (Paden-Kahan subproblem 2).

    The intermediate point ``z = Rot(w2, t2) p`` satisfies ``w1.z = w1.q``,
    ``w2.z = w2.p`` and ``|z| = |p|``: ``z = alpha w1 + beta w2 + gamma (w1 x w2)``
    with ``gamma = sign * sqrt(...)``.

    Returns
    -------
    gap : float
        0 when a root exists; else how far ``|p|^2`` is from reaching the
        two planes' line (the root is then the closest miss).
    t1, c1, s1, t2, c2, s2 : float
        The angles with their cosines and sines.
    """
    c12 = dot(w1, w2)
    w2p = dot(w2, p)
    w1q = dot(w1, q)
    den = c12 * c12 - 1.0
    alpha = (c12 * w2p - w1q) / den
    beta = (c12 * w1q - w2p) / den
    n = cross(w1, w2)
    pp = dot(p, p)
    g2 = (pp - alpha * alpha - beta * beta - 2.0 * alpha * beta * c12) / dot(n, n)
    gap = 0.0
    if g2 < 0.0:
        if g2 < -_GAP_TOL * pp:
            gap = -g2
        g2 = 0.0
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
    d = sub(p, S)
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
    R = rot[R_1]
    E = (
        vec[V_SHOULDER, 0] + R[0, 0] * upper[0] + R[0, 1] * upper[1] + R[0, 2] * upper[2],
        vec[V_SHOULDER, 1] + R[1, 0] * upper[0] + R[1, 1] * upper[1] + R[1, 2] * upper[2],
        vec[V_SHOULDER, 2] + R[2, 0] * upper[0] + R[2, 1] * upper[1] + R[2, 2] * upper[2],
    )
    d = sub(E, C)
    return math.atan2(dot(u2, d), dot(u1, d))


@_jit
def posture_at(vec, rot, p, C, rho, u1, u2, cphi, sphi, sign_s, sign_e, q_out):  # pragma: no cover
    """The posture with the elbow at swivel ``phi`` on the circle of target ``p``.

    Parameters
    ----------
    vec, rot : ndarray
        :attr:`ArmGeometry.vectors` and :attr:`ArmGeometry.rotations`.
    p, C, u1, u2 : 3-tuples
        Target (torso, m) and the circle from :func:`swivel_frame`.
    rho : float
    cphi, sphi : float
        ``cos(phi)``, ``sin(phi)``.
    sign_s, sign_e : float
        Root branches of the shoulder and elbow subproblems.
    q_out : ndarray, shape (4,)
        Written with the posture (rad), not yet checked against the limits.

    Returns
    -------
    float
        The subproblems' gap (0 when the posture is exact).
    """
    S = row(vec, V_SHOULDER)
    E = axpy(rho * cphi, u1, axpy(rho * sphi, u2, C))
    w1 = row(vec, V_W1)
    w2 = row(vec, V_W2)
    gap_s, q1, c1, s1, q2, c2, s2 = two_axes(
        w1, row(vec, V_W2P), row(vec, V_P2), mat_t_vec(rot, R_1, sub(E, S)), sign_s
    )
    y = rotate(w1, c1, -s1, mat_t_vec(rot, R_1, sub(p, E)))
    y = rotate(w2, c2, -s2, mat_t_vec(rot, R_2, y))
    gap_e, q3, _, _, q4, _, _ = two_axes(
        row(vec, V_W3), row(vec, V_W4P), row(vec, V_P4), mat_t_vec(rot, R_3, y), sign_e
    )
    q_out[0] = q1
    q_out[1] = q2
    q_out[2] = q3
    q_out[3] = q4
    return gap_s + gap_e


@inline
def margin(q, lower, upper, gap):  # pragma: no cover - jitted
    """Signed distance of ``q`` inside the limits (rad): >= 0 exactly when in limits.

    ``-margin`` is the largest violation of a limit; a swivel angle whose
    subproblem has no root (``gap > 0``) gets a large negative margin.
    """
    m = math.inf
    for j in range(4):
        m = min(m, q[j] - lower[j], upper[j] - q[j])
    if gap > 0.0:
        m = -(_NO_ROOT_PENALTY + gap)
    return m


@inline
def distance2(q, q_pref):  # pragma: no cover - jitted
    """Squared joint-space distance ``|q - q_pref|^2`` (rad^2), the redundancy cost."""
    s = 0.0
    for j in range(4):
        d = q[j] - q_pref[j]
        s += d * d
    return s
