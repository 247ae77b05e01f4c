"""numba kernel: the first occluder on the segment camera -> marker.

The shapes and their tests are :mod:`nao_kin.occlusion._segment`'s; their
placement per frame :mod:`nao_kin.occlusion._placement`'s. Per frame the
segment is first held against every shape's bounding sphere, around a centre
from a table: constant for the shapes moved by no joint, from the batched
centres (:func:`~nao_kin.occlusion._placement.moving_centres`) for the arm's.
Only when a shape the arm moves passes that rejection are the arm's points
placed (:func:`~nao_kin.occlusion._placement.place_points`, exact options)
for the exact test; on babbling frames that is rare, and the trigonometry of
placing the arm was most of the gate's cost. Exact options (no fast-math):
the answer is the same in every process.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from nao_kin._jit import EXACT_OPTIONS, LOOP_OPTIONS
from nao_kin.occlusion._placement import object_pose, place_points, scratch
from nao_kin.occlusion._segment import hits, near, sight_segment

#: Frames per block (split boundaries are multiples of it).
BLOCK = 256


class OccluderArrays(NamedTuple):
    """:class:`~nao_kin.occlusion.shapes.Occluders`' tables as the kernels take them.

    The first four describe the shapes placed by the arm (or by no joint),
    whose points :func:`~nao_kin.occlusion._placement.place_points` computes
    per frame from ``arm_*``, ``point_depth``, ``point_local`` and
    ``moving_points``; ``bound_r`` their bounding radii; the ``head_*`` ones
    the shapes moved by head joints, whose points ``head_points`` (shape
    (1, n, 3)) are fixed in their object's frame, placed per frame by
    :func:`~nao_kin.occlusion._placement.object_pose`. The last five serve
    the rejection: ``shape_moves`` and ``moving_shapes`` the shapes the arm
    moves, ``shape_depth`` and ``centre_local`` each shape's centre in its
    last joint's frame (base frame for the fixed ones), ``arm_kinds`` the
    batched position kernel's joint kinds. See the attributes of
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
    shape_moves: np.ndarray
    moving_shapes: np.ndarray
    shape_depth: np.ndarray
    centre_local: np.ndarray
    arm_kinds: np.ndarray


def no_occluders() -> OccluderArrays:
    """Empty tables (occlusion off): the same types, so the loop compiles once."""
    i = np.zeros(0, dtype=np.int64)
    return OccluderArrays(i, i, np.zeros((0, 3)), i, i, i, np.zeros((0, 3)), i, i,
                          np.zeros((1, 0, 3)), np.zeros((0, 2, 3, 3)), np.zeros((0, 2, 3)),
                          np.zeros((0, 2, 3)), i, np.zeros((0, 3, 3)), np.zeros((0, 3)),
                          np.zeros((0, 3, 3)), np.zeros((0, 3)), np.zeros((0, 3)),
                          np.zeros((0, 3), dtype=np.int64), i, np.zeros((0, 3)), i,
                          np.zeros(0), np.zeros(0, dtype=np.bool_), np.zeros(0, dtype=np.bool_),
                          i, i, np.zeros((0, 3)), i)


@numba.njit(inline="always", **EXACT_OPTIONS)
def blocked_arm(p0x, p0y, p0z, dx, dy, dz, q_arm, i, kinds, firsts, sizes, owner, arm_R, arm_t,
                arm_axes, arm_spec, depth, local, moving, bound_r, behind, shape_moves,
                moving_shapes, arm_centres, pts, Rs, ts, centres,
                front):  # pragma: no cover - jitted
    """The first arm (or fixed) occluder on the segment ``p0 + f d``, ``f`` in [0, 1], or -1.

    ``arm_centres[m, i]`` (:func:`~nao_kin.occlusion._placement.moving_centres`)
    is the centre of shape ``moving_shapes[m]`` at frame ``i``; it is copied
    into the scratch table ``centres`` for the rejection. A shape the arm
    moves that passes it gets the arm placed at ``q_arm[i]`` (once per frame,
    into the scratch ``pts``, ``Rs``, ``ts`` of
    :func:`~nao_kin.occlusion._placement.scratch`) for the exact test.
    ``front`` says that ``p0`` lies in front of the marker's plane (the
    viewing-angle gate passed): the shapes wholly behind that plane
    (``behind``) cannot then be on the segment and are skipped, an exact
    shortcut. The tables are plain arrays (the callers unpack
    :class:`OccluderArrays` once, outside their frame loops: unpacking the
    tuple per frame cost more than the test).
    """
    found = -1
    if kinds.shape[0] > 0:
        for m in range(moving_shapes.shape[0]):
            s = moving_shapes[m]
            centres[s, 0] = arm_centres[m, i, 0]
            centres[s, 1] = arm_centres[m, i, 1]
            centres[s, 2] = arm_centres[m, i, 2]
        inv_dd = 1.0 / (dx * dx + dy * dy + dz * dz)
        placed = False
        # every shape, no early exit: the loop compiles much faster than with a
        # return inside it (measured: about half the time per frame); hits are rare
        for s in range(kinds.shape[0]):
            if found < 0 and not (front and behind[s]) and near(
                    p0x, p0y, p0z, dx, dy, dz, inv_dd, centres, s, bound_r[s]):
                if shape_moves[s] and not placed:
                    place_points(q_arm, i, arm_R, arm_t, arm_axes, arm_spec, depth, local,
                                 moving, pts, Rs, ts)
                    placed = True
                if hits(p0x, p0y, p0z, dx, dy, dz, pts, 0, kinds[s], firsts[s], sizes, s):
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
        if found < 0 and hits(lx, ly, lz, ex, ey, ez, head_points, 0, head_kinds[s],
                               head_firsts[s], head_sizes, s):
            found = head_owner[s]
    return found


@numba.njit(nogil=True, **EXACT_OPTIONS)
def first_hit(p_cam, p_marker, q_arm, arm_centres, occ, q_head, end_margin_m, out,
              start, stop):  # pragma: no cover - jitted
    """For the frames ``start:stop``, the first occluder the line of sight passes through.

    Parameters
    ----------
    p_cam, p_marker : ndarray, shape (n, 3), m
        The camera's optical centre and the marker, base frame.
    q_arm : ndarray, shape (n, n_arm), rad
        The arm's angles, which place the shapes.
    arm_centres : ndarray, shape (n_moving_shapes, n, 3), m
        The arm's shapes' centres at those angles
        (:func:`~nao_kin.occlusion._placement.moving_centres`).
    occ : OccluderArrays
    q_head : ndarray, shape (n, 2), rad
        Head angles, pan then tilt (any values when ``occ`` has no head objects).
    end_margin_m : float
        The segment stops this far short of the marker.
    out : ndarray of int64, shape (n,)
        Written: the ``owner`` of the first shape hit, or -1 for a clear line.
    """
    work = (np.empty((3, 3)), np.empty(3)) + scratch(
        occ.point_depth, occ.point_local, occ.arm_R.shape[0], occ.shape_moves, occ.centre_local)
    _first_hits(p_cam, p_marker, q_arm, arm_centres, occ, q_head, end_margin_m, out, start,
                stop, work)


@numba.njit(nogil=True, **LOOP_OPTIONS)
def _first_hits(p_cam, p_marker, q_arm, arm_centres, occ, q_head, end_margin_m, out, start,
                stop, work):  # pragma: no cover - jitted
    """:func:`first_hit`'s loop; ``work`` its scratch arrays (no allocation here)."""
    (kinds, firsts, sizes, owner, head_kinds, head_firsts, head_sizes, head_owner, head_object,
     head_points, chain_R, chain_t, chain_axes, chain_n, end_R, end_t, arm_R, arm_t, arm_axes,
     arm_spec, depth, local, moving, bound_r, behind, shape_moves, moving_shapes, _,
     _, _) = occ
    R, t, pts, Rs, ts, centres = work
    for i in range(start, stop):
        p0x, p0y, p0z = p_cam[i, 0], p_cam[i, 1], p_cam[i, 2]
        dx, dy, dz, ok = sight_segment(p0x, p0y, p0z, p_marker[i, 0], p_marker[i, 1],
                                       p_marker[i, 2], end_margin_m)
        found = -1
        if ok:
            found = blocked_arm(p0x, p0y, p0z, dx, dy, dz, q_arm, i, kinds, firsts, sizes, owner,
                                arm_R, arm_t, arm_axes, arm_spec, depth, local, moving, bound_r,
                                behind, shape_moves, moving_shapes, arm_centres, pts, Rs, ts,
                                centres, False)
        if ok and found < 0 and head_kinds.shape[0] > 0:
            found = blocked_head(p0x, p0y, p0z, dx, dy, dz, head_kinds, head_firsts, head_sizes,
                                 head_owner, head_object, head_points, chain_R, chain_t,
                                 chain_axes, chain_n, end_R, end_t, q_head[i, 0], q_head[i, 1],
                                 R, t)
        out[i] = found


__all__ = ["BLOCK", "OccluderArrays", "blocked_arm", "blocked_head", "first_hit", "no_occluders"]
