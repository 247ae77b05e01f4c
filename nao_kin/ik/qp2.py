"""A quadratic subproblem in two variables, solved exactly: the steps of the farthest search.

Maximize ``gf . delta + delta^T H delta / 2`` subject to linear constraints
``A delta + b >= 0`` and a box trust region ``|delta_j| <= trust``: in two
variables the maximum is at a vertex (two rows met), on an edge (one row
met, where the model is concave along it) or inside (where it is concave),
so every candidate is enumerated (:func:`quadratic_step`). The rows are
built by :func:`subproblem_rows` from constraint values and gradients;
:func:`merit` and :func:`violation` judge a step.
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin.ik.jit import inline, kernel

#: The trust region's rows, first in the row arrays: ``+d0, -d0, +d1, -d1`` each ``+ trust >= 0``.
N_TRUST_ROWS = 4


@inline
def merit(f, c, penalty):  # pragma: no cover - jitted
    """The exact-penalty merit: the radius less ``penalty`` times the violations."""
    m = f
    for i in range(c.shape[0]):
        m -= penalty * max(0.0, -c[i])
    return m


@inline
def violation(c):  # pragma: no cover - jitted
    """The largest violation among the constraint values ``c`` (0 when all are met)."""
    v = 0.0
    for i in range(c.shape[0]):
        v = max(v, -c[i])
    return v


@inline
def subproblem_rows(c, grad, trust, A, b, idx):  # pragma: no cover - jitted
    """The rows ``A delta + b >= 0`` of the subproblem; returns their number.

    The trust box first, then the constraints (values ``c`` (m,), gradients
    ``grad[1:]`` (m, 2)) linearized, those only that can bind within the box
    (the others hold on all of it); ``idx``: each row's constraint, -1 for the box.
    """
    for j in range(N_TRUST_ROWS):
        A[j, 0] = (1.0 - 2.0 * (j % 2)) * np.float64(j < 2)
        A[j, 1] = (1.0 - 2.0 * (j % 2)) * np.float64(j >= 2)
        b[j], idx[j] = trust, -1
    n = N_TRUST_ROWS
    for i in range(c.shape[0]):
        a0, a1 = grad[i + 1, 0], grad[i + 1, 1]
        if c[i] <= (abs(a0) + abs(a1)) * trust:
            A[n, 0], A[n, 1], b[n], idx[n] = a0, a1, c[i], i
            n += 1
    return n


@inline
def admissible(A, b, n, d0, d1):  # pragma: no cover - jitted
    """Whether the step ``(d0, d1)`` meets the first ``n`` rows (to round-off)."""
    for i in range(n):
        if A[i, 0] * d0 + A[i, 1] * d1 + b[i] < -1e-14 * (1.0 + abs(b[i])):
            return False
    return True


@kernel
def quadratic_step(gf, H, A, b, n_rows, step):  # pragma: no cover - jitted
    """Maximize ``gf.delta + delta^T H delta / 2`` s.t. ``A delta + b >= 0`` (rows ``:n_rows``).

    Exactly: every vertex (two rows met), every edge's stationary point
    where the model is concave along it, and the interior one where it is
    concave. ``H`` as ``(xx, xy, yy)``. Writes the step into ``step[:2]``,
    the multipliers (>= 0) of the rows that hold it into ``step[2:4]`` and
    those rows (or -1) into ``step[4:6]``; returns the model's gain there
    (>= 0), or -1.0 when no point is admissible.
    """
    hxx, hxy, hyy = H[0], H[1], H[2]
    best, i_best, j_best = -np.inf, -2, -2
    b0, b1 = 0.0, 0.0
    det_h = hxx * hyy - hxy * hxy
    if hxx < 0.0 and det_h > 0.0:
        d0 = -(hyy * gf[0] - hxy * gf[1]) / det_h
        d1 = -(hxx * gf[1] - hxy * gf[0]) / det_h
        if admissible(A, b, n_rows, d0, d1):
            best, i_best, j_best, b0, b1 = gf[0] * d0 + gf[1] * d1 + 0.5 * (
                hxx * d0 * d0 + 2.0 * hxy * d0 * d1 + hyy * d1 * d1), -1, -1, d0, d1
    for i in range(n_rows):
        a0, a1 = A[i, 0], A[i, 1]
        aa = a0 * a0 + a1 * a1
        if aa < 1e-300:
            continue
        # the edge: delta = p + t n
        p0, p1 = -b[i] * a0 / aa, -b[i] * a1 / aa
        n0, n1 = -a1, a0
        kappa = hxx * n0 * n0 + 2.0 * hxy * n0 * n1 + hyy * n1 * n1
        if kappa < 0.0:
            slope = (gf[0] + hxx * p0 + hxy * p1) * n0 + (gf[1] + hxy * p0 + hyy * p1) * n1
            t = -slope / kappa
            d0, d1 = p0 + t * n0, p1 + t * n1
            m = gf[0] * d0 + gf[1] * d1 + 0.5 * (hxx * d0 * d0 + 2.0 * hxy * d0 * d1
                                                  + hyy * d1 * d1)
            if m > best and admissible(A, b, n_rows, d0, d1):
                best, i_best, j_best, b0, b1 = m, i, -1, d0, d1
        for j in range(i + 1, n_rows):
            c0, c1 = A[j, 0], A[j, 1]
            det = a0 * c1 - a1 * c0
            if abs(det) <= 1e-12 * math.sqrt(aa * (c0 * c0 + c1 * c1)):
                continue
            d0 = (-b[i] * c1 + b[j] * a1) / det
            d1 = (-b[j] * a0 + b[i] * c0) / det
            m = gf[0] * d0 + gf[1] * d1 + 0.5 * (hxx * d0 * d0 + 2.0 * hxy * d0 * d1
                                                  + hyy * d1 * d1)
            if m > best and admissible(A, b, n_rows, d0, d1):
                best, i_best, j_best, b0, b1 = m, i, j, d0, d1
    if i_best == -2:
        return -1.0
    step[0], step[1] = b0, b1
    step[2], step[3], step[4], step[5] = 0.0, 0.0, float(i_best), float(j_best)
    # the model's gradient at the step, balanced by the rows that hold it
    m0 = gf[0] + hxx * b0 + hxy * b1
    m1 = gf[1] + hxy * b0 + hyy * b1
    if i_best >= 0 and j_best >= 0:
        a0, a1, c0, c1 = A[i_best, 0], A[i_best, 1], A[j_best, 0], A[j_best, 1]
        det = a0 * c1 - a1 * c0
        step[2] = max(-(m0 * c1 - m1 * c0) / det, 0.0)
        step[3] = max(-(a0 * m1 - a1 * m0) / det, 0.0)
    elif i_best >= 0:
        a0, a1 = A[i_best, 0], A[i_best, 1]
        step[2] = max(-(m0 * a0 + m1 * a1) / (a0 * a0 + a1 * a1), 0.0)
    return max(best, 0.0)


__all__ = ["N_TRUST_ROWS", "admissible", "merit", "quadratic_step", "subproblem_rows", "violation"]
