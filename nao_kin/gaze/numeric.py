"""Numerical gaze for any two-joint pan/tilt head, compiled with numba.

The head is the camera's :class:`~nao_kin.chain.SerialChain` with two active
joints, ``T_base_cam(yaw, pitch) = F_1 Rot(a_1, yaw) F_2 Rot(a_2, pitch) E``,
given by the arrays the chain stores (``fixed_R`` (2, 3, 3), ``fixed_t``
(2, 3), ``axes`` (2, 3), ``end_R`` (3, 3), ``end_t`` (3,)). Nothing is assumed
of the axes: they need not meet, and the optical centre may sit anywhere.

:func:`look_at_chain` finds the head angles that put a point on the optical
axis (``+z`` of the end frame, the point in front):

1. a first guess, yaw then pitch: each joint turns the optical axis onto the
   point about its own axis, the other joint fixed (exact when the axes meet
   at the optical centre);
2. the better of that guess and the caller's start ``(yaw0, pitch0)`` (a
   tracking head's last angles) is refined by Gauss-Newton on the unit
   viewing direction of the point in the camera frame, residuals
   ``(v_x, v_y, 1 - v_z)``, with the analytic 2x2 normal equations; the
   residuals vanish only with the point in front, and a step is accepted only
   when it shrinks the angle between the point and the axis, so the search
   never slides to the point behind the camera;
3. the box ``[lower, upper]`` is kept by projection: a joint on a limit that
   the step would push out is held there and the other joint alone is
   refined (at most :data:`MAX_ITERATIONS` steps).

``clipped`` is True when the angle left between the point and the axis
exceeds :data:`CENTRED_RAD`: a limit, or the geometry (a point too close to
an axis), kept the point off the axis. No fast-math: results are the same in
every process.
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin._checks import as_array, broadcast_rows
from nao_kin._jit import exact
from nao_kin.errors import InputError

#: A point this close to the optical axis (rad) counts as centred.
CENTRED_RAD = 1e-6
#: Gauss-Newton steps at most, per start.
MAX_ITERATIONS = 40
#: Step halvings at most, per step.
MAX_HALVINGS = 30
#: Refinement stops below this angle (rad).
_CONVERGED_RAD = 1e-15
#: 3x3 blocks of scratch the kernels share (:func:`gaze_work`).
WORK_SIZE = 8


@exact
def gaze_work():  # pragma: no cover - jitted
    """Scratch for :func:`head_pose_chain` and :func:`look_at_chain`, shape (WORK_SIZE, 3, 3).

    Blocks 0-2 serve the pose's products, 3-4 (two rows each) the joints'
    axes and origins, 5-7 the pose, the angles, the step and the Jacobian.
    """
    return np.empty((WORK_SIZE, 3, 3))


@exact
def _rotation(a, q, out):  # pragma: no cover - jitted
    """Rodrigues: ``out`` (3, 3) = rotation by ``q`` about the unit axis ``a`` (3,)."""
    c = math.cos(q)
    s = math.sin(q)
    k = 1.0 - c
    x, y, z = a[0], a[1], a[2]
    out[0, 0] = c + k * x * x
    out[0, 1] = k * x * y - s * z
    out[0, 2] = k * x * z + s * y
    out[1, 0] = k * y * x + s * z
    out[1, 1] = c + k * y * y
    out[1, 2] = k * y * z - s * x
    out[2, 0] = k * z * x - s * y
    out[2, 1] = k * z * y + s * x
    out[2, 2] = c + k * z * z


@exact
def _matmul(A, B, out):  # pragma: no cover - jitted
    """``out`` = ``A @ B`` for 3x3 matrices (``out`` distinct from both)."""
    for i in range(3):
        for j in range(3):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]


@exact
def _forward(yaw, pitch, fixed_R, fixed_t, axes, end_R, end_t, R_out, t_out,
             w_out, o_out, work):  # pragma: no cover - jitted
    """Camera pose, and each joint's axis ``w_out`` and origin ``o_out`` (2, 3), base frame.

    ``work[:3]`` is scratch (:func:`gaze_work`).
    """
    rot, M, N = work[0], work[1], work[2]
    # joint 1: frame F_1, axis F_1.R a_1 through F_1.t
    _rotation(axes[0], yaw, rot)
    _matmul(fixed_R[0], rot, M)  # F_1.R Rot(a_1, yaw)
    for i in range(3):
        o_out[0, i] = fixed_t[0, i]
        w_out[0, i] = (fixed_R[0, i, 0] * axes[0, 0] + fixed_R[0, i, 1] * axes[0, 1]
                       + fixed_R[0, i, 2] * axes[0, 2])
    # joint 2: frame F_1 Rot(a_1, yaw) F_2
    _matmul(M, fixed_R[1], N)
    for i in range(3):
        o_out[1, i] = o_out[0, i] + (M[i, 0] * fixed_t[1, 0] + M[i, 1] * fixed_t[1, 1]
                                     + M[i, 2] * fixed_t[1, 2])
        w_out[1, i] = N[i, 0] * axes[1, 0] + N[i, 1] * axes[1, 1] + N[i, 2] * axes[1, 2]
    _rotation(axes[1], pitch, rot)
    _matmul(N, rot, M)  # the joint-2 frame after its rotation
    _matmul(M, end_R, R_out)
    for i in range(3):
        t_out[i] = o_out[1, i] + M[i, 0] * end_t[0] + M[i, 1] * end_t[1] + M[i, 2] * end_t[2]


@exact
def head_pose_chain(yaw, pitch, fixed_R, fixed_t, axes, end_R, end_t,
                    R_out, t_out, work):  # pragma: no cover - jitted
    """``T_base_cam`` of a two-joint head chain, written into ``R_out`` and ``t_out``.

    Parameters
    ----------
    yaw, pitch : float
        The pan and tilt angles (rad), the chain's joint order.
    fixed_R : ndarray, shape (2, 3, 3)
    fixed_t, axes : ndarray, shape (2, 3)
    end_R : ndarray, shape (3, 3)
    end_t : ndarray, shape (3,)
        The chain's arrays, as :class:`~nao_kin.chain.SerialChain` stores them.
    R_out : ndarray, shape (3, 3)
        Written: the optical frame's rotation in the base frame.
    t_out : ndarray, shape (3,)
        Written: the optical centre in the base frame (m).
    work : ndarray, shape (WORK_SIZE, 3, 3)
        Scratch (:func:`gaze_work`): the kernels allocate nothing, so that
        loops compiled without reference counting can call them.
    """
    _forward(yaw, pitch, fixed_R, fixed_t, axes, end_R, end_t, R_out, t_out, work[3, :2],
             work[4, :2], work)


@exact
def _signed_angle(a, u0, u1, u2, v0, v1, v2):  # pragma: no cover - jitted
    """Angle about the unit axis ``a`` (3,) turning ``u``'s projection onto ``v``'s (rad)."""
    du = a[0] * u0 + a[1] * u1 + a[2] * u2
    dv = a[0] * v0 + a[1] * v1 + a[2] * v2
    u0, u1, u2 = u0 - du * a[0], u1 - du * a[1], u2 - du * a[2]
    v0, v1, v2 = v0 - dv * a[0], v1 - dv * a[1], v2 - dv * a[2]
    cross = (a[0] * (u1 * v2 - u2 * v1) + a[1] * (u2 * v0 - u0 * v2)
             + a[2] * (u0 * v1 - u1 * v0))
    return math.atan2(cross, u0 * v0 + u1 * v1 + u2 * v2)


@exact
def _first_guess(px, py, pz, fixed_R, fixed_t, axes, end_R, end_t, lower, upper,
                 pitch0, work):  # pragma: no cover - jitted
    """Yaw then pitch, each turning the optical axis onto the point about its own axis."""
    rot, M = work[0], work[1]
    d, u, c = work[2, 0], work[2, 1], work[2, 2]
    # the point in the joint-1 frame
    e0, e1, e2 = px - fixed_t[0, 0], py - fixed_t[0, 1], pz - fixed_t[0, 2]
    for i in range(3):
        d[i] = fixed_R[0, 0, i] * e0 + fixed_R[0, 1, i] * e1 + fixed_R[0, 2, i] * e2
    # optical axis and centre in the joint-1 frame at yaw 0, pitch pitch0
    _rotation(axes[1], pitch0, rot)
    _matmul(fixed_R[1], rot, M)
    for i in range(3):
        u[i] = M[i, 0] * end_R[0, 2] + M[i, 1] * end_R[1, 2] + M[i, 2] * end_R[2, 2]
        c[i] = fixed_t[1, i] + M[i, 0] * end_t[0] + M[i, 1] * end_t[1] + M[i, 2] * end_t[2]
    yaw = _signed_angle(axes[0], u[0], u[1], u[2], d[0] - c[0], d[1] - c[1], d[2] - c[2])
    yaw = min(max(yaw, lower[0]), upper[0])
    # the point in the joint-2 frame at that yaw
    _rotation(axes[0], yaw, rot)
    for i in range(3):
        c[i] = rot[0, i] * d[0] + rot[1, i] * d[1] + rot[2, i] * d[2] - fixed_t[1, i]
    for i in range(3):
        d[i] = fixed_R[1, 0, i] * c[0] + fixed_R[1, 1, i] * c[1] + fixed_R[1, 2, i] * c[2]
    pitch = _signed_angle(axes[1], end_R[0, 2], end_R[1, 2], end_R[2, 2],
                          d[0] - end_t[0], d[1] - end_t[1], d[2] - end_t[2])
    pitch = min(max(pitch, lower[1]), upper[1])
    return yaw, pitch


@exact
def _off_axis(px, py, pz, R, t):  # pragma: no cover - jitted
    """Angle between the point and the optical axis (rad), ``pi`` at the optical centre."""
    e0, e1, e2 = px - t[0], py - t[1], pz - t[2]
    x = R[0, 0] * e0 + R[1, 0] * e1 + R[2, 0] * e2
    y = R[0, 1] * e0 + R[1, 1] * e1 + R[2, 1] * e2
    z = R[0, 2] * e0 + R[1, 2] * e1 + R[2, 2] * e2
    if x == 0.0 and y == 0.0 and z == 0.0:
        return math.pi
    return math.atan2(math.hypot(x, y), z)


@exact
def _refine(px, py, pz, fixed_R, fixed_t, axes, end_R, end_t, lower, upper,
            yaw, pitch, work):  # pragma: no cover - jitted
    """Projected Gauss-Newton from ``(yaw, pitch)``; returns ``(yaw, pitch, off_axis_rad)``."""
    R, t, w, o = work[5], work[6, 0], work[3, :2], work[4, :2]
    J, q, step = work[7, :, :2], work[6, 1, :2], work[6, 2, :2]
    q[0], q[1] = yaw, pitch
    _forward(q[0], q[1], fixed_R, fixed_t, axes, end_R, end_t, R, t, w, o, work)
    angle = _off_axis(px, py, pz, R, t)
    for _ in range(MAX_ITERATIONS):
        if angle < _CONVERGED_RAD:
            break
        # the point in the camera frame and its unit direction
        e0, e1, e2 = px - t[0], py - t[1], pz - t[2]
        x = R[0, 0] * e0 + R[1, 0] * e1 + R[2, 0] * e2
        y = R[0, 1] * e0 + R[1, 1] * e1 + R[2, 1] * e2
        z = R[0, 2] * e0 + R[1, 2] * e1 + R[2, 2] * e2
        r = math.sqrt(x * x + y * y + z * z)
        if r == 0.0:
            break
        v0, v1, v2 = x / r, y / r, z / r
        res0, res1, res2 = v0, v1, 1.0 - v2
        for j in range(2):
            # the camera turns about w_j through o_j: the point moves by -R^T (w x (p - o))
            f0, f1, f2 = px - o[j, 0], py - o[j, 1], pz - o[j, 2]
            m0 = w[j, 1] * f2 - w[j, 2] * f1
            m1 = w[j, 2] * f0 - w[j, 0] * f2
            m2 = w[j, 0] * f1 - w[j, 1] * f0
            dx = -(R[0, 0] * m0 + R[1, 0] * m1 + R[2, 0] * m2)
            dy = -(R[0, 1] * m0 + R[1, 1] * m1 + R[2, 1] * m2)
            dz = -(R[0, 2] * m0 + R[1, 2] * m1 + R[2, 2] * m2)
            radial = v0 * dx + v1 * dy + v2 * dz
            J[0, j] = (dx - v0 * radial) / r
            J[1, j] = (dy - v1 * radial) / r
            J[2, j] = -(dz - v2 * radial) / r
        a00 = J[0, 0] * J[0, 0] + J[1, 0] * J[1, 0] + J[2, 0] * J[2, 0]
        a01 = J[0, 0] * J[0, 1] + J[1, 0] * J[1, 1] + J[2, 0] * J[2, 1]
        a11 = J[0, 1] * J[0, 1] + J[1, 1] * J[1, 1] + J[2, 1] * J[2, 1]
        g0 = J[0, 0] * res0 + J[1, 0] * res1 + J[2, 0] * res2
        g1 = J[0, 1] * res0 + J[1, 1] * res1 + J[2, 1] * res2
        det = a00 * a11 - a01 * a01
        if det > 1e-14 * (a00 * a11 + 1e-300):
            step[0] = -(a11 * g0 - a01 * g1) / det
            step[1] = -(a00 * g1 - a01 * g0) / det
        else:  # singular: steepest descent, scaled
            scale = a00 + a11
            if scale <= 0.0:
                break
            step[0], step[1] = -g0 / scale, -g1 / scale
        # a joint on a limit that the step pushes out stays there; refine the other alone
        for j in range(2):
            out_low = q[j] <= lower[j] and step[j] < 0.0
            out_high = q[j] >= upper[j] and step[j] > 0.0
            if out_low or out_high:
                k = 1 - j
                akk = a00 if k == 0 else a11
                gk = g0 if k == 0 else g1
                step[j] = 0.0
                step[k] = -gk / akk if akk > 0.0 else 0.0
                if (q[k] <= lower[k] and step[k] < 0.0) or (q[k] >= upper[k] and step[k] > 0.0):
                    step[k] = 0.0
                break
        if step[0] == 0.0 and step[1] == 0.0:
            break
        accepted = False
        alpha = 1.0
        for _ in range(MAX_HALVINGS):
            y0 = min(max(q[0] + alpha * step[0], lower[0]), upper[0])
            y1 = min(max(q[1] + alpha * step[1], lower[1]), upper[1])
            _forward(y0, y1, fixed_R, fixed_t, axes, end_R, end_t, R, t, w, o, work)
            trial = _off_axis(px, py, pz, R, t)
            if trial < angle:
                q[0], q[1], angle = y0, y1, trial
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            _forward(q[0], q[1], fixed_R, fixed_t, axes, end_R, end_t, R, t, w, o, work)
            break
    return q[0], q[1], angle


@exact
def look_at_chain(px, py, pz, fixed_R, fixed_t, axes, end_R, end_t, lower, upper,
                  yaw0, pitch0, work):  # pragma: no cover - jitted
    """Head angles within ``[lower, upper]`` that put a point on the optical axis.

    Parameters
    ----------
    px, py, pz : float
        The point in the base frame (m).
    fixed_R, fixed_t, axes, end_R, end_t : ndarray
        The head chain's arrays (see :func:`head_pose_chain`).
    lower, upper : ndarray, shape (2,)
        The head limits (rad).
    yaw0, pitch0 : float
        A start (e.g. the head's current angles, rad); used when it is nearer
        the answer than the closed-form first guess.
    work : ndarray, shape (WORK_SIZE, 3, 3)
        Scratch (:func:`gaze_work`).

    Returns
    -------
    yaw, pitch : float
        Within the limits (rad).
    clipped : bool
        True when a limit or the geometry kept the point more than
        :data:`CENTRED_RAD` off the optical axis.
    """
    R, t, w, o = work[5], work[6, 0], work[3, :2], work[4, :2]
    ys = min(max(yaw0, lower[0]), upper[0])
    ps = min(max(pitch0, lower[1]), upper[1])
    yg, pg = _first_guess(px, py, pz, fixed_R, fixed_t, axes, end_R, end_t, lower, upper, ps,
                          work)
    _forward(ys, ps, fixed_R, fixed_t, axes, end_R, end_t, R, t, w, o, work)
    angle_start = _off_axis(px, py, pz, R, t)
    _forward(yg, pg, fixed_R, fixed_t, axes, end_R, end_t, R, t, w, o, work)
    angle_guess = _off_axis(px, py, pz, R, t)
    if angle_start < angle_guess:
        ya, pa, yb, pb = ys, ps, yg, pg
    else:
        ya, pa, yb, pb = yg, pg, ys, ps
    yaw, pitch, angle = _refine(px, py, pz, fixed_R, fixed_t, axes, end_R, end_t,
                                lower, upper, ya, pa, work)
    if angle > CENTRED_RAD:  # the other start may reach the axis
        y2, p2, a2 = _refine(px, py, pz, fixed_R, fixed_t, axes, end_R, end_t,
                             lower, upper, yb, pb, work)
        if a2 < angle:
            yaw, pitch, angle = y2, p2, a2
    return yaw, pitch, angle > CENTRED_RAD


@exact
def _look_at_many(p, q0, fixed_R, fixed_t, axes, end_R, end_t, lower, upper,
                  q_out, clipped_out):  # pragma: no cover - jitted
    work = gaze_work()
    for i in range(p.shape[0]):
        yaw, pitch, clipped = look_at_chain(p[i, 0], p[i, 1], p[i, 2], fixed_R, fixed_t, axes,
                                            end_R, end_t, lower, upper, q0[i, 0], q0[i, 1],
                                            work)
        q_out[i, 0] = yaw
        q_out[i, 1] = pitch
        clipped_out[i] = clipped


def look_at_numeric(chain, lower: object, upper: object, p_base: object,
                    q_start: object | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Batched :func:`look_at_chain`: head angles that centre each point.

    Parameters
    ----------
    chain : SerialChain
        The camera chain, two active joints (pan, tilt), in the base frame.
    lower, upper : array-like, shape (2,)
        Head limits (rad).
    p_base : array-like, shape (..., 3), m
    q_start : array-like, shape (..., 2), optional
        Starts (rad), broadcast against the points; 0 clipped to the limits
        by default.

    Returns
    -------
    q_head : ndarray, shape (..., 2), rad, within the limits
    clipped : ndarray of bool, shape (...)

    Raises
    ------
    InputError
        On a chain without exactly two joints, or badly shaped or
        non-finite input.
    """
    if chain.n_joints != 2:
        raise InputError(f"look_at_numeric needs a two-joint head chain, got "
                         f"{chain.n_joints} joints {chain.joint_names}")
    lo = np.ascontiguousarray(as_array(lower, (2,), "lower").reshape(2))
    hi = np.ascontiguousarray(as_array(upper, (2,), "upper").reshape(2))
    if not (lo <= hi).all():
        raise InputError(f"head limits must have lower <= upper, got {lo} and {hi}")
    p = as_array(p_base, (3,), "p_base")
    lead = p.shape[:-1]
    flat = np.ascontiguousarray(p.reshape(-1, 3))
    if q_start is None:
        q0 = np.broadcast_to(np.clip(0.0, lo, hi), (flat.shape[0], 2))
    else:
        q0 = broadcast_rows(as_array(q_start, (2,), "q_start"), lead, "q_start")
    q0 = np.ascontiguousarray(q0, dtype=np.float64)
    q_out = np.empty((flat.shape[0], 2))
    clipped = np.empty(flat.shape[0], dtype=np.bool_)
    _look_at_many(flat, q0, chain.fixed_R, chain.fixed_t, chain.axes, chain.end_R,
                  chain.end_t, lo, hi, q_out, clipped)
    return q_out.reshape(lead + (2,)), clipped.reshape(lead)


__all__ = ["CENTRED_RAD", "MAX_ITERATIONS", "head_pose_chain", "look_at_chain",
           "look_at_numeric"]
