"""The head as the tracking loop sees it: its kind, its pose and its gaze, compiled.

Three kinds of head (:class:`HeadGeometry`, read off the body's camera chain):

``CLOSED_FORM``
    A pan joint about z and a tilt joint about y through the same point, the
    camera in the head's x-z plane (the Nao): ``T_base_cam = Trans(neck)
    Rz(yaw) Ry(pitch) E``, and the closed-form gaze. Those premises are
    checked by :class:`nao_kin.gaze.GazeGeometry`; tests compare both
    functions with ``NaoModel.camera_pose`` and ``NaoModel.look_at``.
``CHAIN``
    Any other pan/tilt head: the generic kernels of :mod:`nao_kin.gaze.numeric`
    on the camera chain's arrays.
``FIXED``
    No head joints: the camera never moves and tracking is off.

The functions are inlined into :func:`babbling._tracking.track`'s loop.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from babbling._jit import jit_inline
from nao_kin.errors import URDFError
from nao_kin.gaze import GazeGeometry, head_pose_chain, look_at_chain
from nao_kin.gaze.pitch_limits import pitch_bounds

#: Kinds of head (see the module docstring).
CLOSED_FORM, CHAIN, FIXED = 0, 1, 2

class HeadGeometry(NamedTuple):
    """The camera chain's arrays as the loop takes them (base frame, m, rad).

    Attributes
    ----------
    kind : int
        :data:`CLOSED_FORM`, :data:`CHAIN` or :data:`FIXED`.
    fixed_R, fixed_t, axes : ndarray, shapes (n_head, 3, 3), (n_head, 3), (n_head, 3)
        The chain's joint placements and axes (``fixed_t[0]`` is the neck
        point of a closed-form head).
    end_R, end_t : ndarray, shapes (3, 3), (3,)
        The optical frame in the last head joint's frame (in the base frame
        for a fixed camera).
    center, axis : ndarray, shape (2,)
        The closed form's optical centre and axis in the head's x-z plane
        (zeros for other kinds).
    lower, upper : ndarray, shape (n_head,)
        Head limits.
    pitch_yaw, pitch_lo, pitch_hi : ndarray, shape (k,)
        The body's yaw-dependent pitch table (:attr:`nao_kin.body.Body.head_pitch_limits`,
        rad), applied when ``TrackingParams.yaw_dependent_pitch``; empty
        (k = 0) for a body without one.
    """

    kind: int
    fixed_R: np.ndarray
    fixed_t: np.ndarray
    axes: np.ndarray
    end_R: np.ndarray
    end_t: np.ndarray
    center: np.ndarray
    axis: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    pitch_yaw: np.ndarray
    pitch_lo: np.ndarray
    pitch_hi: np.ndarray

    @classmethod
    def of(cls, body) -> HeadGeometry:
        """The head of a :class:`nao_kin.body.Body`: closed form where its premises hold."""
        chain = body.chain(body.camera_frame)
        lower = np.ascontiguousarray(body.head_lower, dtype=np.float64)
        upper = np.ascontiguousarray(body.head_upper, dtype=np.float64)
        center, axis = np.zeros(2), np.zeros(2)
        if not body.has_head:
            kind = FIXED
        else:
            try:
                gaze = GazeGeometry.from_chain(chain, lower, upper)
            except URDFError:
                kind = CHAIN
            else:
                kind, center, axis = CLOSED_FORM, gaze.center_head, gaze.axis_head
        table = body.head_pitch_limits if body.has_head else None
        rows = (np.zeros(0),) * 3 if table is None else table.arrays()
        return cls(kind, *(np.ascontiguousarray(a, dtype=np.float64) for a in (
            chain.fixed_R, chain.fixed_t, chain.axes, chain.end_R, chain.end_t, center, axis)),
            lower, upper, *(np.ascontiguousarray(a, dtype=np.float64) for a in rows))


@jit_inline
def head_pose(yaw, pitch, neck, end_R, end_t, R, t):  # pragma: no cover - jitted
    """The closed form's ``T_base_cam`` at one head posture, into ``R`` (3, 3) and ``t`` (3,)."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    # M = Rz(yaw) Ry(pitch)
    m00, m01, m02 = cy * cp, -sy, cy * sp
    m10, m11, m12 = sy * cp, cy, sy * sp
    m20, m21, m22 = -sp, 0.0, cp
    for c in range(3):
        e0, e1, e2 = end_R[0, c], end_R[1, c], end_R[2, c]
        R[0, c] = m00 * e0 + m01 * e1 + m02 * e2
        R[1, c] = m10 * e0 + m11 * e1 + m12 * e2
        R[2, c] = m20 * e0 + m21 * e1 + m22 * e2
    e0, e1, e2 = end_t[0], end_t[1], end_t[2]
    t[0] = neck[0] + m00 * e0 + m01 * e1 + m02 * e2
    t[1] = neck[1] + m10 * e0 + m11 * e1 + m12 * e2
    t[2] = neck[2] + m20 * e0 + m21 * e1 + m22 * e2


@jit_inline
def look_at(px, py, pz, neck, center, axis, lower, upper):  # pragma: no cover - jitted
    """Closed-form head angles ``(yaw, pitch)`` centring the point ``p``, clipped to the limits.

    The scalar form of :func:`nao_kin.gaze.look_at` (see its docstring for the
    geometry): the two roots ``theta = phi +/- delta`` are formed from their
    cosines and sines by the angle-sum identities, so that one ``atan2`` gives
    the chosen root, already wrapped to ``(-pi, pi]``.
    """
    dx, dy, dz = px - neck[0], py - neck[1], pz - neck[2]
    yaw_free = math.atan2(dy, dx)
    yaw = min(max(yaw_free, lower[0]), upper[0])
    if yaw == yaw_free:  # r = cos(yaw) dx + sin(yaw) dy, the horizontal distance
        r = math.sqrt(dx * dx + dy * dy)
    else:
        r = math.cos(yaw) * dx + math.sin(yaw) * dy
    cx, cz = center[0], center[1]
    ux, uz = axis[0], axis[1]
    k = cx * uz - cz * ux
    A = r * uz - dz * ux
    B = -(dz * uz + r * ux)
    rho = math.sqrt(A * A + B * B)
    if rho <= abs(k):  # too close to the pitch axis to centre: face it
        pitch = math.atan2(B, A)
    else:
        c_phi, s_phi = A / rho, B / rho
        c_del = min(max(k / rho, -1.0), 1.0)
        s_del = math.sqrt(1.0 - c_del * c_del)
        best_c, best_s = 1.0, 0.0
        lam_best = -math.inf
        for sign in (1.0, -1.0):
            c = c_phi * c_del - sign * s_phi * s_del  # cos(phi + sign delta)
            s = s_phi * c_del + sign * c_phi * s_del  # sin(phi + sign delta)
            hx = c * r - s * dz  # the point in the head frame
            hz = s * r + c * dz
            lam = (hx - cx) * ux + (hz - cz) * uz  # distance along the optical axis
            if lam > lam_best:
                best_c, best_s = c, s
                lam_best = lam
        pitch = math.atan2(best_s, best_c)
    pitch = min(max(pitch, lower[1]), upper[1])
    return yaw, pitch


@jit_inline
def camera_pose(kind, pan, tilt, fixed_R, fixed_t, axes, end_R, end_t, R, t, work):
    """``T_base_cam`` of any kind of head at one posture, into ``R`` (3, 3) and ``t`` (3,).

    ``work`` is :func:`nao_kin.gaze.numeric.gaze_work`'s scratch.
    """
    if kind == CLOSED_FORM:
        head_pose(pan, tilt, fixed_t[0], end_R, end_t, R, t)
    elif kind == CHAIN:
        head_pose_chain(pan, tilt, fixed_R, fixed_t, axes, end_R, end_t, R, t, work)
    else:  # FIXED: the chain has no joints, its end is the camera in the base frame
        # element by element: a slice assignment compiles numba's shape-mismatch
        # error message (string formatting), seconds of the cold compile
        for r in range(3):
            for c in range(3):
                R[r, c] = end_R[r, c]
            t[r] = end_t[r]


@jit_inline
def gaze_target(kind, px, py, pz, fixed_R, fixed_t, axes, end_R, end_t, center, axis, lower,
                upper, pan, tilt, work):
    """The head angles centring ``p`` (from the current ``pan``, ``tilt``), within the limits."""
    if kind == CLOSED_FORM:
        return look_at(px, py, pz, fixed_t[0], center, axis, lower, upper)
    yaw, pitch, _ = look_at_chain(px, py, pz, fixed_R, fixed_t, axes, end_R, end_t, lower,
                                  upper, pan, tilt, work)
    return yaw, pitch


@jit_inline
def clip_pitch(yaw, pitch, knots_yaw, knots_lo, knots_hi):  # pragma: no cover - jitted
    """``pitch`` clipped to the yaw-dependent table's range at ``yaw`` (rad)."""
    lo, hi = pitch_bounds(yaw, knots_yaw, knots_lo, knots_hi)
    return min(max(pitch, lo), hi)


__all__ = ["CHAIN", "CLOSED_FORM", "FIXED", "HeadGeometry", "camera_pose", "clip_pitch",
           "gaze_target", "head_pose", "look_at"]
