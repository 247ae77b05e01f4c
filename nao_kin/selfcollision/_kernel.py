"""numba kernel: lower bounds on the distances between pairs of primitive shapes.

Every object is given per frame by a few points in the base frame (as in
:mod:`nao_kin.occlusion._kernel`) and static sizes:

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


@numba.njit(inline="always", **EXACT_OPTIONS)
def _clamp01(x):  # pragma: no cover - jitted
    return 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)


@numba.njit(**EXACT_OPTIONS)
def _segment_segment(p, d1, q, d2):  # pragma: no cover - jitted
    """Distance between segments ``p + s d1`` and ``q + t d2``, ``s, t`` in [0, 1]."""
    r = p - q
    a = d1 @ d1
    e = d2 @ d2
    f = d2 @ r
    if a <= 1e-300 and e <= 1e-300:
        return math.sqrt(r @ r)
    if a <= 1e-300:
        s, t = 0.0, _clamp01(f / e)
    else:
        c = d1 @ r
        if e <= 1e-300:
            s, t = _clamp01(-c / a), 0.0
        else:
            b = d1 @ d2
            den = a * e - b * b
            s = _clamp01((b * f - c * e) / den) if den > 1e-300 else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t, s = 0.0, _clamp01(-c / a)
            elif t > 1.0:
                t, s = 1.0, _clamp01((b - c) / a)
    w = r + s * d1 - t * d2
    return math.sqrt(w @ w)


@numba.njit(**EXACT_OPTIONS)
def _point_box(x, c, axes, half):  # pragma: no cover - jitted
    """Distance from point ``x`` to the solid box (0 inside)."""
    out = 0.0
    for k in range(3):
        u = (x - c) @ axes[k]
        g = abs(u) - half[k]
        if g > 0.0:
            out += g * g
    return math.sqrt(out)


@numba.njit(**EXACT_OPTIONS)
def _box_axes(pts, i, first):  # pragma: no cover - jitted
    c = pts[i, first].copy()
    axes = np.empty((3, 3))
    for k in range(3):
        axes[k] = pts[i, first + 1 + k] - c
    return c, axes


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


@numba.njit(**EXACT_OPTIONS)
def _segment_box(p, d, c, axes, half):  # pragma: no cover - jitted
    """Distance from the segment ``p + t d`` to the solid box (golden section, convex)."""
    P = np.empty(3)
    D = np.empty(3)
    for k in range(3):
        P[k] = (p[0] - c[0]) * axes[k, 0] + (p[1] - c[1]) * axes[k, 1] + (p[2] - c[2]) * axes[k, 2]
        D[k] = d[0] * axes[k, 0] + d[1] * axes[k, 1] + d[2] * axes[k, 2]
    P0, P1, P2, D0, D1, D2 = P[0], P[1], P[2], D[0], D[1], D[2]
    h0, h1, h2 = half[0], half[1], half[2]
    lo, hi = 0.0, 1.0
    t1 = hi - _INV_PHI * (hi - lo)
    t2 = lo + _INV_PHI * (hi - lo)
    f1 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t1)
    f2 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t2)
    for _ in range(GOLDEN_STEPS):
        if f1 <= f2:
            hi, t2, f2 = t2, t1, f1
            t1 = hi - _INV_PHI * (hi - lo)
            f1 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t1)
        else:
            lo, t1, f1 = t1, t2, f2
            t2 = lo + _INV_PHI * (hi - lo)
            f2 = _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, t2)
        if f1 == 0.0 or f2 == 0.0:
            return 0.0
    return min(f1, f2, _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, 0.0),
               _box_dist_t(P0, P1, P2, D0, D1, D2, h0, h1, h2, 1.0))


@numba.njit(**EXACT_OPTIONS)
def _box_box(c1, a1, h1, c2, a2, h2):  # pragma: no cover - jitted
    """The largest projection gap over the 15 separating axes (<= the true distance)."""
    t = c2 - c1
    best = -1e300
    for n in range(15):
        if n < 3:
            ax = a1[n]
        elif n < 6:
            ax = a2[n - 3]
        else:
            ax = np.cross(a1[(n - 6) // 3], a2[(n - 6) % 3])
            norm = math.sqrt(ax @ ax)
            if norm < 1e-9:
                continue
            ax = ax / norm
        r1 = 0.0
        r2 = 0.0
        for k in range(3):
            r1 += h1[k] * abs(a1[k] @ ax)
            r2 += h2[k] * abs(a2[k] @ ax)
        gap = abs(t @ ax) - r1 - r2
        if gap > best:
            best = gap
    return best


@numba.njit(**EXACT_OPTIONS)
def _bounding(pts, i, kind, first, size):  # pragma: no cover - jitted
    """Centre and radius of a sphere around the shape."""
    if kind == SPHERE:
        return pts[i, first], size[0]
    if kind == CAPSULE:
        a = pts[i, first]
        b = pts[i, first + 1]
        d = b - a
        return 0.5 * (a + b), 0.5 * math.sqrt(d @ d) + size[0]
    if kind == CYLINDER:
        return pts[i, first], math.sqrt(size[0] ** 2 + size[1] ** 2)
    return pts[i, first], math.sqrt(size[0] ** 2 + size[1] ** 2 + size[2] ** 2)


@numba.njit(**EXACT_OPTIONS)
def _basic(k1, p1, d1, c1, a1, h1, r1, k2, p2, d2, c2, a2, h2, r2):  # pragma: no cover
    """Lower bound between two basic shapes (SPHERE: p, r; CAPSULE: p, d, r; BOX: c, a, h)."""
    if k1 > k2:
        return _basic(k2, p2, d2, c2, a2, h2, r2, k1, p1, d1, c1, a1, h1, r1)
    if k2 == SPHERE:
        w = p1 - p2
        return math.sqrt(w @ w) - r1 - r2
    if k2 == CAPSULE:
        return _segment_segment(p1, d1, p2, d2) - r1 - r2
    if k1 == SPHERE:
        return _point_box(p1, c2, a2, h2) - r1
    if k1 == CAPSULE:
        return _segment_box(p1, d1, c2, a2, h2) - r1
    return _box_box(c1, a1, h1, c2, a2, h2)


@numba.njit(**EXACT_OPTIONS)
def _views(pts, i, kind, first, size):  # pragma: no cover - jitted
    """The basic shapes containing the shape: (kind, p, d, c, axes, half, r) of two views.

    A cylinder has two: the capsule around it and its bounding box; the others one
    (returned twice).
    """
    c = pts[i, first].copy()
    zero = np.zeros(3)
    if kind == SPHERE:
        v = (SPHERE, c, zero, c, np.eye(3), zero, size[0])
        return v, v
    if kind == CAPSULE:
        v = (CAPSULE, c, pts[i, first + 1] - c, c, np.eye(3), zero, size[0])
        return v, v
    axes = np.empty((3, 3))
    for k in range(3):
        axes[k] = pts[i, first + 1 + k] - c
    if kind == BOX:
        v = (BOX, c, zero, c, axes, size.copy(), 0.0)
        return v, v
    r, h = size[0], size[1]
    capsule = (CAPSULE, c - h * axes[2], 2.0 * h * axes[2], c, axes, zero, r)
    box = (BOX, c, zero, c, axes, np.array([r, r, h]), 0.0)
    return capsule, box


@numba.njit(**EXACT_OPTIONS)
def pair_distance(pts, i, k1, f1, s1, k2, f2, s2):  # pragma: no cover - jitted
    """The distance lower bound (module docstring) between two shapes at frame ``i``.

    The largest of the bounds between the shapes' views (each view contains its shape).
    """
    va = _views(pts, i, k1, f1, s1)
    vb = _views(pts, i, k2, f2, s2)
    best = -np.inf
    for x in range(2 if k1 == CYLINDER else 1):
        for y in range(2 if k2 == CYLINDER else 1):
            a = va[x]
            b = vb[y]
            d = _basic(a[0], a[1], a[2], a[3], a[4], a[5], a[6],
                       b[0], b[1], b[2], b[3], b[4], b[5], b[6])
            if d > best:
                best = d
    return best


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
    for i in range(start, stop):
        best = np.inf
        which = -1
        for p in range(pair_a.shape[0]):
            a, b = pair_a[p], pair_b[p]
            ca, ra = _bounding(pts, i, kinds[a], firsts[a], sizes[a])
            cb, rb = _bounding(pts, i, kinds[b], firsts[b], sizes[b])
            g0 = ca[0] - cb[0]
            g1 = ca[1] - cb[1]
            g2 = ca[2] - cb[2]
            if math.sqrt(g0 * g0 + g1 * g1 + g2 * g2) - ra - rb > margin_m:
                continue
            d = pair_distance(pts, i, kinds[a], firsts[a], sizes[a],
                              kinds[b], firsts[b], sizes[b])
            if d < best:
                best = d
                which = p
        out_d[i] = best
        out_pair[i] = which


__all__ = ["BOX", "CAPSULE", "CYLINDER", "GOLDEN_STEPS", "SPHERE", "min_distances", "pair_distance"]
