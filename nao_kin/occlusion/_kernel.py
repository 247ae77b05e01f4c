"""numba kernel: does the segment camera -> marker pass through a primitive shape?

Every shape is given per frame by a few points in the base frame (computed by
the batched chain kernels, :mod:`nao_kin.chain`) and static sizes:

- :data:`SPHERE`: point 0 the centre; ``size[0]`` the radius;
- :data:`CYLINDER`: points 0 and 1 the centres of the two caps; ``size[0]``
  the radius, ``size[1]`` the length (a capsule is a cylinder and two spheres);
- :data:`BOX`: point 0 the centre, points 1, 2, 3 the centre plus the unit
  x, y, z axes of the box; ``size`` the half sizes.

The tests are exact intersections of a segment with the solid shapes (slab
clipping and the quadratic of a sphere or an infinite cylinder): the segment
``p0 + t d``, ``t`` in ``[0, 1]``, meets the shape iff the interval of ``t``
left after clipping is not empty. Exact options (no fast-math): the answer
is the same in every process.
"""

from __future__ import annotations

import math

import numba

from nao_kin._jit import EXACT_OPTIONS

SPHERE, CYLINDER, BOX = 0, 1, 2
#: Frames per block (split boundaries are multiples of it).
BLOCK = 256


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
def _hits(p0x, p0y, p0z, dx, dy, dz, pts, i, kind, first, size):  # pragma: no cover - jitted
    """Whether the segment ``p0 + t d`` meets shape ``kind`` at frame ``i``."""
    lo, hi = 0.0, 1.0
    cx = pts[i, first, 0]
    cy = pts[i, first, 1]
    cz = pts[i, first, 2]
    mx, my, mz = p0x - cx, p0y - cy, p0z - cz
    if kind == SPHERE:
        r = size[0]
        lo, hi = _quadratic(lo, hi, dx * dx + dy * dy + dz * dz, mx * dx + my * dy + mz * dz,
                            mx * mx + my * my + mz * mz - r * r)
    elif kind == CYLINDER:
        r, length = size[0], size[1]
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
            h = size[k]
            lo, hi = _slab(lo, hi, mx * ex + my * ey + mz * ez, dx * ex + dy * ey + dz * ez,
                           -h, h)
            if lo > hi:
                break
    return lo <= hi


@numba.njit(nogil=True, **EXACT_OPTIONS)
def first_hit(p_cam, p_marker, pts, kinds, firsts, sizes, owner, end_margin_m, out,
              start, stop):  # pragma: no cover - jitted
    """For the frames ``start:stop``, the first occluder the line of sight passes through.

    Parameters
    ----------
    p_cam, p_marker : ndarray, shape (n, 3), m
        The camera's optical centre and the marker, base frame.
    pts : ndarray, shape (n, n_points, 3), m
        The shapes' points (module docstring), base frame.
    kinds, firsts : ndarray of int64, shape (n_shapes,)
        Each shape's kind and the index of its first point in ``pts``.
    sizes : ndarray, shape (n_shapes, 3), m
    owner : ndarray of int64, shape (n_shapes,)
        The occluder (geometry object) each shape belongs to.
    end_margin_m : float
        The segment stops this far short of the marker.
    out : ndarray of int64, shape (n,)
        Written: the ``owner`` of the first shape hit, or -1 for a clear line.
    """
    for i in range(start, stop):
        p0x, p0y, p0z = p_cam[i, 0], p_cam[i, 1], p_cam[i, 2]
        dx = p_marker[i, 0] - p0x
        dy = p_marker[i, 1] - p0y
        dz = p_marker[i, 2] - p0z
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        out[i] = -1
        if dist <= end_margin_m:
            continue
        scale = (dist - end_margin_m) / dist
        dx, dy, dz = dx * scale, dy * scale, dz * scale
        for s in range(kinds.shape[0]):
            if _hits(p0x, p0y, p0z, dx, dy, dz, pts, i, kinds[s], firsts[s], sizes[s]):
                out[i] = owner[s]
                break


__all__ = ["BLOCK", "BOX", "CYLINDER", "SPHERE", "first_hit"]
