"""numba kernel: lower bounds on the distances between pairs of primitive shapes.

Every object is given per frame by a few points in the base frame (as in
:mod:`nao_kin.occlusion._segment`) and static sizes:

- :data:`SPHERE`: point 0 the centre; ``size[0]`` the radius;
- :data:`CAPSULE`: points 0 and 1 the ends of the axis; ``size[0]`` the radius;
- :data:`BOX`: point 0 the centre, points 1, 2, 3 the centre plus the unit x,
  y, z axes; ``size`` the half sizes;
- :data:`CYLINDER`: points as a box's (its axis the z axis); ``size[0]`` the
  radius, ``size[1]`` the half length. It is checked through two shapes that
  contain it, the capsule around it (same axis and radius) and its bounding
  box, and the larger of the two bounds is kept: conservative, by at most
  ``0.41 r`` off the rim (where both views stick out).

Distances (m, negative or 0 when the shapes touch or overlap):

- sphere-sphere, sphere-capsule, capsule-capsule, sphere-box: exact (closest
  points of two segments, of a point and a box);
- capsule-box: the distance from the capsule's axis to the box, minus the
  radius; the distance from a point of the axis to the box is convex along
  the axis, minimised by golden-section search to :data:`GOLDEN_STEPS` steps
  (the remaining interval is below 1e-9 of the axis length);
- box-box: the largest gap between the two boxes' projections on the 15
  separating axes of the two boxes: exact when the closest features are a
  face and anything, otherwise below the true distance (never above it), so
  ``distance <= margin`` is conservative.

Every result is thus at most the true distance (a lower bound) and a pair is
flagged when it is ``<= margin``. A cheap bounding-sphere test skips pairs
farther apart than the margin. Exact options (no fast-math).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin._jit import EXACT_OPTIONS

SPHERE, CAPSULE, BOX, CYLINDER = 0, 1, 2, 3
#: Golden-section steps of the capsule-box search (0.618^45 < 1e-9).
GOLDEN_STEPS = 45
_INV_PHI = 0.6180339887498949


# Per-shape working rows (``V[s]``), filled once per posture from the shape's points:
# the view of a sphere / capsule (start, direction, radius), of a box (centre, axes,
# half sizes) and the bounding sphere. A cylinder fills both views.
_SP, _SD, _C, _AX, _H, _R, _BC, _BR = 0, 3, 6, 9, 18, 21, 22, 25
#: Columns of the working rows.
WORK = 26


@numba.njit(inline="always", **EXACT_OPTIONS)
def _clamp01(x):  # pragma: no cover - jitted
    return 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)


@numba.njit(**EXACT_OPTIONS)
def fill_shape(P, kind, first, size, V, s):  # pragma: no cover - jitted
    """Write shape ``s``'s working row ``V[s]`` from its points ``P[first:]`` (no allocation)."""
    if kind == SPHERE or kind == CAPSULE:
        for k in range(3):
            V[s, _SP + k] = P[first, k]
            V[s, _SD + k] = 0.0
        V[s, _R] = size[0]
        if kind == SPHERE:
            for k in range(3):
                V[s, _BC + k] = P[first, k]
            V[s, _BR] = size[0]
            return
        dd = 0.0
        for k in range(3):
            d = P[first + 1, k] - P[first, k]
            V[s, _SD + k] = d
            V[s, _BC + k] = 0.5 * (P[first, k] + P[first + 1, k])
            dd += d * d
        V[s, _BR] = 0.5 * math.sqrt(dd) + size[0]
        return
    for k in range(3):
        V[s, _C + k] = P[first, k]
        V[s, _BC + k] = P[first, k]
        for j in range(3):
            V[s, _AX + 3 * j + k] = P[first + 1 + j, k] - P[first, k]
    if kind == BOX:
        for k in range(3):
            V[s, _H + k] = size[k]
        V[s, _R] = 0.0
        V[s, _BR] = math.sqrt(size[0] ** 2 + size[1] ** 2 + size[2] ** 2)
        return
    r, h = size[0], size[1]  # cylinder: the capsule around it, and its box
    for k in range(3):
        a2 = V[s, _AX + 6 + k]
        V[s, _SP + k] = P[first, k] - h * a2
        V[s, _SD + k] = 2.0 * h * a2
    V[s, _H], V[s, _H + 1], V[s, _H + 2] = r, r, h
    V[s, _R] = r
    V[s, _BR] = math.sqrt(r ** 2 + h ** 2)


@numba.njit(**EXACT_OPTIONS)
def _segment_segment(V, a, b):  # pragma: no cover - jitted
    """Distance between the segments ``SP + s SD`` of rows ``a`` and ``b``, s, t in [0, 1]."""
    r0 = V[a, _SP] - V[b, _SP]
    r1 = V[a, _SP + 1] - V[b, _SP + 1]
    r2 = V[a, _SP + 2] - V[b, _SP + 2]
    p0, p1, p2 = V[a, _SD], V[a, _SD + 1], V[a, _SD + 2]
    q0, q1, q2 = V[b, _SD], V[b, _SD + 1], V[b, _SD + 2]
    A = p0 * p0 + p1 * p1 + p2 * p2
    E = q0 * q0 + q1 * q1 + q2 * q2
    F = q0 * r0 + q1 * r1 + q2 * r2
    if A <= 1e-300 and E <= 1e-300:
        return math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    if A <= 1e-300:
        s, t = 0.0, _clamp01(F / E)
    else:
        c = p0 * r0 + p1 * r1 + p2 * r2
        if E <= 1e-300:
            s, t = _clamp01(-c / A), 0.0
        else:
            bb = p0 * q0 + p1 * q1 + p2 * q2
            den = A * E - bb * bb
            s = _clamp01((bb * F - c * E) / den) if den > 1e-300 else 0.0
            t = (bb * s + F) / E
            if t < 0.0:
                t, s = 0.0, _clamp01(-c / A)
            elif t > 1.0:
                t, s = 1.0, _clamp01((bb - c) / A)
    w0 = r0 + s * p0 - t * q0
    w1 = r1 + s * p1 - t * q1
    w2 = r2 + s * p2 - t * q2
    return math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)


@numba.njit(**EXACT_OPTIONS)
def _point_box(V, a, b):  # pragma: no cover - jitted
    """Distance from row ``a``'s point ``SP`` to row ``b``'s solid box (0 inside)."""
    out = 0.0
    for k in range(3):
        u = 0.0
        for j in range(3):
            u += (V[a, _SP + j] - V[b, _C + j]) * V[b, _AX + 3 * k + j]
        g = abs(u) - V[b, _H + k]
        if g > 0.0:
            out += g * g
    return math.sqrt(out)


@numba.njit(inline="always", **EXACT_OPTIONS)
def _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t):  # pragma: no cover - jitted
    """Distance to the box of the point ``P + t D`` in box coordinates."""
    out = 0.0
    g = abs(P0 + t * D0) - h0
    if g > 0.0:
        out += g * g
    g = abs(P1 + t * D1) - h1
    if g > 0.0:
        out += g * g
    g = abs(P2 + t * D2) - h2
    if g > 0.0:
        out += g * g
    return math.sqrt(out)


@numba.njit(inline="always", **EXACT_OPTIONS)
def box_coords(V, a, b):  # pragma: no cover - jitted
    """Row ``a``'s segment start ``P`` and direction ``D`` in row ``b``'s box frame."""
    e0 = V[a, _SP] - V[b, _C]
    e1 = V[a, _SP + 1] - V[b, _C + 1]
    e2 = V[a, _SP + 2] - V[b, _C + 2]
    d0, d1, d2 = V[a, _SD], V[a, _SD + 1], V[a, _SD + 2]
    x = _AX
    return (e0 * V[b, x] + e1 * V[b, x + 1] + e2 * V[b, x + 2],
            e0 * V[b, x + 3] + e1 * V[b, x + 4] + e2 * V[b, x + 5],
            e0 * V[b, x + 6] + e1 * V[b, x + 7] + e2 * V[b, x + 8],
            d0 * V[b, x] + d1 * V[b, x + 1] + d2 * V[b, x + 2],
            d0 * V[b, x + 3] + d1 * V[b, x + 4] + d2 * V[b, x + 5],
            d0 * V[b, x + 6] + d1 * V[b, x + 7] + d2 * V[b, x + 8])


@numba.njit(inline="always", **EXACT_OPTIONS)
def golden_start(P0, P1, P2, D0, D1, D2, h0, h1, h2):  # pragma: no cover - jitted
    """The golden-section bracket ``[0, 1]`` of the segment-to-box distance and its two points.

    Returns ``(lo, hi, t1, t2, f1, f2)`` as :func:`golden_step` takes them.
    """
    lo, hi = 0.0, 1.0
    t1 = hi - _INV_PHI * (hi - lo)
    t2 = lo + _INV_PHI * (hi - lo)
    return (lo, hi, t1, t2, _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t1),
            _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t2))


@numba.njit(inline="always", **EXACT_OPTIONS)
def golden_step(lo, hi, t1, t2, f1, f2, P0, P1, P2, D0, D1, D2, h0, h1,
                h2):  # pragma: no cover - jitted
    """One golden-section step of the segment-to-box distance along ``t`` in ``[lo, hi]``.

    ``f1, f2`` are the distances at ``t1 < t2``; the bracket keeps the smaller
    one and a new point is evaluated. Returns ``(lo, hi, t1, t2, f1, f2)``.
    """
    if f1 <= f2:
        hi, t2, f2 = t2, t1, f1
        t1 = hi - _INV_PHI * (hi - lo)
        f1 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t1)
    else:
        lo, t1, f1 = t1, t2, f2
        t2 = lo + _INV_PHI * (hi - lo)
        f2 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t2)
    return lo, hi, t1, t2, f1, f2


@numba.njit(**EXACT_OPTIONS)
def _segment_box(V, a, b):  # pragma: no cover - jitted
    """Distance from row ``a``'s segment to row ``b``'s solid box (golden section, convex)."""
    P0, P1, P2, D0, D1, D2 = box_coords(V, a, b)
    h0, h1, h2 = V[b, _H], V[b, _H + 1], V[b, _H + 2]
    lo, hi, t1, t2, f1, f2 = golden_start(P0, P1, P2, D0, D1, D2, h0, h1, h2)
    for _ in range(GOLDEN_STEPS):
        lo, hi, t1, t2, f1, f2 = golden_step(lo, hi, t1, t2, f1, f2, P0, P1, P2, D0, D1, D2,
                                             h0, h1, h2)
        if f1 == 0.0 or f2 == 0.0:
            return 0.0
    return min(f1, f2, _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, 0.0),
               _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, 1.0))


@numba.njit(inline="always", **EXACT_OPTIONS)
def _project(V, s, x0, x1, x2):  # pragma: no cover - jitted
    """Half extent of row ``s``'s box along the unit axis ``x``."""
    out = 0.0
    for k in range(3):
        o = _AX + 3 * k
        out += V[s, _H + k] * abs(V[s, o] * x0 + V[s, o + 1] * x1 + V[s, o + 2] * x2)
    return out


@numba.njit(**EXACT_OPTIONS)
def _box_box(V, a, b, stop=np.inf, n_axes=15):  # pragma: no cover - jitted
    """The largest projection gap over the 15 separating axes (<= the true distance).

    The search ends at the first gap above ``stop`` (returned; the answer to
    "is it ``<= stop``" is that of the full search). ``n_axes=6``: the face
    axes only (cheaper, still a lower bound, at most the full answer).
    """
    t0 = V[b, _C] - V[a, _C]
    t1 = V[b, _C + 1] - V[a, _C + 1]
    t2 = V[b, _C + 2] - V[a, _C + 2]
    best = -1e300
    for n in range(n_axes):
        if n < 6:
            o = _AX + 3 * (n if n < 3 else n - 3)
            s = a if n < 3 else b
            x0, x1, x2 = V[s, o], V[s, o + 1], V[s, o + 2]
        else:
            i = _AX + 3 * ((n - 6) // 3)
            j = _AX + 3 * ((n - 6) % 3)
            u0, u1, u2 = V[a, i], V[a, i + 1], V[a, i + 2]
            w0, w1, w2 = V[b, j], V[b, j + 1], V[b, j + 2]
            x0 = u1 * w2 - u2 * w1
            x1 = u2 * w0 - u0 * w2
            x2 = u0 * w1 - u1 * w0
            norm = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
            if norm < 1e-9:
                continue
            x0, x1, x2 = x0 / norm, x1 / norm, x2 / norm
        gap = abs(t0 * x0 + t1 * x1 + t2 * x2) - _project(V, a, x0, x1, x2) \
            - _project(V, b, x0, x1, x2)
        if gap > best:
            best = gap
            if gap > stop:
                return best
    return best


@numba.njit(**EXACT_OPTIONS)
def _basic(V, a, ka, b, kb):  # pragma: no cover - jitted
    """Lower bound between the views ``ka`` of row ``a`` and ``kb`` of row ``b`` (SPHERE,
    CAPSULE or BOX)."""
    if ka > kb:
        a, ka, b, kb = b, kb, a, ka
    if kb == SPHERE:
        g0 = V[a, _SP] - V[b, _SP]
        g1 = V[a, _SP + 1] - V[b, _SP + 1]
        g2 = V[a, _SP + 2] - V[b, _SP + 2]
        return math.sqrt(g0 * g0 + g1 * g1 + g2 * g2) - V[a, _R] - V[b, _R]
    if kb == CAPSULE:
        return _segment_segment(V, a, b) - V[a, _R] - V[b, _R]
    if ka == SPHERE:
        return _point_box(V, a, b) - V[a, _R]
    if ka == CAPSULE:
        return _segment_box(V, a, b) - V[a, _R]
    return _box_box(V, a, b)


@numba.njit(**EXACT_OPTIONS)
def row_distance(V, a, ka, b, kb):  # pragma: no cover - jitted
    """The distance lower bound (module docstring) between the shapes of rows ``a``, ``b``.

    The largest of the bounds between the shapes' views (each view contains its shape).
    """
    best = -np.inf
    for x in range(2 if ka == CYLINDER else 1):
        va = CAPSULE if (ka == CYLINDER and x == 0) else (BOX if ka == CYLINDER else ka)
        for y in range(2 if kb == CYLINDER else 1):
            vb = CAPSULE if (kb == CYLINDER and y == 0) else (BOX if kb == CYLINDER else kb)
            d = _basic(V, a, va, b, vb)
            if d > best:
                best = d
    return best


@numba.njit(inline="always", **EXACT_OPTIONS)
def _apart(V, a, b, margin_m):  # pragma: no cover - jitted
    """Whether the bounding spheres of rows ``a`` and ``b`` are more than ``margin_m`` apart."""
    g0 = V[a, _BC] - V[b, _BC]
    g1 = V[a, _BC + 1] - V[b, _BC + 1]
    g2 = V[a, _BC + 2] - V[b, _BC + 2]
    return math.sqrt(g0 * g0 + g1 * g1 + g2 * g2) - V[a, _BR] - V[b, _BR] > margin_m


@numba.njit(**EXACT_OPTIONS)
def pair_distance(pts, i, k1, f1, s1, k2, f2, s2):  # pragma: no cover - jitted
    """The distance lower bound between two shapes at frame ``i`` of ``pts`` (n, n_points, 3)."""
    V = np.empty((2, WORK))
    fill_shape(pts[i], k1, f1, s1, V, 0)
    fill_shape(pts[i], k2, f2, s2, V, 1)
    return row_distance(V, 0, k1, 1, k2)


@numba.njit(nogil=True, **EXACT_OPTIONS)
def min_distances(pts, kinds, firsts, sizes, pair_a, pair_b, margin_m, out_d, out_pair,
                  start, stop):  # pragma: no cover - jitted
    """For frames ``start:stop``, the smallest pair distance (lower bound) and its pair.

    Pairs whose bounding spheres are more than ``margin_m`` apart are skipped
    (their distance counts as ``+inf``; they cannot be flagged).

    Parameters
    ----------
    pts : ndarray, shape (n, n_points, 3), m, base frame
    kinds, firsts : ndarray of int64, shape (n_shapes,)
    sizes : ndarray, shape (n_shapes, 3), m
    pair_a, pair_b : ndarray of int64, shape (n_pairs,)
        Shape indices of each pair.
    margin_m : float
    out_d : ndarray, shape (n,), m
        Written: the smallest distance, ``inf`` when every pair was skipped.
    out_pair : ndarray of int64, shape (n,)
        Written: the pair index of that distance, -1 when every pair was skipped.
    """
    V = np.empty((kinds.shape[0], WORK))
    for i in range(start, stop):
        for s in range(kinds.shape[0]):
            fill_shape(pts[i], kinds[s], firsts[s], sizes[s], V, s)
        best = np.inf
        which = -1
        for p in range(pair_a.shape[0]):
            a, b = pair_a[p], pair_b[p]
            if _apart(V, a, b, margin_m):
                continue
            d = row_distance(V, a, kinds[a], b, kinds[b])
            if d < best:
                best = d
                which = p
        out_d[i] = best
        out_pair[i] = which
