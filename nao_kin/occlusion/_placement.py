"""Placing the occluders per frame: the arm's points in the loop, their centres batched.

The shapes' points (:mod:`nao_kin.occlusion._segment`) are kept in the frame of
the last arm joint moving them. :func:`place_points` computes them for one
frame, inside the kernels and only where a shape may be on the line of sight:
the arm's link frames by one pass down the arm's chain (the joints moving the
deepest point), then each point from its link frame; the points moved by no
joint are constant. :func:`moving_centres` gives the moving shapes' centres
for every frame at once (the batched position kernel of :mod:`nao_kin._kernels`),
which is all the bounding-sphere rejection needs; :func:`object_pose` places
an object moved by the head joints.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin import _kernels
from nao_kin._jit import EXACT_OPTIONS
from nao_kin._rodrigues import axis_rotation
from nao_kin._split import default_threads, run_split


@numba.njit(inline="always", **EXACT_OPTIONS)
def scratch(depth, local, n_arm, shape_moves, centre_local):  # pragma: no cover - jitted
    """Work arrays: points (1, n_points, 3), link frames R, t, shape centres (n_shapes, 3).

    The points and centres moved by no joint (``depth`` 0, ``shape_moves``
    False) are written once here.
    """
    pts = np.zeros((1, local.shape[0], 3))
    for k in range(local.shape[0]):
        if depth[k] == 0:
            for r in range(3):
                pts[0, k, r] = local[k, r]
    centres = np.zeros((centre_local.shape[0], 3))
    for s in range(centre_local.shape[0]):
        if not shape_moves[s]:
            for r in range(3):
                centres[s, r] = centre_local[s, r]
    return pts, np.empty((n_arm + 1, 3, 3)), np.empty((n_arm + 1, 3)), centres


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


def moving_centres(occ, q_arm: np.ndarray) -> np.ndarray:
    """The centres of the shapes the arm moves, every frame, base frame (m).

    Parameters
    ----------
    occ : nao_kin.occlusion._kernel.OccluderArrays
    q_arm : ndarray, shape (n, n_arm), rad, C-contiguous, within the limits
        The arm's postures; the first ``occ.arm_R.shape[0]`` joints place the shapes.

    Returns
    -------
    ndarray, shape (n_moving_shapes, n, 3)
        Row ``m`` the centre of shape ``occ.moving_shapes[m]``, from the batched
        position kernel (fast-math: within 1e-15 m of :func:`place_points`'
        exact points, which the widened bounding radii allow for).
    """
    n, k = q_arm.shape[0], occ.moving_shapes.shape[0]
    out = np.empty((k, n, 3))
    if k == 0 or n == 0:
        return out
    qT = np.ascontiguousarray(q_arm[:, : occ.arm_R.shape[0]].T)
    for m, s in enumerate(occ.moving_shapes):
        d = int(occ.shape_depth[s])
        args = (qT[:d], occ.arm_kinds[:d], occ.arm_R[:d], occ.arm_t[:d], occ.arm_axes[:d],
                occ.centre_local[s], out[m])
        run_split(lambda start, stop, a=args: _kernels.chain_positions(*a, start, stop),
                  n, default_threads(n), _kernels.BLOCK)
    return out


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


__all__ = ["joint_specs", "moving_centres", "object_pose", "place_points", "scratch"]
