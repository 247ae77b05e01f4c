"""numba kernel: does the segment camera -> marker pass through a primitive shape?

Every shape is given per frame by a few points in the base frame and static
sizes. The points are placed per frame, inside the kernel and only for the
frames tested (:func:`place_points`): the arm's link frames by one pass down
the arm's chain (the joints moving the deepest point), then each point from
its link frame; the points moved by no joint are constant. The shapes are:

- :data:`SPHERE`: point 0 the centre; ``size[0]`` the radius;
- :data:`CYLINDER`: points 0 and 1 the centres of the two caps; ``size[0]``
  the radius, ``size[1]`` the length (a capsule is a cylinder and two spheres);
- :data:`BOX`: point 0 the centre, points 1, 2, 3 the centre plus the unit
  x, y, z axes of the box; ``size`` the half sizes.

The tests are exact intersections of a segment with the solid shapes (slab
clipping and the quadratic of a sphere or an infinite cylinder): the segment
``p0 + t d``, ``t`` in ``[0, 1]``, meets the shape iff the interval of ``t``
left after clipping is not empty. A shape whose bounding sphere
(``bound_r`` around its centre) the segment misses is not tested further.
Exact options (no fast-math): the answer is the same in every process.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from nao_kin._jit import EXACT_OPTIONS
from nao_kin._rodrigues import axis_rotation

SPHERE, CYLINDER, BOX = 0, 1, 2
#: Frames per block (split boundaries are multiples of it).
BLOCK = 256


class OccluderArrays(NamedTuple):
    """:class:`~nao_kin.occlusion.shapes.Occluders`' tables as the kernels take them.

    The first four describe the shapes placed by the arm (or by no joint),
    whose points :func:`place_points` computes per frame from ``arm_*``,
    ``point_depth``, ``point_local`` and ``moving_points``; ``bound_r`` their
    bounding radii; the ``head_*`` ones the shapes moved by head joints, whose
    points ``head_points`` (shape (1, n, 3)) are fixed in their object's
    frame, placed per frame by :func:`object_pose`. See the attributes of
    :class:`~nao_kin.occlusion.shapes.Occluders`.
    """

    kinds: np.ndarray
    firsts: np.ndarray
    sizes: np.ndarray
    owner: np.ndarray
    head_kinds: np.ndarray
    head_firsts: np.ndarray
    head_sizes: np.ndarray
    head_owner: np.ndarray
    head_object: np.ndarray
    head_points: np.ndarray
    head_chain_R: np.ndarray
    head_chain_t: np.ndarray
    head_chain_axes: np.ndarray
    head_chain_n: np.ndarray
    head_end_R: np.ndarray
    head_end_t: np.ndarray
    arm_R: np.ndarray
    arm_t: np.ndarray
    arm_axes: np.ndarray
    arm_spec: np.ndarray
    point_depth: np.ndarray
    point_local: np.ndarray
    moving_points: np.ndarray
    bound_r: np.ndarray
    behind_marker: np.ndarray


def no_occluders() -> OccluderArrays:
    """Empty tables (occlusion off): the same types, so the loop compiles once."""
    i = np.zeros(0, dtype=np.int64)
    return OccluderArrays(i, i, np.zeros((0, 3)), i, i, i, np.zeros((0, 3)), i, i,
                          np.zeros((1, 0, 3)), np.zeros((0, 2, 3, 3)), np.zeros((0, 2, 3)),
                          np.zeros((0, 2, 3)), i, np.zeros((0, 3, 3)), np.zeros((0, 3)),
                          np.zeros((0, 3, 3)), np.zeros((0, 3)), np.zeros((0, 3)),
                          np.zeros((0, 3), dtype=np.int64), i, np.zeros((0, 3)), i,
                          np.zeros(0), np.zeros(0, dtype=np.bool_))


def bound_radii(kinds: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Each shape's bounding radius around its centre (m), a little widened for round-off."""
    r = np.where(kinds == SPHERE, sizes[:, 0],
                 np.where(kinds == CYLINDER, np.hypot(sizes[:, 0], 0.5 * sizes[:, 1]),
                          np.linalg.norm(sizes, axis=1)))
    return np.ascontiguousarray(r * (1.0 + 1e-9) + 1e-12, dtype=np.float64)


@numba.njit(inline="always", **EXACT_OPTIONS)
def scratch(depth, local, n_arm):  # pragma: no cover - jitted
    """Work arrays of :func:`place_points`: points (1, n_points, 3), link frames R, t.

    The points moved by no joint (``depth`` 0) are written once here.
    """
    pts = np.zeros((1, local.shape[0], 3))
    for k in range(local.shape[0]):
        if depth[k] == 0:
            for r in range(3):
                pts[0, k, r] = local[k, r]
    return pts, np.empty((n_arm + 1, 3, 3)), np.empty((n_arm + 1, 3))


@numba.njit(inline="always", **EXACT_OPTIONS)
def place_points(q, i, arm_R, arm_t, arm_axes, arm_spec, depth, local, moving, pts, Rs,
                 ts):  # pragma: no cover - jitted
    """The moving points of frame ``i`` (arm angles ``q[i]``) into ``pts[0]``, base frame.

    ``Rs[j], ts[j]`` become the arm's frame after ``j`` joints,
    ``F_1 Rot(a_1, q_1) ... F_j Rot(a_j, q_j)`` (as :class:`~nao_kin.chain.SerialChain`);
    a point of depth ``j`` is ``ts[j] + Rs[j] local``. ``arm_spec`` (:func:`joint_specs`)
    marks the identity placements ``F_j`` (skipped) and the axes along a base
    vector (the rotation turns two columns: a quarter of the general product).
    """
    for r in range(3):
        for c in range(3):
            Rs[0, r, c] = 1.0 if r == c else 0.0
        ts[0, r] = 0.0
    for j in range(arm_R.shape[0]):
        for r in range(3):
            x0, x1, x2 = Rs[j, r, 0], Rs[j, r, 1], Rs[j, r, 2]
            ts[j + 1, r] = ts[j, r] + x0 * arm_t[j, 0] + x1 * arm_t[j, 1] + x2 * arm_t[j, 2]
            if arm_spec[j, 2] == 1:  # F_j = I
                Rs[j + 1, r, 0], Rs[j + 1, r, 1], Rs[j + 1, r, 2] = x0, x1, x2
            else:
                for c in range(3):
                    Rs[j + 1, r, c] = (x0 * arm_R[j, 0, c] + x1 * arm_R[j, 1, c]
                                       + x2 * arm_R[j, 2, c])
        c, s = math.cos(q[i, j]), math.sin(q[i, j])
        a, b = arm_spec[j, 0], arm_spec[j, 1]
        if a >= 0:  # about +-e_k: columns a, b turn, s signed by the axis
            s *= arm_axes[j, 3 - a - b]
            for r in range(3):
                ca, cb = Rs[j + 1, r, a], Rs[j + 1, r, b]
                Rs[j + 1, r, a] = c * ca + s * cb
                Rs[j + 1, r, b] = c * cb - s * ca
        else:
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = axis_rotation(
                arm_axes[j, 0], arm_axes[j, 1], arm_axes[j, 2], c, s)
            for r in range(3):
                m0, m1, m2 = Rs[j + 1, r, 0], Rs[j + 1, r, 1], Rs[j + 1, r, 2]
                Rs[j + 1, r, 0] = m0 * r00 + m1 * r10 + m2 * r20
                Rs[j + 1, r, 1] = m0 * r01 + m1 * r11 + m2 * r21
                Rs[j + 1, r, 2] = m0 * r02 + m1 * r12 + m2 * r22
    for m in range(moving.shape[0]):
        k = moving[m]
        d = depth[k]
        lx, ly, lz = local[k, 0], local[k, 1], local[k, 2]
        for r in range(3):
            pts[0, k, r] = ts[d, r] + Rs[d, r, 0] * lx + Rs[d, r, 1] * ly + Rs[d, r, 2] * lz


def joint_specs(arm_R: np.ndarray, arm_axes: np.ndarray) -> np.ndarray:
    """Per arm joint ``(a, b, identity)`` for :func:`place_points`, int64 (n_arm, 3).

    About ``+-e_k`` (exactly) the rotation turns columns ``(a, b)`` =
    ``(1, 2)``, ``(2, 0)``, ``(0, 1)`` for ``k`` = 0, 1, 2; ``a = b = -1`` for
    any other axis; ``identity`` 1 where the joint's placement rotation is exactly I.
    """
    pairs = ((1, 2), (2, 0), (0, 1))
    spec = np.full((arm_axes.shape[0], 3), -1, dtype=np.int64)
    for j, axis in enumerate(arm_axes):
        nonzero = np.flatnonzero(axis != 0.0)
        if nonzero.size == 1 and abs(axis[nonzero[0]]) == 1.0:
            spec[j, :2] = pairs[nonzero[0]]
        spec[j, 2] = int(np.array_equal(arm_R[j], np.eye(3)))
    return spec


@numba.njit(inline="always", **EXACT_OPTIONS)
def _misses_bound(p0x, p0y, p0z, dx, dy, dz, inv_dd, pts, kind, first, r):  # pragma: no cover
    """Whether the segment passes farther than ``r`` from the shape's centre."""
    cx, cy, cz = pts[0, first, 0], pts[0, first, 1], pts[0, first, 2]
    if kind == CYLINDER:  # the middle of the axis
        cx = 0.5 * (cx + pts[0, first + 1, 0])
        cy = 0.5 * (cy + pts[0, first + 1, 1])
        cz = 0.5 * (cz + pts[0, first + 1, 2])
    wx, wy, wz = cx - p0x, cy - p0y, cz - p0z
    t = min(max((wx * dx + wy * dy + wz * dz) * inv_dd, 0.0), 1.0)
    ex, ey, ez = wx - t * dx, wy - t * dy, wz - t * dz
    return ex * ex + ey * ey + ez * ez > r * r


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
def _hits(p0x, p0y, p0z, dx, dy, dz, pts, i, kind, first, sizes, s):  # pragma: no cover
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
def object_pose(chain_R, chain_t, chain_axes, chain_n, end_R, end_t, k, pan, tilt, R,
                t):  # pragma: no cover - jitted
    """Head object ``k``'s frame (base frame) at head angles ``(pan, tilt)``, into ``R``, ``t``.

    ``F_1 Rot(a_1, pan) [F_2 Rot(a_2, tilt)] E`` (Rodrigues), as
    :class:`~nao_kin.chain.SerialChain` composes it.
    """
    for r in range(3):
        for c in range(3):
            R[r, c] = 1.0 if r == c else 0.0
        t[r] = 0.0
    for j in range(chain_n[k]):
        q = pan if j == 0 else tilt
        a0, a1, a2 = chain_axes[k, j, 0], chain_axes[k, j, 1], chain_axes[k, j, 2]
        c, s = math.cos(q), math.sin(q)
        v = 1.0 - c
        rot = ((c + v * a0 * a0, v * a0 * a1 - s * a2, v * a0 * a2 + s * a1),
               (v * a1 * a0 + s * a2, c + v * a1 * a1, v * a1 * a2 - s * a0),
               (v * a2 * a0 - s * a1, v * a2 * a1 + s * a0, c + v * a2 * a2))
        _compose(R, t, chain_R[k, j], chain_t[k, j])
        for r in range(3):  # R <- R rot
            x0, x1, x2 = R[r, 0], R[r, 1], R[r, 2]
            for cc in range(3):
                R[r, cc] = x0 * rot[0][cc] + x1 * rot[1][cc] + x2 * rot[2][cc]
    _compose(R, t, end_R[k], end_t[k])


@numba.njit(inline="always", **EXACT_OPTIONS)
def _compose(R, t, A, b):  # pragma: no cover - jitted
    """``(R, t) <- (R, t) (A, b)``: ``t += R b``, ``R = R A``."""
    for r in range(3):
        t[r] += R[r, 0] * b[0] + R[r, 1] * b[1] + R[r, 2] * b[2]
    for r in range(3):
        x0, x1, x2 = R[r, 0], R[r, 1], R[r, 2]
        for c in range(3):
            R[r, c] = x0 * A[0, c] + x1 * A[1, c] + x2 * A[2, c]


@numba.njit(inline="always", **EXACT_OPTIONS)
def blocked_arm(p0x, p0y, p0z, dx, dy, dz, q_arm, i, kinds, firsts, sizes, owner, arm_R, arm_t,
                arm_axes, arm_spec, depth, local, moving, bound_r, behind, pts, Rs, ts,
                front):  # pragma: no cover - jitted
    """The first arm (or fixed) occluder on the segment ``p0 + f d``, ``f`` in [0, 1], or -1.

    The arm's shapes are placed at ``q_arm[i]`` (:func:`place_points`, into
    the scratch ``pts``, ``Rs``, ``ts`` of :func:`scratch`). ``front`` says
    that ``p0`` lies in front of the marker's plane (the viewing-angle gate
    passed): the shapes wholly behind that plane (``behind``) cannot then be
    on the segment and are skipped, an exact shortcut. The tables are plain
    arrays (the callers unpack :class:`OccluderArrays` once, outside their
    frame loops: unpacking the tuple per frame cost more than the test).
    """
    found = -1
    if kinds.shape[0] > 0:
        place_points(q_arm, i, arm_R, arm_t, arm_axes, arm_spec, depth, local, moving, pts, Rs,
                     ts)
        inv_dd = 1.0 / (dx * dx + dy * dy + dz * dz)
        # every shape, no early exit: the loop compiles much faster than with a
        # return inside it (measured: about half the time per frame); hits are rare
        for s in range(kinds.shape[0]):
            if found < 0 and not (front and behind[s]) and not _misses_bound(
                    p0x, p0y, p0z, dx, dy, dz, inv_dd, pts, kinds[s], firsts[s], bound_r[s]):
                if _hits(p0x, p0y, p0z, dx, dy, dz, pts, 0, kinds[s], firsts[s], sizes, s):
                    found = owner[s]
    return found


@numba.njit(inline="always", **EXACT_OPTIONS)
def blocked_head(p0x, p0y, p0z, dx, dy, dz, head_kinds, head_firsts, head_sizes, head_owner,
                 head_object, head_points, chain_R, chain_t, chain_axes, chain_n, end_R, end_t,
                 pan, tilt, R, t):  # pragma: no cover - jitted
    """The first head-moved occluder on the segment ``p0 + f d``, or -1.

    The head objects are placed at ``(pan, tilt)`` (:func:`object_pose`), the
    segment moved into each one's frame; ``R`` (3, 3) and ``t`` (3,) are scratch.
    """
    found = -1
    placed = -1
    lx, ly, lz, ex, ey, ez = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    for s in range(head_kinds.shape[0]):
        k = head_object[s]
        if found < 0 and k != placed:  # the segment in object k's frame: R^T (p - t), R^T d
            object_pose(chain_R, chain_t, chain_axes, chain_n, end_R, end_t, k, pan, tilt, R, t)
            mx, my, mz = p0x - t[0], p0y - t[1], p0z - t[2]
            lx = R[0, 0] * mx + R[1, 0] * my + R[2, 0] * mz
            ly = R[0, 1] * mx + R[1, 1] * my + R[2, 1] * mz
            lz = R[0, 2] * mx + R[1, 2] * my + R[2, 2] * mz
            ex = R[0, 0] * dx + R[1, 0] * dy + R[2, 0] * dz
            ey = R[0, 1] * dx + R[1, 1] * dy + R[2, 1] * dz
            ez = R[0, 2] * dx + R[1, 2] * dy + R[2, 2] * dz
            placed = k
        if found < 0 and _hits(lx, ly, lz, ex, ey, ez, head_points, 0, head_kinds[s],
                               head_firsts[s], head_sizes, s):
            found = head_owner[s]
    return found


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


@numba.njit(nogil=True, **EXACT_OPTIONS)
def first_hit(p_cam, p_marker, q_arm, occ, q_head, end_margin_m, out,
              start, stop):  # pragma: no cover - jitted
    """For the frames ``start:stop``, the first occluder the line of sight passes through.

    Parameters
    ----------
    p_cam, p_marker : ndarray, shape (n, 3), m
        The camera's optical centre and the marker, base frame.
    q_arm : ndarray, shape (n, n_arm), rad
        The arm's angles, which place the shapes (module docstring).
    occ : OccluderArrays
    q_head : ndarray, shape (n, 2), rad
        Head angles, pan then tilt (any values when ``occ`` has no head objects).
    end_margin_m : float
        The segment stops this far short of the marker.
    out : ndarray of int64, shape (n,)
        Written: the ``owner`` of the first shape hit, or -1 for a clear line.
    """
    (kinds, firsts, sizes, owner, head_kinds, head_firsts, head_sizes, head_owner, head_object,
     head_points, chain_R, chain_t, chain_axes, chain_n, end_R, end_t, arm_R, arm_t, arm_axes,
     arm_spec, depth, local, moving, bound_r, behind) = occ
    R = np.empty((3, 3))
    t = np.empty(3)
    pts, Rs, ts = scratch(depth, local, arm_R.shape[0])
    for i in range(start, stop):
        p0x, p0y, p0z = p_cam[i, 0], p_cam[i, 1], p_cam[i, 2]
        dx, dy, dz, ok = sight_segment(p0x, p0y, p0z, p_marker[i, 0], p_marker[i, 1],
                                       p_marker[i, 2], end_margin_m)
        found = -1
        if ok:
            found = blocked_arm(p0x, p0y, p0z, dx, dy, dz, q_arm, i, kinds, firsts, sizes, owner,
                                arm_R, arm_t, arm_axes, arm_spec, depth, local, moving, bound_r,
                                behind, pts, Rs, ts, False)
        if ok and found < 0 and head_kinds.shape[0] > 0:
            found = blocked_head(p0x, p0y, p0z, dx, dy, dz, head_kinds, head_firsts, head_sizes,
                                 head_owner, head_object, head_points, chain_R, chain_t,
                                 chain_axes, chain_n, end_R, end_t, q_head[i, 0], q_head[i, 1],
                                 R, t)
        out[i] = found


__all__ = ["BLOCK", "BOX", "CYLINDER", "SPHERE", "OccluderArrays", "blocked_arm", "blocked_head",
           "bound_radii", "first_hit", "joint_specs", "no_occluders", "object_pose",
           "place_points", "scratch", "sight_segment"]
