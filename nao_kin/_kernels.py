"""numba kernels for batched serial-chain kinematics.

A chain is ``T = F_1 Rot(a_1, q_1) F_2 Rot(a_2, q_2) ... F_n Rot(a_n, q_n) E``:
``F_k`` the fixed placement of joint ``k`` in its parent's frame (rotation
``fixed_R[k]``, translation ``fixed_t[k]``), ``a_k`` its unit axis, ``E`` the
end frame in the last joint's frame. The numbers all come from the Pinocchio
model (see :mod:`nao_kin.chain`); nothing here knows the robot.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin._jit import EXACT_OPTIONS, FK_OPTIONS
from nao_kin._split import default_threads, run_split

_TWO_OVER_PI = 2.0 / math.pi
_PIO2_HI = 1.5707963267341256e00  # pi/2 to 33 bits (Cody-Waite reduction, as fdlibm)
_PIO2_LO = 6.0771005065061922e-11  # pi/2 - _PIO2_HI
# Taylor coefficients; on |r| <= pi/4 the truncation error is below 5e-17.
_S3, _S5, _S7 = -1.0 / 6, 1.0 / 120, -1.0 / 5040
_S9, _S11, _S13, _S15 = 1.0 / 362880, -1.0 / 39916800, 1.0 / 6227020800, -1.0 / 1307674368000
_C2, _C4, _C6, _C8 = -0.5, 1.0 / 24, -1.0 / 720, 1.0 / 40320
_C10, _C12, _C14, _C16 = -1.0 / 3628800, 1.0 / 479001600, -1.0 / 87178291200, 1.0 / 20922789888000

#: Samples per block of :func:`chain_positions` (split boundaries are multiples of it).
BLOCK = 256


@numba.njit(inline="always", **FK_OPTIONS)
def sincos(x):  # pragma: no cover - jitted
    """``(sin(x), cos(x))`` to within 3e-16 for joint-sized angles (|x| < 1e5).

    Quadrant reduction by ``pi/2`` in two parts (Cody-Waite), polynomials on
    ``[-pi/4, pi/4]``, and the quadrant applied arithmetically (no branches),
    so that a loop around it vectorizes. Inputs must be finite (checked at the
    boundary).
    """
    n = np.floor(x * _TWO_OVER_PI + 0.5)
    r = (x - n * _PIO2_HI) - n * _PIO2_LO
    z = r * r
    s = r + r * z * (_S3 + z * (_S5 + z * (_S7 + z * (_S9 + z * (_S11 + z * (_S13 + z * _S15))))))
    c = 1.0 + z * (
        _C2 + z * (_C4 + z * (_C6 + z * (_C8 + z * (_C10 + z * (_C12 + z * (_C14 + z * _C16))))))
    )
    quadrant = np.int64(n)
    swap = np.float64(quadrant & 1)
    sign_s = 1.0 - 2.0 * np.float64((quadrant >> 1) & 1)
    sign_c = 1.0 - 2.0 * np.float64(((quadrant + 1) >> 1) & 1)
    return sign_s * (s + swap * (c - s)), sign_c * (c + swap * (s - c))


def transpose_count_outside(q, lower, upper, tol, qT):
    """Copy ``q`` (n, k) into ``qT`` (k, n) and count entries outside their limits.

    One pass serves both the limit check and the transposed layout that
    :func:`chain_positions` reads; NaN counts as outside. Large batches are
    split over threads (:mod:`nao_kin._split`); the copy and the count are
    exact, so the split changes nothing.
    """
    n = q.shape[0]
    counts = run_split(
        lambda start, stop: _transpose_count_outside(q, lower, upper, tol, qT, start, stop),
        n, default_threads(n), BLOCK,
    )
    return sum(counts)


@numba.njit(nogil=True, **EXACT_OPTIONS)
def _transpose_count_outside(q, lower, upper, tol, qT, start, stop):  # pragma: no cover - jitted
    """:func:`transpose_count_outside` for the samples ``start:stop``."""
    k = q.shape[1]
    bad = 0
    for j in range(k):
        lo = lower[j] - tol
        hi = upper[j] + tol
        for i in range(start, stop):
            x = q[i, j]
            qT[j, i] = x
            bad += not ((x >= lo) & (x <= hi))
    return bad


@numba.njit(**EXACT_OPTIONS)
def first_outside(q, lower, upper, tol):  # pragma: no cover - jitted
    """Flat index of the first entry of ``q`` (n, k) outside its column's limits, or -1."""
    n, k = q.shape
    for i in range(n):
        for j in range(k):
            x = q[i, j]
            if not (x >= lower[j] - tol and x <= upper[j] + tol):
                return i * k + j
    return -1



#: Joint kinds for :func:`chain_positions`: rotation about x, y or z with no fixed
#: rotation in the placement (the common URDF case), or anything else.
KIND_X, KIND_Y, KIND_Z, KIND_GENERAL = 0, 1, 2, 3


@numba.njit(nogil=True, **FK_OPTIONS)
def chain_positions(
    qT, kinds, fixed_R, fixed_t, axes, end_t, out, start, stop
):  # pragma: no cover - jitted
    """End-point positions of a chain for the columns ``start:stop`` of ``qT``.

    Works on blocks of samples, joint by joint, so that the inner loop runs
    over samples and vectorizes; joints about a coordinate axis with an
    unrotated placement (``kinds`` 0, 1, 2) take a loop with just the two
    coordinates that move, others the general Rodrigues form.

    Parameters
    ----------
    qT : ndarray, shape (k, n), C-contiguous
        Joint angles, one column per sample (transposed for contiguous access).
    kinds : ndarray of int64, shape (k,)
        :data:`KIND_X`, :data:`KIND_Y`, :data:`KIND_Z` or :data:`KIND_GENERAL`.
    fixed_R : ndarray, shape (k, 3, 3)
    fixed_t, axes : ndarray, shape (k, 3)
    end_t : ndarray, shape (3,)
    out : ndarray, shape (n, 3), rows ``start:stop`` written in place
    start, stop : int
        The samples to compute; ``start`` a multiple of :data:`BLOCK` so that
        the blocks, hence the bytes, are those of a whole-batch call.
    """
    k = qT.shape[0]
    v0 = np.empty(BLOCK)
    v1 = np.empty(BLOCK)
    v2 = np.empty(BLOCK)
    for b0 in range(start, stop, BLOCK):
        m = min(BLOCK, stop - b0)
        for i in range(m):
            v0[i] = end_t[0]
            v1[i] = end_t[1]
            v2[i] = end_t[2]
        for j in range(k - 1, -1, -1):
            a0, a1, a2 = axes[j, 0], axes[j, 1], axes[j, 2]
            t0, t1, t2 = fixed_t[j, 0], fixed_t[j, 1], fixed_t[j, 2]
            kind = kinds[j]
            if kind == KIND_X:  # (x, y, z) -> (x, c y - s z, s y + c z), s signed by the axis
                for i in range(m):
                    s, c = sincos(a0 * qT[j, b0 + i])
                    x1, x2 = v1[i], v2[i]
                    v0[i] += t0
                    v1[i] = t1 + c * x1 - s * x2
                    v2[i] = t2 + s * x1 + c * x2
            elif kind == KIND_Y:
                for i in range(m):
                    s, c = sincos(a1 * qT[j, b0 + i])
                    x0, x2 = v0[i], v2[i]
                    v0[i] = t0 + c * x0 + s * x2
                    v1[i] += t1
                    v2[i] = t2 + c * x2 - s * x0
            elif kind == KIND_Z:
                for i in range(m):
                    s, c = sincos(a2 * qT[j, b0 + i])
                    x0, x1 = v0[i], v1[i]
                    v0[i] = t0 + c * x0 - s * x1
                    v1[i] = t1 + s * x0 + c * x1
                    v2[i] += t2
            else:
                R = fixed_R[j]
                R00, R01, R02 = R[0, 0], R[0, 1], R[0, 2]
                R10, R11, R12 = R[1, 0], R[1, 1], R[1, 2]
                R20, R21, R22 = R[2, 0], R[2, 1], R[2, 2]
                for i in range(m):
                    s, c = sincos(qT[j, b0 + i])
                    x0, x1, x2 = v0[i], v1[i], v2[i]
                    # Rodrigues: Rot(a, q) x = c x + s (a x x) + (1 - c)(a . x) a
                    d = (a0 * x0 + a1 * x1 + a2 * x2) * (1.0 - c)
                    w0 = c * x0 + s * (a1 * x2 - a2 * x1) + d * a0
                    w1 = c * x1 + s * (a2 * x0 - a0 * x2) + d * a1
                    w2 = c * x2 + s * (a0 * x1 - a1 * x0) + d * a2
                    v0[i] = t0 + R00 * w0 + R01 * w1 + R02 * w2
                    v1[i] = t1 + R10 * w0 + R11 * w1 + R12 * w2
                    v2[i] = t2 + R20 * w0 + R21 * w1 + R22 * w2
        for i in range(m):
            out[b0 + i, 0] = v0[i]
            out[b0 + i, 1] = v1[i]
            out[b0 + i, 2] = v2[i]
