"""numba kernels of the babbling guard: postures and straight segments checked, FK inside.

Per posture the arm's joint frames are computed once (``T_j = T_{j-1} F_j
Rot(a_j, q_j)``, the :class:`~nao_kin.chain.SerialChain` of the longest arm
chain), every arm shape's points are placed from them, the fixed shapes'
working rows are filled once per call, and each pair is rejected by its
bounding spheres before any distance is computed; a posture stops at its
first pair within the margin, a segment at its first blocked sample. A
segment is sampled by conservative advancement (:func:`segments_free`): the
clearance bound at a sample says how far along the next may be. No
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

from nao_kin._jit import EXACT_OPTIONS, LOOP_OPTIONS
from nao_kin._rodrigues import axis_rotation
from nao_kin.selfcollision._kernel import (
    _BC,
    _BR,
    _H,
    _R,
    _SD,
    BOX,
    CAPSULE,
    CYLINDER,
    GOLDEN_STEPS,
    SPHERE,
    WORK,
    _apart,
    _basic,
    _box_box,
    _box_dist_t,
    box_coords,
    fill_shape,
    golden_start,
    golden_step,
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
    lo, hi, t1, t2, f1, f2 = golden_start(P0, P1, P2, D0, D1, D2, h0, h1, h2)
    for _ in range(GOLDEN_STEPS):
        if min(f1, f2) <= thr:
            return True
        if min(f1, f2) - length * (hi - lo) > thr:
            return False
        lo, hi, t1, t2, f1, f2 = golden_step(lo, hi, t1, t2, f1, f2, P0, P1, P2, D0, D1, D2,
                                             h0, h1, h2)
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
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = axis_rotation(
            axes[m, 0], axes[m, 1], axes[m, 2], c, s)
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
def _pose(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes, moving,
          F, P, V):  # pragma: no cover - jitted
    """The moving shapes' working rows ``V`` at posture ``q`` (the fixed ones filled once)."""
    _place(q, fixed_R, fixed_t, axes, point_joints, point_t, F, P)
    for s in range(kinds.shape[0]):
        if moving[s]:
            fill_shape(P, kinds[s], firsts[s], sizes[s], V, s)


@numba.njit(**EXACT_OPTIONS)
def _blocked(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes,
             moving, pair_a, pair_b, margin_m, F, P, V):  # pragma: no cover - jitted
    """Whether some pair is within ``margin_m`` at posture ``q`` (the conservative bound)."""
    _pose(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes, moving,
          F, P, V)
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
    _postures_free(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes,
                   moving, pair_a, pair_b, margin_m, out, F, P, V)


@numba.njit(nogil=True, **LOOP_OPTIONS)
def _postures_free(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes,
                   moving, pair_a, pair_b, margin_m, out, F, P, V):  # pragma: no cover
    """:func:`postures_free`'s loop, on its scratch (no allocation, no reference counting)."""
    for i in range(q.shape[0]):
        out[i] = not _blocked(q[i], fixed_R, fixed_t, axes, point_joints, point_t, kinds,
                              firsts, sizes, moving, pair_a, pair_b, margin_m, F, P, V)


@numba.njit(inline="always", **EXACT_OPTIONS)
def _gap(V, a, b):  # pragma: no cover - jitted
    """The gap between the bounding spheres of rows ``a`` and ``b`` (a lower bound, m)."""
    g0 = V[a, _BC] - V[b, _BC]
    g1 = V[a, _BC + 1] - V[b, _BC + 1]
    g2 = V[a, _BC + 2] - V[b, _BC + 2]
    return math.sqrt(g0 * g0 + g1 * g1 + g2 * g2) - V[a, _BR] - V[b, _BR]


@numba.njit(**EXACT_OPTIONS)
def row_bound(V, a, ka, b, kb, margin_m, stop):  # pragma: no cover - jitted
    """A lower bound on the distance of rows ``a``, ``b``, decided as :func:`row_within`.

    ``<= margin_m`` exactly when :func:`row_within` is True (then it is
    :func:`~nao_kin.selfcollision._kernel.row_distance`); otherwise some value
    ``> margin_m`` at most the true distance. A cheap pass comes first (the
    sphere and capsule views, box-box on the 6 face axes: all lower bounds);
    the full views (box-box on all 15 axes, the capsule-box searches) run only
    when it leaves the pair within the margin. The first view above ``stop``
    (``>= margin_m``) ends it.
    """
    best = -np.inf
    for full in range(2):
        for x in range(2 if ka == CYLINDER else 1):
            va = BOX if (ka == CYLINDER and x == 0) else (CAPSULE if ka == CYLINDER else ka)
            for y in range(2 if kb == CYLINDER else 1):
                vb = BOX if (kb == CYLINDER and y == 0) else (CAPSULE if kb == CYLINDER else kb)
                if va == BOX and vb == BOX:
                    d = _box_box(V, a, b, stop, 15 if full else 6)
                elif (va == CAPSULE and vb == BOX) or (va == BOX and vb == CAPSULE):
                    if not full:
                        continue
                    d = _basic(V, a, va, b, vb)
                elif full:
                    continue  # exact in the cheap pass already
                else:
                    d = _basic(V, a, va, b, vb)
                best = max(best, d)
                if best > stop:
                    return best
        if best > margin_m:
            return best
    return best


@numba.njit(**EXACT_OPTIONS)
def _advance(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes, moving,
             pair_a, pair_b, margin_m, slack_m, sweep, step_max, first, F, P,
             V):  # pragma: no cover - jitted
    """How far along a segment the next sample may be from posture ``q``, and its pair.

    ``sweep`` (n_shapes,), m: how far each shape's points can move over the
    whole segment (0 for the fixed ones). For pair ``p`` with distance bound
    ``d_p`` (the larger of its bounding-sphere gap and :func:`row_bound`) the
    step is ``(d_p - margin_m + slack_m) / (sweep_a + sweep_b)``; the result is
    the smallest, at most ``step_max``. Pair ``first`` is looked at first (the
    previous sample's limiting pair: the running minimum drops early); a pair
    whose bounding-sphere gap alone allows the running minimum is skipped.
    Returns ``(-1, p)`` when pair ``p`` is within ``margin_m``: exactly when
    :func:`_blocked` is True. ``(step, pair)`` otherwise, pair -1 when no pair
    limited the step below ``step_max``.
    """
    _pose(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes, moving,
          F, P, V)
    best = step_max
    which = -1
    n = pair_a.shape[0]
    for i in range(n):
        p = (i + first) % n
        a, b = pair_a[p], pair_b[p]
        rate = sweep[a] + sweep[b]
        g = _gap(V, a, b)
        if g > margin_m and g - margin_m + slack_m >= best * rate:
            continue  # clear, and its gap alone allows the running step
        stop = max(margin_m, margin_m - slack_m + best * rate)
        d = max(g, row_bound(V, a, kinds[a], b, kinds[b], margin_m, stop))
        if d <= margin_m:
            return -1.0, p
        if d - margin_m + slack_m < best * rate:
            best = (d - margin_m + slack_m) / rate
            which = p
    return best, which


@numba.njit(nogil=True, **EXACT_OPTIONS)
def segments_free(waypoints, sweep_m, tolerance_m, fixed_R, fixed_t, axes, point_joints,
                  point_t, kinds, firsts, sizes, moving, pair_a, pair_b, margin_m, out,
                  out_samples, out_at):  # pragma: no cover - jitted
    """``out[k]``: whether segment ``k``, ``w_k + f (w_{k+1} - w_k)``, ``f`` in [0, 1], is clear.

    Conservative advancement: from a clear sample at ``f`` the next is at
    ``f + min_p (d_p - margin_m + 2 tolerance_m) / S_p`` (or the end), ``d_p``
    each pair's distance bound there and ``S_p`` how far the pair's arm shape
    can move over the whole segment (``sweep_m``, the lever bound). The true
    distance ``D_p`` changes by at most ``S_p |df|``, so between two clear
    samples (``d_p > margin_m`` at both) it stays above
    ``(d_p,i + d_p,i+1 - S_p (f_{i+1} - f_i)) / 2 > margin_m - tolerance_m``.
    The segment is refused at its first sample within ``margin_m``. The end
    of a clear segment is the next one's start: checked once, the step found
    there with the next segment's sweep.

    Parameters
    ----------
    waypoints : ndarray, shape (m + 1, n_arm), rad
    sweep_m : ndarray, shape (m, n_shapes), m
        Per segment and shape, ``sum_k lever_sk |dq_k|`` (:func:`shape_levers_m`).
    tolerance_m : float, > 0
    out : ndarray of bool, shape (m,)
    out_samples : ndarray of int64, shape (m,)
        Written: the postures checked (a shared end counted with the earlier segment).
    out_at : ndarray, shape (m,)
        Written: the ``f`` of the blocking sample (1.0 where clear).
    """
    F, P, V = _scratch(fixed_R, point_joints, point_t, kinds, firsts, sizes, moving)
    _segments_free(waypoints, sweep_m, tolerance_m, fixed_R, fixed_t, axes, point_joints,
                   point_t, kinds, firsts, sizes, moving, pair_a, pair_b, margin_m, out,
                   out_samples, out_at, F, P, V, np.empty(waypoints.shape[1]))


@numba.njit(nogil=True, **LOOP_OPTIONS)
def _segments_free(waypoints, sweep_m, tolerance_m, fixed_R, fixed_t, axes, point_joints,
                   point_t, kinds, firsts, sizes, moving, pair_a, pair_b, margin_m, out,
                   out_samples, out_at, F, P, V, q):  # pragma: no cover - jitted
    """:func:`segments_free`'s loop, on its scratch (no allocation, no reference counting)."""
    n_arm = waypoints.shape[1]
    m = sweep_m.shape[0]
    closest = 0
    ahead = -1.0  # the first step of this segment, found at the previous one's end
    for k in range(m):
        f = 0.0
        n = 0
        free = True
        if ahead >= 0.0:
            f = 1.0 if ahead >= 1.0 else ahead
        while True:
            for j in range(n_arm):
                q[j] = waypoints[k + 1, j] if f >= 1.0 else \
                    waypoints[k, j] + f * (waypoints[k + 1, j] - waypoints[k, j])
            # at the end, the step is the next segment's first (same posture, same answer)
            last = f >= 1.0 and k + 1 < m
            step, p = _advance(q, fixed_R, fixed_t, axes, point_joints, point_t, kinds,
                               firsts, sizes, moving, pair_a, pair_b, margin_m,
                               2.0 * tolerance_m, sweep_m[k + 1] if last else sweep_m[k],
                               1.0 if last else 1.0 - f, closest, F, P, V)
            n += 1
            if p >= 0:
                closest = p
            if step < 0.0:
                free = False
                break
            if f >= 1.0:
                break
            f = 1.0 if step >= 1.0 - f else f + step
        ahead = step if free and k + 1 < m else -1.0
        out[k] = free
        out_samples[k] = n
        out_at[k] = f


def shape_levers_m(tables: tuple) -> np.ndarray:
    """Per shape and arm joint, how far a point of the shape can lie from the joint (m).

    Parameters
    ----------
    tables : tuple
        :meth:`~nao_kin.selfcollision.CollisionPairs.guard_tables`.

    Returns
    -------
    ndarray, shape (n_shapes, n_arm), m
        Row ``s``, column ``k``: the link offsets from joint ``k`` to the
        shape's points plus its extent (radius, or a box's half diagonal), 0
        where joint ``k`` does not move it (as
        :func:`~nao_kin.selfcollision.lever_arms_m`, shape by shape). A posture
        change ``dq`` moves no point of shape ``s`` by more than
        ``sum_k lever_sk |dq_k|``.
    """
    fixed_R, fixed_t, _, point_joints, point_t, kinds, firsts, sizes = tables[:8]
    links = np.linalg.norm(fixed_t, axis=1)
    out = np.zeros((len(kinds), fixed_R.shape[0]))
    for s, (kind, first, size) in enumerate(zip(kinds, firsts, sizes, strict=True)):
        capsule = kind == CAPSULE
        extent = float(size[0]) if kind in (CAPSULE, SPHERE) else float(np.linalg.norm(size))
        for p in ([first, first + 1] if capsule else [first]):
            m = int(point_joints[p])
            for k in range(m):
                reach = float(links[k + 1:m].sum() + np.linalg.norm(point_t[p])) + extent
                out[s, k] = max(out[s, k], reach)
    return out


__all__ = ["postures_free", "segments_free", "shape_levers_m"]
