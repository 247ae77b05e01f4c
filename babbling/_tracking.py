"""The sequential part of the observation model, compiled with numba (:mod:`babbling._jit`).

Frame ``k``'s head posture depends on whether, and where, the marker was seen
in frame ``k - 1``, so the head, the camera and the detector run as one loop
over the frames. Everything that does not depend on the head (the arm's
kinematics, every random draw) is computed before, batched. The head's kinds,
pose and gaze are :mod:`babbling._head`'s.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from babbling._head import FIXED, camera_pose, clip_pitch, gaze_target
from babbling._jit import jit, jit_loop
from nao_kin.gaze.numeric import gaze_work
from nao_kin.occlusion._kernel import blocked_arm, blocked_head
from nao_kin.occlusion._placement import scratch
from nao_kin.occlusion._segment import sight_segment

#: Frame status codes, as stored (see :class:`babbling.observation.FrameStatus`).
DETECTED, DEPTH, OUT_OF_IMAGE, GRAZING, DROPOUT = 0, 1, 2, 3, 4
OCCLUDED = 7
#: The loop's state carried from one call to the next (:func:`track` over chunks):
#: head pan, tilt, target pan, tilt, frames missing, previous u, v.
STATE_SIZE = 7
#: What the head does when the marker is lost.
HOLD, SEARCH = 0, 1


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
    blur_scale_sides: float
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
    external: bool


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
    p_base, n_base, head_noise, est_noise, u_drop, state, head, prm, occ, q_arm, c_arm,
    ext_found, ext_cam, head_true, head_meas, uv, depth, p_est, status,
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
    c_arm : ndarray, shape (n_moving_shapes, n, 3), m
        The centres of the arm's shapes at ``q_arm``
        (:func:`nao_kin.occlusion._placement.moving_centres`), for the
        rejection before the exact tests; shape (0, 0, 3) without occlusion.
    ext_found, ext_cam : ndarray, shapes (n,) bool, (n, 3) m
        With ``prm.external``: an outside detector's answer per frame (the
        rendered observer's), whether it found the marker and its estimate in
        the optical frame of the true head posture; it replaces the dropout
        and the noise model (a frame the gates pass but the detector misses
        is ``DROPOUT``, one it finds is ``DETECTED`` whatever the gates say).
        Shapes (0,), (0, 3) otherwise.
    head_true, head_meas, uv, depth, p_est, status : outputs, written in place
        shapes (n, n_head), (n, n_head), (n, 2), (n,), (n, 3), (n,); ``p_est``
        is NaN where the marker was not detected, ``uv`` NaN behind the camera.
    """
    # every work array made here: the loop runs without reference counting (babbling._jit)
    work = (np.empty((3, 3)), np.empty(3), np.empty((3, 3)), np.empty(3), np.empty((3, 3)),
            np.empty(3), gaze_work()) + scratch(
        occ.point_depth, occ.point_local, occ.arm_R.shape[0], occ.shape_moves, occ.centre_local)
    _frames(p_base, n_base, head_noise, est_noise, u_drop, state, head, prm, occ, q_arm, c_arm,
            ext_found, ext_cam, head_true, head_meas, uv, depth, p_est, status, work)


@jit_loop
def _frames(
    p_base, n_base, head_noise, est_noise, u_drop, state, head, prm, occ, q_arm, c_arm,
    ext_found, ext_cam, head_true, head_meas, uv, depth, p_est, status, work,
):  # pragma: no cover - jitted
    """:func:`track`'s loop over the frames; ``work`` its scratch arrays (no allocation here)."""
    kind, fR, ft, ax, eR, et = head.kind, head.fixed_R, head.fixed_t, head.axes, head.end_R, \
        head.end_t
    lower, upper = head.lower, head.upper
    moves = kind != FIXED
    table = prm.yaw_dependent_pitch and moves
    ky, klo, khi = head.pitch_yaw, head.pitch_lo, head.pitch_hi
    n = p_base.shape[0]
    R, t, Rm, tm, Ro, to, gw, o_pts, o_Rs, o_ts, o_centres = work
    f = 0.5 * (prm.fx + prm.fy)
    half_diag = prm.marker_side_m * math.sqrt(0.5) * f
    (o_kinds, o_firsts, o_sizes, o_owner, h_kinds, h_firsts, h_sizes, h_owner, h_object,
     h_points, h_chain_R, h_chain_t, h_chain_axes, h_chain_n, h_end_R, h_end_t, o_arm_R,
     o_arm_t, o_arm_axes, o_arm_spec, o_depth, o_local, o_moving, o_bound_r,
     o_behind, o_shape_moves, o_moving_shapes, _, o_centre_local,
     _) = occ  # unpacked once: per frame it cost more than the test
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
        camera_pose(kind, yaw, pitch, fR, ft, ax, eR, et, R, t, gw)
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
                        o_moving, o_bound_r, o_behind, o_shape_moves, o_moving_shapes, c_arm,
                        o_pts, o_Rs, o_ts, o_centres, prm.has_normal and facing > 0.0)
                if ok and hidden < 0 and h_kinds.shape[0] > 0:
                    hidden = blocked_head(
                        t[0], t[1], t[2], dx, dy, dz, h_kinds, h_firsts, h_sizes, h_owner,
                        h_object, h_points, h_chain_R, h_chain_t, h_chain_axes, h_chain_n,
                        h_end_R, h_end_t, yaw, pitch, Ro, to)
                if hidden >= 0:
                    code = OCCLUDED
            if code == DETECTED and not prm.external:
                speed = 0.0
                if prm.continuous and prev_u == prev_u:  # NaN before the first frame
                    du, dv = u - prev_u, v - prev_v
                    speed = math.sqrt(du * du + dv * dv) * prm.frame_rate_hz
                if prm.blur_scale_sides > 0.0:  # against the marker's side in the image
                    blur = speed * prm.exposure_s * z / (
                        f * prm.marker_side_m * prm.blur_scale_sides)
                else:
                    blur = speed * prm.exposure_s / prm.blur_scale_px
                p_miss = prm.dropout_base + (1.0 - prm.dropout_base) * (
                    1.0 - math.exp(-blur * blur))
                if u_drop[i] < p_miss:
                    code = DROPOUT
        if prm.external:
            if ext_found[i]:
                code = DETECTED
            elif code == DETECTED:
                code = DROPOUT
        prev_u, prev_v = u, v
        status[i] = code
        if code == DETECTED:
            if prm.external:
                ex, ey, ez = ext_cam[i, 0], ext_cam[i, 1], ext_cam[i, 2]
            else:  # lateral noise across the line of sight, depth noise along it
                s_lat = prm.lateral_noise_factor * z * prm.corner_noise_px / f
                s_dep = z * z * prm.corner_noise_px / (f * prm.marker_side_m)
                scale = 1.0 + s_dep * est_noise[i, 2] / z
                ex = x * scale + s_lat * est_noise[i, 0]
                ey = y * scale + s_lat * est_noise[i, 1]
                ez = z * scale
            camera_pose(kind, yaw_m, pitch_m, fR, ft, ax, eR, et, Rm, tm, gw)
            for r in range(3):
                p_est[i, r] = tm[r] + Rm[r, 0] * ex + Rm[r, 1] * ey + Rm[r, 2] * ez
            if moves:
                target_yaw, target_pitch = gaze_target(
                    kind, p_est[i, 0], p_est[i, 1], p_est[i, 2], fR, ft, ax, eR, et,
                    head.center, head.axis, lower, upper, yaw, pitch, gw)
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
