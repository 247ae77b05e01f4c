"""The babbling pipeline written the obvious way: one frame at a time, with Pinocchio.

This is the yardstick for :func:`babbling.babble`: fed the same draws
(:class:`~babbling.session.SessionDraws`) it must give the same frames, and
``nao-pointing bench`` times the two side by side. Per frame it calls
``pinocchio.forwardKinematics`` and ``updateFramePlacement`` for the marker,
hand and camera frames of the body, projects with its
:class:`nao_kin.PinholeCamera`, and turns the head with ``body.look_at``. It
is slow (tens of microseconds per frame) and is not used to make datasets.
With occlusion on, each frame that passes the other gates asks the
stand-alone :func:`nao_kin.occlusion.first_occluder` at that frame's arm and
head postures (itself checked against coal in its own tests). With
``TrackingConfig.yaw_dependent_pitch`` on, ``look_at`` and every head step
keep the pitch within the body's table (:attr:`Observer.pitch_limits`).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from babbling.config import BabblingConfig
from babbling.frames import BodyLayout, Frames
from babbling.observation import FrameStatus, Observer
from babbling.session import SessionDraws
from nao_kin.body import Body
from nao_kin.occlusion import first_occluder


def _q_index(model: pin.Model, names: tuple[str, ...]) -> list[int]:
    return [model.joints[model.getJointId(n)].idx_q for n in names]


def babble_frames_per_frame(
    draws: SessionDraws,
    config: BabblingConfig,
    continuous: bool,
    body: Body,
) -> Frames:
    """Run the session of ``draws`` frame by frame.

    Parameters
    ----------
    draws : SessionDraws
        Commands and noise, e.g. from :func:`babbling.session.draw_session`.
    config : BabblingConfig
    continuous : bool
        The strategy's ``continuous`` flag (motion blur on or off).
    body : nao_kin.body.Body

    Returns
    -------
    Frames
        As :func:`babbling.babble` makes them from the same draws.
    """
    obs_cfg, trk = config.observation, config.tracking
    observer = Observer(obs_cfg, trk, config.frame_rate_hz, body)
    trk = observer.tracking
    cam = observer.camera
    f = observer.focal_px
    pm = body.model
    data = pm.createData()
    arm_idx = _q_index(pm, body.arm_joints)
    head_idx = _q_index(pm, body.head_joints)
    base_id = pm.getFrameId(body.base_frame)
    fid = [pm.getFrameId(name) for name in (body.marker_frame, body.hand_frame,
                                            body.camera_frame)]
    q = pin.neutral(pm)

    def placements(q: np.ndarray) -> list[pin.SE3]:
        """Marker, hand and camera in the base frame, at configuration ``q``."""
        pin.forwardKinematics(pm, data, q)
        base = pin.updateFramePlacement(pm, data, base_id)
        return [base.actInv(pin.updateFramePlacement(pm, data, i)) for i in fid]

    n = draws.arm_cmd_rad.shape[0]
    dt = 1.0 / config.frame_rate_hz
    step = np.array(trk.max_speed_rad_s) * dt
    delay = int(round(trk.search_delay_s * config.frame_rate_hz))
    table = observer.pitch_limits
    cos_max = math.cos(obs_cfg.max_view_angle_rad)
    noise = draws.observation
    cols = Frames.empty(n, BodyLayout.of(body))
    head = None
    target = None
    missing = 0
    prev_uv = None
    for k in range(n):
        q_arm = draws.arm_cmd_rad[max(k - config.arm_lag_frames, 0)]
        q[arm_idx] = q_arm
        if head is None:  # the first frame: look at the marker (or the configured posture)
            q[head_idx] = 0.0
            head = observer.initial_head(placements(q)[0].translation.copy())
            target = head.copy()
        q[head_idx] = head
        marker, hand, camera = placements(q)
        p_cam = camera.actInv(marker.translation)
        n_cam = camera.rotation.T @ marker.rotation[:, 2]
        head_meas = np.clip(head + noise.head_rad[k], body.head_lower, body.head_upper)
        z = p_cam[2]
        uv = cam.project(p_cam)[0] if z > 0 else np.full(2, np.nan)

        if not obs_cfg.depth_min_m <= z <= obs_cfg.depth_max_m:
            status = FrameStatus.DEPTH
        elif not cam.in_image(uv, obs_cfg.marker_side_m * math.sqrt(0.5) * f / z
                              + obs_cfg.margin_px):
            status = FrameStatus.OUT_OF_IMAGE
        elif body.marker_has_normal and (
                -float(n_cam @ p_cam) / float(np.linalg.norm(p_cam)) < cos_max):
            status = FrameStatus.GRAZING
        elif obs_cfg.occlusion and first_occluder(body, q_arm, head) >= 0:
            status = FrameStatus.OCCLUDED
        else:
            moving = continuous and prev_uv is not None and not np.isnan(prev_uv).any()
            blur_px = (float(np.linalg.norm(uv - prev_uv)) * config.frame_rate_hz
                       * obs_cfg.exposure_s) if moving else 0.0
            miss = obs_cfg.dropout_base + (1 - obs_cfg.dropout_base) * (
                1 - math.exp(-(obs_cfg.blur_ratio(blur_px, z, f) ** 2)))
            status = FrameStatus.DROPOUT if noise.dropout_u[k] < miss else FrameStatus.DETECTED
        prev_uv = uv

        cols["t_s"][k] = k * dt
        cols["arm_cmd_rad"][k] = draws.arm_cmd_rad[k]
        cols["arm_meas_rad"][k] = np.clip(q_arm + draws.arm_noise_rad[k], body.arm_lower,
                                          body.arm_upper)
        cols["head_true_rad"][k] = head
        cols["head_meas_rad"][k] = head_meas
        cols["hand_true_m"][k] = hand.translation
        cols["marker_true_m"][k] = marker.translation
        cols["uv_px"][k] = uv
        cols["depth_m"][k] = z
        cols["status"][k] = status

        if status == FrameStatus.DETECTED:
            sigma_depth = z * z * obs_cfg.corner_noise_px / (f * obs_cfg.marker_side_m)
            sigma_lateral = obs_cfg.lateral_noise_factor * z * obs_cfg.corner_noise_px / f
            e = noise.estimate[k]
            p_est_cam = p_cam * (1.0 + sigma_depth * e[2] / z)
            p_est_cam[:2] += sigma_lateral * e[:2]
            q[head_idx] = head_meas
            p_est = placements(q)[2].act(p_est_cam)
            cols["marker_est_m"][k] = p_est
            target = body.look_at(p_est, yaw_dependent_pitch=table is not None)[0] \
                if body.has_head else head
            missing = 0
        else:
            missing += 1
            lost_long = trk.on_lost == "search" and missing > delay
            target = observer.search_posture() if lost_long and body.has_head \
                else head.copy()
        if trk.enabled:
            head = head + np.clip(target - head, -step, step)
            if table is not None:  # the new pitch within the table at the new yaw
                head = table.clip(head)
    observer.apply_outliers(cols["marker_true_m"], cols["marker_est_m"], cols["status"], noise)
    return Frames(**cols)
