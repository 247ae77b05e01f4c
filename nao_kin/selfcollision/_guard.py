"""numba kernels of the babbling guard: postures and straight segments checked, FK inside.

Per posture the arm's joint frames are computed once (``T_j = T_{j-1} F_j
Rot(a_j, q_j)``, the :class:`~nao_kin.chain.SerialChain` of the longest arm
chain), every arm shape's points are placed from them, the fixed shapes'
working rows are filled once per call, and each pair is rejected by its
bounding spheres before any distance is computed; a posture stops at its
first pair within the margin, a segment at its first blocked sample. No
allocation inside the loops.

The tables (:meth:`nao_kin.selfcollision.CollisionPairs.guard_tables`):

- ``fixed_R`` (n_arm, 3, 3), ``fixed_t`` (n_arm, 3), ``axes`` (n_arm, 3): the arm chain;
- ``point_joints`` (n_points,) int64: how many arm joints move each point (0: fixed);
- ``point_t`` (n_points, 3): the point in that joint's frame (the base frame for 0);
- the shape table and pairs of :func:`nao_kin.selfcollision._kernel.min_distances`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin._jit import EXACT_OPTIONS
from nao_kin.selfcollision._kernel import (
    _H,
    _INV_PHI,
    _R,
    _SD,
    BOX,
    CAPSULE,
    CYLINDER,
    GOLDEN_STEPS,
    WORK,
    _apart,
    _basic,
    _box_box,
    _box_dist_t,
    box_coords,
    fill_shape,
)


@numba.njit(**EXACT_OPTIONS)
def _segment_box_within(V, a, b, thr):  # pragma: no cover - jitted
    """Whether :func:`_segment_box` ``<= thr``, the search stopped as soon as it is decided.

    The golden-section minimum never rises, so a value ``<= thr`` decides "yes";
    the distance is 1-Lipschitz along the axis (length ``L``) and convex, so the
    minimum is at least ``min(f1, f2) - L (hi - lo)``: above ``thr`` decides "no".
    The answer is the one of the full search.
    """
    d0, d1, d2 = V[a, _SD], V[a, _SD + 1], V[a, _SD + 2]
    length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    P0, P1, P2, D0, D1, D2 = box_coords(V, a, b)
    h0, h1, h2 = V[b, _H], V[b, _H + 1], V[b, _H + 2]
    if _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, 0.5) - 0.5 * length > thr:
        return False  # the whole segment is farther than thr
    lo, hi = 0.0, 1.0
    t1 = hi - _INV_PHI * (hi - lo)
    t2 = lo + _INV_PHI * (hi - lo)
    f1 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t1)
    f2 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t2)
    for _ in range(GOLDEN_STEPS):
        if min(f1, f2) <= thr:
            return True
        if min(f1, f2) - length * (hi - lo) > thr:
            return False
        if f1 <= f2:
            hi, t2, f2 = t2, t1, f1
            t1 = hi - _INV_PHI * (hi - lo)
            f1 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t1)
        else:
            lo, t1, f1 = t1, t2, f2
            t2 = lo + _INV_PHI * (hi - lo)
            f2 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t2)
        if f1 == 0.0 or f2 == 0.0:
            return 0.0 <= thr
    return min(f1, f2, _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, 0.0),
               _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, 1.0)) <= thr


@numba.njit(**EXACT_OPTIONS)
def _basic_within(V, a, ka, b, kb, margin_m):  # pragma: no cover - jitted
    """Whether :func:`_basic` ``<= margin_m`` (the capsule-box search stopped early)."""
    if ka > kb:
        a, ka, b, kb = b, kb, a, ka
    if ka == CAPSULE and kb == BOX:
        return _segment_box_within(V, a, b, margin_m + V[a, _R])
    if ka == BOX:
        return _box_box(V, a, b, margin_m) <= margin_m
    return _basic(V, a, ka, b, kb) <= margin_m


@numba.njit(**EXACT_OPTIONS)
def row_within(V, a, ka, b, kb, margin_m):  # pragma: no cover - jitted
    """Whether :func:`row_distance` ``<= margin_m``: every view within it.

    A cylinder's box view (cheap) is tried before its capsule view, and the
    first view beyond the margin decides.
    """
    for x in range(2 if ka == CYLINDER else 1):
        va = BOX if (ka == CYLINDER and x == 0) else (CAPSULE if ka == CYLINDER else ka)
        for y in range(2 if kb == CYLINDER else 1):
            vb = BOX if (kb == CYLINDER and y == 0) else (CAPSULE if kb == CYLINDER else kb)
            if not _basic_within(V, a, va, b, vb, margin_m):
                return False
    return True


@numba.njit(**EXACT_OPTIONS)
def _place(q, fixed_R, fixed_t, axes, point_joints, point_t, F, P):  # pragma: no cover
    """The arm points ``P`` (n_points, 3) at posture ``q``; ``F`` (n_arm + 1, 3, 4) scratch."""
    n = fixed_R.shape[0]
    for j in range(3):
        for k in range(3):
            F[0, j, k] = 1.0 if j == k else 0.0
        F[0, j, 3] = 0.0
    for m in range(n):
        c, s = math.cos(q[m]), math.sin(q[m])
        x, y, z = axes[m, 0], axes[m, 1], axes[m, 2]
        v = 1.0 - c
        r00, r01, r02 = c + x * x * v, x * y * v - z * s, x * z * v + y * s
        r10, r11, r12 = y * x * v + z * s, c + y * y * v, y * z * v - x * s
        r20, r21, r22 = z * x * v - y * s, z * y * v + x * s, c + z * z * v
        for j in range(3):
            # row j of R_{m} F_{m+1}: then times Rot
            g0 = F[m, j, 0] * fixed_R[m, 0, 0] + F[m, j, 1] * fixed_R[m, 1, 0] \
                + F[m, j, 2] * fixed_R[m, 2, 0]
            g1 = F[m, j, 0] * fixed_R[m, 0, 1] + F[m, j, 1] * fixed_R[m, 1, 1] \
                + F[m, j, 2] * fixed_R[m, 2, 1]
            g2 = F[m, j, 0] * fixed_R[m, 0, 2] + F[m, j, 1] * fixed_R[m, 1, 2] \
                + F[m, j, 2] * fixed_R[m, 2, 2]
            F[m + 1, j, 0] = g0 * r00 + g1 * r10 + g2 * r20
            F[m + 1, j, 1] = g0 * r01 + g1 * r11 + g2 * r21
            F[m + 1, j, 2] = g0 * r02 + g1 * r12 + g2 * r22
            F[m + 1, j, 3] = F[m, j, 3] + F[m, j, 0] * fixed_t[m, 0] \
                + F[m, j, 1] * fixed_t[m, 1] + F[m, j, 2] * fixed_t[m, 2]
    for p in range(point_joints.shape[0]):
        m = point_joints[p]
        if m == 0:
            continue
        for j in range(3):
            P[p, j] = F[m, j, 3] + F[m, j, 0] * point_t[p, 0] + F[m, j, 1] * point_t[p, 1] \
                + F[m, j, 2] * point_t[p, 2]


@numba.njit(**EXACT_OPTIONS)
def _blocked(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes,
             moving, pair_a, pair_b, margin_m, F, P, V):  # pragma: no cover - jitted
    """Whether some pair is within ``margin_m`` at posture ``q`` (the conservative bound)."""
    _place(q, fixed_R, fixed_t, axes, point_joints, point_t, F, P)
    for s in range(kinds.shape[0]):
        if moving[s]:
            fill_shape(P, kinds[s], firsts[s], sizes[s], V, s)
    for p in range(pair_a.shape[0]):
        a, b = pair_a[p], pair_b[p]
        if _apart(V, a, b, margin_m):
            continue
        if row_within(V, a, kinds[a], b, kinds[b], margin_m):
            return True
    return False


@numba.njit(**EXACT_OPTIONS)
def _scratch(fixed_R, point_joints, point_t, kinds, firsts, sizes, moving):  # pragma: no cover
    """The scratch arrays, with the fixed points and shapes filled once."""
    F = np.empty((fixed_R.shape[0] + 1, 3, 4))
    P = np.empty((point_joints.shape[0], 3))
    for p in range(point_joints.shape[0]):
        for j in range(3):
            P[p, j] = point_t[p, j]
    V = np.empty((kinds.shape[0], WORK))
    for s in range(kinds.shape[0]):
        if not moving[s]:
            fill_shape(P, kinds[s], firsts[s], sizes[s], V, s)
    return F, P, V


@numba.njit(nogil=True, **EXACT_OPTIONS)
def postures_free(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes,
                  moving, pair_a, pair_b, margin_m, out):  # pragma: no cover - jitted
    """``out[i]``: whether posture ``q[i]`` (n, n_arm) keeps every pair beyond ``margin_m``."""
    F, P, V = _scratch(fixed_R, point_joints, point_t, kinds, firsts, sizes, moving)
    for i in range(q.shape[0]):
        out[i] = not _blocked(q[i], fixed_R, fixed_t, axes, point_joints, point_t, kinds,
                              firsts, sizes, moving, pair_a, pair_b, margin_m, F, P, V)


@numba.njit(nogil=True, **EXACT_OPTIONS)
def segments_free(waypoints, n_samples, fixed_R, fixed_t, axes, point_joints, point_t, kinds,
                  firsts, sizes, moving, pair_a, pair_b, margin_m, out):  # pragma: no cover
    """``out[k]``: whether the ``n_samples[k]`` postures ``w_k + (s / (n - 1)) (w_{k+1} - w_k)``,
    ``s = 0 .. n - 1``, of segment ``k`` all keep every pair beyond ``margin_m``.

    ``waypoints`` (m + 1, n_arm), ``n_samples`` (m,) int64 >= 2; a segment stops
    at its first blocked sample.
    """
    F, P, V = _scratch(fixed_R, point_joints, point_t, kinds, firsts, sizes, moving)
    n_arm = waypoints.shape[1]
    q = np.empty(n_arm)
    dq = np.empty(n_arm)
    for k in range(n_samples.shape[0]):
        for j in range(n_arm):
            dq[j] = waypoints[k + 1, j] - waypoints[k, j]
        n = n_samples[k]
        free = True
        for s in range(n):
            f = s / (n - 1)
            for j in range(n_arm):
                q[j] = waypoints[k, j] + f * dq[j]
            if _blocked(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts,
                        sizes, moving, pair_a, pair_b, margin_m, F, P, V):
                free = False
                break
        out[k] = free


__all__ = ["postures_free", "segments_free"]
