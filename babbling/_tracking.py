"""The sequential part of the observation model, compiled with numba (:mod:`babbling._jit`).

Frame ``k``'s head posture depends on whether, and where, the marker was seen
in frame ``k - 1``, so the head, the camera and the detector run as one loop
over the frames. Everything that does not depend on the head (the arm's
kinematics, every random draw) is computed before, batched.

The loop knows three kinds of head (:class:`HeadGeometry`, read off the
body's camera chain):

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
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from babbling._jit import jit, jit_inline
from nao_kin.errors import URDFError
from nao_kin.gaze import GazeGeometry, head_pose_chain, look_at_chain
from nao_kin.gaze.pitch_limits import pitch_bounds
from nao_kin.occlusion._kernel import blocked_arm, blocked_head, scratch, sight_segment

#: Frame status codes, as stored (see :class:`babbling.observation.FrameStatus`).
DETECTED, DEPTH, OUT_OF_IMAGE, GRAZING, DROPOUT = 0, 1, 2, 3, 4
OCCLUDED = 7
#: The loop's state carried from one call to the next (:func:`track` over chunks):
#: head pan, tilt, target pan, tilt, frames missing, previous u, v.
STATE_SIZE = 7
#: What the head does when the marker is lost.
HOLD, SEARCH = 0, 1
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


class TrackingParams(NamedTuple):
    """Scalars of the loop (SI units, pixels), built by :class:`babbling.observation.Observer`."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: float
    height: float
    marker_side_m: float
    margin_px: float
    depth_min_m: float
    depth_max_m: float
    cos_max_view: float
    dropout_base: float
    exposure_s: float
    blur_scale_px: float
    corner_noise_px: float
    lateral_noise_factor: float
    frame_rate_hz: float
    max_step_pan_rad: float
    max_step_tilt_rad: float
    on_lost: int
    search_delay_frames: int
    search_pan_rad: float
    search_tilt_rad: float
    continuous: bool
    tracking: bool
    has_normal: bool
    occlusion: bool
    end_margin_m: float
    yaw_dependent_pitch: bool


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
def camera_pose(kind, pan, tilt, fixed_R, fixed_t, axes, end_R, end_t, R, t):
    """``T_base_cam`` of any kind of head at one posture, into ``R`` (3, 3) and ``t`` (3,)."""
    if kind == CLOSED_FORM:
        head_pose(pan, tilt, fixed_t[0], end_R, end_t, R, t)
    elif kind == CHAIN:
        head_pose_chain(pan, tilt, fixed_R, fixed_t, axes, end_R, end_t, R, t)
    else:  # FIXED: the chain has no joints, its end is the camera in the base frame
        # element by element: a slice assignment compiles numba's shape-mismatch
        # error message (string formatting), seconds of the cold compile
        for r in range(3):
            for c in range(3):
                R[r, c] = end_R[r, c]
            t[r] = end_t[r]


@jit_inline
def gaze_target(kind, px, py, pz, fixed_R, fixed_t, axes, end_R, end_t, center, axis, lower,
                upper, pan, tilt):
    """The head angles centring ``p`` (from the current ``pan``, ``tilt``), within the limits."""
    if kind == CLOSED_FORM:
        return look_at(px, py, pz, fixed_t[0], center, axis, lower, upper)
    yaw, pitch, _ = look_at_chain(px, py, pz, fixed_R, fixed_t, axes, end_R, end_t, lower,
                                  upper, pan, tilt)
    return yaw, pitch


@jit_inline
def clip_pitch(yaw, pitch, knots_yaw, knots_lo, knots_hi):  # pragma: no cover - jitted
    """``pitch`` clipped to the yaw-dependent table's range at ``yaw`` (rad)."""
    lo, hi = pitch_bounds(yaw, knots_yaw, knots_lo, knots_hi)
    return min(max(pitch, lo), hi)


def initial_state(q_head0: np.ndarray) -> np.ndarray:
    """The loop's state before the first frame, shape (STATE_SIZE,): the head at ``q_head0``."""
    state = np.zeros(STATE_SIZE)
    if q_head0.shape[0] >= 2:
        state[0] = state[2] = q_head0[0]
        state[1] = state[3] = q_head0[1]
    state[5] = state[6] = math.nan
    return state


@jit
def track(
    p_base, n_base, head_noise, est_noise, u_drop, state, head, prm, occ, q_arm,
    head_true, head_meas, uv, depth, p_est, status,
):  # pragma: no cover - jitted
    """Run head tracking and the marker detector over a run of frames.

    Parameters
    ----------
    p_base, n_base : ndarray, shape (n, 3)
        True marker centre (m) and unit normal in the base frame.
    head_noise : ndarray, shape (n, n_head), rad
        Head encoder errors (already scaled).
    est_noise : ndarray, shape (n, 3)
        Standard normal draws: lateral x, lateral y, depth.
    u_drop : ndarray, shape (n,)
        Uniform draws in [0, 1) for the dropout.
    state : ndarray, shape (STATE_SIZE,)
        The loop's state before the first of these frames (:func:`initial_state`);
        written: the state after the last, so that the next run continues it.
    head : HeadGeometry
    prm : TrackingParams
    occ : nao_kin.occlusion._kernel.OccluderArrays
        The body's occluders (``prm.occlusion``), or empty tables.
    q_arm : ndarray, shape (n, n_arm), rad
        The arm's real posture per frame, which places its occluders (only in
        the frames that pass the other gates); shape (0, 0) without occlusion.
    head_true, head_meas, uv, depth, p_est, status : outputs, written in place
        shapes (n, n_head), (n, n_head), (n, 2), (n,), (n, 3), (n,); ``p_est``
        is NaN where the marker was not detected, ``uv`` NaN behind the camera.
    """
    kind, fR, ft, ax, eR, et = head.kind, head.fixed_R, head.fixed_t, head.axes, head.end_R, \
        head.end_t
    lower, upper = head.lower, head.upper
    moves = kind != FIXED
    table = prm.yaw_dependent_pitch and moves
    ky, klo, khi = head.pitch_yaw, head.pitch_lo, head.pitch_hi
    n = p_base.shape[0]
    R = np.empty((3, 3))
    t = np.empty(3)
    Rm = np.empty((3, 3))
    tm = np.empty(3)
    f = 0.5 * (prm.fx + prm.fy)
    half_diag = prm.marker_side_m * math.sqrt(0.5) * f
    Ro = np.empty((3, 3))
    to = np.empty(3)
    (o_kinds, o_firsts, o_sizes, o_owner, h_kinds, h_firsts, h_sizes, h_owner, h_object,
     h_points, h_chain_R, h_chain_t, h_chain_axes, h_chain_n, h_end_R, h_end_t, o_arm_R,
     o_arm_t, o_arm_axes, o_arm_spec, o_depth, o_local, o_moving, o_bound_r,
     o_behind) = occ  # unpacked once: per frame it cost more than the test
    o_pts, o_Rs, o_ts = scratch(o_depth, o_local, o_arm_R.shape[0])
    yaw, pitch, target_yaw, target_pitch = state[0], state[1], state[2], state[3]
    yaw_m, pitch_m = yaw, pitch
    missing = int(state[4])
    prev_u, prev_v = state[5], state[6]
    for i in range(n):
        if moves:
            head_true[i, 0], head_true[i, 1] = yaw, pitch
            yaw_m = min(max(yaw + head_noise[i, 0], lower[0]), upper[0])
            pitch_m = min(max(pitch + head_noise[i, 1], lower[1]), upper[1])
            head_meas[i, 0], head_meas[i, 1] = yaw_m, pitch_m
        camera_pose(kind, yaw, pitch, fR, ft, ax, eR, et, R, t)
        d0, d1, d2 = p_base[i, 0] - t[0], p_base[i, 1] - t[1], p_base[i, 2] - t[2]
        x = R[0, 0] * d0 + R[1, 0] * d1 + R[2, 0] * d2  # p_cam = R^T (p - t)
        y = R[0, 1] * d0 + R[1, 1] * d1 + R[2, 1] * d2
        z = R[0, 2] * d0 + R[1, 2] * d1 + R[2, 2] * d2
        depth[i] = z
        if z > 0.0:
            u = prm.fx * x / z + prm.cx
            v = prm.fy * y / z + prm.cy
        else:
            u, v = math.nan, math.nan
        uv[i, 0], uv[i, 1] = u, v
        code = DETECTED
        facing = 0.0
        if not (z >= prm.depth_min_m and z <= prm.depth_max_m):
            code = DEPTH
        else:
            m = half_diag / z + prm.margin_px
            if not (u >= m and u < prm.width - m and v >= m and v < prm.height - m):
                code = OUT_OF_IMAGE
            elif prm.has_normal:
                n0, n1, n2 = n_base[i, 0], n_base[i, 1], n_base[i, 2]
                nx = R[0, 0] * n0 + R[1, 0] * n1 + R[2, 0] * n2
                ny = R[0, 1] * n0 + R[1, 1] * n1 + R[2, 1] * n2
                nz = R[0, 2] * n0 + R[1, 2] * n1 + R[2, 2] * n2
                facing = -(nx * x + ny * y + nz * z) / math.sqrt(x * x + y * y + z * z)
                if facing < prm.cos_max_view:
                    code = GRAZING
            if code == DETECTED and prm.occlusion:
                dx, dy, dz, ok = sight_segment(t[0], t[1], t[2], p_base[i, 0], p_base[i, 1],
                                               p_base[i, 2], prm.end_margin_m)
                hidden = -1
                if ok:
                    hidden = blocked_arm(
                        t[0], t[1], t[2], dx, dy, dz, q_arm, i, o_kinds, o_firsts, o_sizes,
                        o_owner, o_arm_R, o_arm_t, o_arm_axes, o_arm_spec, o_depth, o_local,
                        o_moving, o_bound_r, o_behind, o_pts, o_Rs, o_ts,
                        prm.has_normal and facing > 0.0)
                if ok and hidden < 0 and h_kinds.shape[0] > 0:
                    hidden = blocked_head(
                        t[0], t[1], t[2], dx, dy, dz, h_kinds, h_firsts, h_sizes, h_owner,
                        h_object, h_points, h_chain_R, h_chain_t, h_chain_axes, h_chain_n,
                        h_end_R, h_end_t, yaw, pitch, Ro, to)
                if hidden >= 0:
                    code = OCCLUDED
            if code == DETECTED:
                speed = 0.0
                if prm.continuous and prev_u == prev_u:  # NaN before the first frame
                    du, dv = u - prev_u, v - prev_v
                    speed = math.sqrt(du * du + dv * dv) * prm.frame_rate_hz
                blur = speed * prm.exposure_s / prm.blur_scale_px
                p_miss = prm.dropout_base + (1.0 - prm.dropout_base) * (
                    1.0 - math.exp(-blur * blur))
                if u_drop[i] < p_miss:
                    code = DROPOUT
        prev_u, prev_v = u, v
        status[i] = code
        if code == DETECTED:
            # lateral noise across the line of sight, depth noise along it
            s_lat = prm.lateral_noise_factor * z * prm.corner_noise_px / f
            s_dep = z * z * prm.corner_noise_px / (f * prm.marker_side_m)
            scale = 1.0 + s_dep * est_noise[i, 2] / z
            ex = x * scale + s_lat * est_noise[i, 0]
            ey = y * scale + s_lat * est_noise[i, 1]
            ez = z * scale
            camera_pose(kind, yaw_m, pitch_m, fR, ft, ax, eR, et, Rm, tm)
            for r in range(3):
                p_est[i, r] = tm[r] + Rm[r, 0] * ex + Rm[r, 1] * ey + Rm[r, 2] * ez
            if moves:
                target_yaw, target_pitch = gaze_target(
                    kind, p_est[i, 0], p_est[i, 1], p_est[i, 2], fR, ft, ax, eR, et,
                    head.center, head.axis, lower, upper, yaw, pitch)
                if table:
                    target_pitch = clip_pitch(target_yaw, target_pitch, ky, klo, khi)
            missing = 0
        else:
            for r in range(3):
                p_est[i, r] = math.nan
            missing += 1
            if prm.on_lost == SEARCH and missing > prm.search_delay_frames:
                target_yaw, target_pitch = prm.search_pan_rad, prm.search_tilt_rad
            else:
                target_yaw, target_pitch = yaw, pitch
        if prm.tracking:
            yaw += min(max(target_yaw - yaw, -prm.max_step_pan_rad), prm.max_step_pan_rad)
            pitch += min(max(target_pitch - pitch, -prm.max_step_tilt_rad),
                         prm.max_step_tilt_rad)
            if table:  # a step between two postures within the table may leave it
                pitch = clip_pitch(yaw, pitch, ky, klo, khi)
    state[0], state[1], state[2], state[3] = yaw, pitch, target_yaw, target_pitch
    state[4] = missing
    state[5], state[6] = prev_u, prev_v
