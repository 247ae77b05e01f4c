"""numba: does a segment meet a primitive shape, and can it (the bounding-sphere test)?

Every shape is given per frame by a few points in one frame and static sizes
(:mod:`nao_kin.occlusion._placement` places them):

- :data:`SPHERE`: point 0 the centre; ``size[0]`` the radius;
- :data:`CYLINDER`: points 0 and 1 the centres of the two caps; ``size[0]``
  the radius, ``size[1]`` the length (a capsule is a cylinder and two spheres);
- :data:`BOX`: point 0 the centre, points 1, 2, 3 the centre plus the unit
  x, y, z axes of the box; ``size`` the half sizes.

The tests are exact intersections of a segment with the solid shapes (slab
clipping and the quadratic of a sphere or an infinite cylinder): the segment
``p0 + t d``, ``t`` in ``[0, 1]``, meets the shape iff the interval of ``t``
left after clipping is not empty. :func:`near` is the cheap rejection before
them: a segment farther than a shape's bounding radius (:func:`bound_radii`)
from its centre cannot meet it. Exact options (no fast-math): the answer is
the same in every process.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin._jit import EXACT_OPTIONS

SPHERE, CYLINDER, BOX = 0, 1, 2
#: Relative and absolute widening of the bounding radii (m): the centres the
#: rejection uses may come from the batched kinematics (fast-math, within
#: 1e-15 m of the exact ones), so the rejection stays conservative.
BOUND_WIDEN_REL, BOUND_WIDEN_ABS_M = 1e-9, 1e-12


def bound_radii(kinds: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Each shape's bounding radius around its centre (m), widened for round-off.

    The centre is point 0 (the middle of the axis for a cylinder).
    """
    r = np.where(kinds == SPHERE, sizes[:, 0],
                 np.where(kinds == CYLINDER, np.hypot(sizes[:, 0], 0.5 * sizes[:, 1]),
                          np.linalg.norm(sizes, axis=1)))
    return np.ascontiguousarray(r * (1.0 + BOUND_WIDEN_REL) + BOUND_WIDEN_ABS_M,
                                dtype=np.float64)


def shape_centres(kinds: np.ndarray, firsts: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Each shape's centre from its points in one frame (:func:`bound_radii`'s centre).

    Parameters
    ----------
    kinds, firsts : ndarray of int64, shape (n_shapes,)
    points : ndarray, shape (n_points, 3)
        The shapes' points, all of one shape in the same frame.

    Returns
    -------
    ndarray, shape (n_shapes, 3)
    """
    first = points[firsts].reshape(-1, 3)
    axis_end = points[np.minimum(firsts + 1, max(len(points) - 1, 0))].reshape(-1, 3)
    cylinder = (kinds == CYLINDER)[:, None]
    return np.ascontiguousarray(np.where(cylinder, 0.5 * (first + axis_end), first))


@numba.njit(inline="always", **EXACT_OPTIONS)
def near(p0x, p0y, p0z, dx, dy, dz, inv_dd, centres, s, r):  # pragma: no cover - jitted
    """Whether the segment passes within ``r`` of ``centres[s]`` (it may then meet shape ``s``)."""
    wx, wy, wz = centres[s, 0] - p0x, centres[s, 1] - p0y, centres[s, 2] - p0z
    t = min(max((wx * dx + wy * dy + wz * dz) * inv_dd, 0.0), 1.0)
    ex, ey, ez = wx - t * dx, wy - t * dy, wz - t * dz
    return ex * ex + ey * ey + ez * ez <= r * r


@numba.njit(inline="always", **EXACT_OPTIONS)
def _slab(lo, hi, o, d, a, b):  # pragma: no cover - jitted
    """``[lo, hi]`` narrowed to the ``t`` with ``a <= o + t d <= b``; empty when lo > hi."""
    if d == 0.0:
        if o < a or o > b:
            return 1.0, 0.0
        return lo, hi
    t1 = (a - o) / d
    t2 = (b - o) / d
    if t1 > t2:
        t1, t2 = t2, t1
    return max(lo, t1), min(hi, t2)


@numba.njit(inline="always", **EXACT_OPTIONS)
def _quadratic(lo, hi, a, b, c):  # pragma: no cover - jitted
    """``[lo, hi]`` narrowed to the ``t`` with ``a t^2 + 2 b t + c <= 0`` (``a >= 0``)."""
    if a == 0.0:
        return (lo, hi) if c <= 0.0 else (1.0, 0.0)
    disc = b * b - a * c
    if disc < 0.0:
        return 1.0, 0.0
    root = math.sqrt(disc)
    return max(lo, (-b - root) / a), min(hi, (-b + root) / a)


@numba.njit(inline="always", **EXACT_OPTIONS)
def hits(p0x, p0y, p0z, dx, dy, dz, pts, i, kind, first, sizes, s):  # pragma: no cover
    """Whether the segment ``p0 + t d`` meets shape ``kind`` (size ``sizes[s]``) at frame ``i``."""
    lo, hi = 0.0, 1.0
    cx = pts[i, first, 0]
    cy = pts[i, first, 1]
    cz = pts[i, first, 2]
    mx, my, mz = p0x - cx, p0y - cy, p0z - cz
    if kind == SPHERE:
        r = sizes[s, 0]
        lo, hi = _quadratic(lo, hi, dx * dx + dy * dy + dz * dz, mx * dx + my * dy + mz * dz,
                            mx * mx + my * my + mz * mz - r * r)
    elif kind == CYLINDER:
        r, length = sizes[s, 0], sizes[s, 1]
        ux = (pts[i, first + 1, 0] - cx) / length
        uy = (pts[i, first + 1, 1] - cy) / length
        uz = (pts[i, first + 1, 2] - cz) / length
        mu = mx * ux + my * uy + mz * uz
        du = dx * ux + dy * uy + dz * uz
        lo, hi = _slab(lo, hi, mu, du, 0.0, length)
        if lo <= hi:
            qx, qy, qz = dx - du * ux, dy - du * uy, dz - du * uz  # d across the axis
            wx, wy, wz = mx - mu * ux, my - mu * uy, mz - mu * uz  # p0 - A across the axis
            lo, hi = _quadratic(lo, hi, qx * qx + qy * qy + qz * qz,
                                qx * wx + qy * wy + qz * wz,
                                wx * wx + wy * wy + wz * wz - r * r)
    else:
        for k in range(3):
            ex = pts[i, first + 1 + k, 0] - cx
            ey = pts[i, first + 1 + k, 1] - cy
            ez = pts[i, first + 1 + k, 2] - cz
            h = sizes[s, k]
            lo, hi = _slab(lo, hi, mx * ex + my * ey + mz * ez, dx * ex + dy * ey + dz * ez,
                           -h, h)
            if lo > hi:
                break
    return lo <= hi


@numba.njit(inline="always", **EXACT_OPTIONS)
def sight_segment(p0x, p0y, p0z, qx, qy, qz, end_margin_m):  # pragma: no cover - jitted
    """The segment from ``p0`` to ``q`` stopped ``end_margin_m`` short: ``(d, ok)``.

    ``ok`` is False when ``q`` is within the margin of ``p0`` (nothing to test).
    """
    dx, dy, dz = qx - p0x, qy - p0y, qz - p0z
    dist = math.sqrt(dx * dx + dy * dy + dz * dz)
    if dist <= end_margin_m:
        return dx, dy, dz, False
    scale = (dist - end_margin_m) / dist
    return dx * scale, dy * scale, dz * scale, True


__all__ = ["BOX", "CYLINDER", "SPHERE", "bound_radii", "hits", "near", "shape_centres",
           "sight_segment"]
