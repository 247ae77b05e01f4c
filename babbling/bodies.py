"""Babbling on another robot's arm (:class:`nao_kin.bodies.ArmBody`), watched by a fixed camera.

The same experience as the Nao's, simplified where the body differs: the arm
follows a smooth random walk in its babbling ranges (the ``random_walk``
strategy's motion, :mod:`babbling._motion`), the arm encoders add noise, and
a fixed camera (no head to track with) sees the end frame when it projects
inside the image with a margin and lies in the depth range. The position
estimate carries the fiducial-marker noise of :mod:`babbling.observation`
(depth ``z^2 sigma/(f s)`` along the optical axis, lateral ``0.5 z sigma/f``)
and a base dropout rate; no viewing-angle gate and no motion blur (the
marker is taken to face the camera). The result holds the training pairs
``X`` (estimated end positions, base frame, m) and ``Y`` (measured joints).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from babbling import _motion
from babbling.errors import ConfigError
from babbling.session import check_session, n_frames_for
from babbling.workspace import occupied_voxels
from nao_kin.bodies import ArmBody


@dataclass(frozen=True)
class BodySession:
    """Every frame of a babbling session of an :class:`~nao_kin.bodies.ArmBody`.

    Attributes
    ----------
    body_name : str
    q_meas_rad : ndarray, shape (n, n_joints)
        Measured joints.
    p_true_m, p_est_m : ndarray, shape (n, 3)
        True and estimated end positions (base frame); NaN estimate where missed.
    detected : ndarray of bool, shape (n,)
    frame_rate_hz : float
    seed : int
    """

    body_name: str
    q_meas_rad: np.ndarray
    p_true_m: np.ndarray
    p_est_m: np.ndarray
    detected: np.ndarray
    frame_rate_hz: float
    seed: int

    @property
    def X(self) -> np.ndarray:
        """Estimated end positions of the detections, shape (m, 3)."""
        return self.p_est_m[self.detected]

    @property
    def Y(self) -> np.ndarray:
        """Measured joints of the detections, shape (m, n_joints)."""
        return self.q_meas_rad[self.detected]

    @property
    def n_frames(self) -> int:
        """Number of frames."""
        return int(self.detected.shape[0])

    @property
    def detection_rate(self) -> float:
        """Fraction of frames with a detection."""
        return float(self.detected.mean()) if self.n_frames else 0.0

    def n_voxels(self, voxel_m: float = 0.01) -> int:
        """Occupied voxels of the detections (workspace coverage)."""
        return occupied_voxels(self.X, voxel_m)


def babble_body(
    body: ArmBody,
    minutes: float = 10.0,
    seed: int = 0,
    *,
    frame_rate_hz: float = 30.0,
    speed_sd_rad_s: float = 0.3,
    correlation_time_s: float = 1.0,
    max_speed_rad_s: float = 0.5,
    encoder_noise_rad: float = 0.0017,
    marker_side_m: float = 0.06,
    corner_noise_px: float = 0.3,
    margin_px: float = 10.0,
    depth_range_m: tuple[float, float] = (0.1, 2.0),
    dropout: float = 0.02,
) -> BodySession:
    """Simulate a babbling session of ``body``'s arm under its fixed camera.

    Parameters
    ----------
    body : ArmBody
    minutes : float
    seed : int
        Seeds every draw (motion, encoders, camera), from independent streams.
    frame_rate_hz : float
    speed_sd_rad_s, correlation_time_s, max_speed_rad_s : float
        The random walk of the joints (as the ``random_walk`` strategy).
    encoder_noise_rad : float
        Standard deviation of the joint encoders.
    marker_side_m, corner_noise_px : float
        The marker and its corner noise (the estimate's noise).
    margin_px : float
        The projected end point must lie this far inside the image.
    depth_range_m : (float, float)
    dropout : float
        Probability that a visible frame is missed.

    Returns
    -------
    BodySession

    Raises
    ------
    ConfigError
        On a bad duration, seed, or body.
    """
    minutes, seed = check_session(minutes, seed)
    if not isinstance(body, ArmBody):
        raise ConfigError(f"body must be a nao_kin.bodies.ArmBody, got {type(body).__name__}")
    if not 0.0 <= dropout < 1.0:
        raise ConfigError(f"dropout must be in [0, 1), got {dropout!r}")
    n = n_frames_for(minutes, frame_rate_hz)
    k = body.n_joints
    s_motion, s_arm, s_cam = (np.random.default_rng(s)
                              for s in np.random.SeedSequence(seed).spawn(3))
    lo, hi = body.ranges_rad[:, 0], body.ranges_rad[:, 1]
    walk = _motion.smooth_walk(0.5 * (lo + hi), n, 1.0 / frame_rate_hz,
                               np.full(k, speed_sd_rad_s), correlation_time_s,
                               np.full(k, max_speed_rad_s), s_motion.standard_normal((n, k)))
    q_true = _motion.fold(walk, lo, hi)
    q_meas = np.clip(q_true + encoder_noise_rad * s_arm.standard_normal((n, k)),
                     body.lower, body.upper)
    p_true = body.positions(q_true)

    T = body.T_base_cam
    p_cam = (p_true - T[:3, 3]) @ T[:3, :3]
    uv, z = body.camera.project(p_cam)
    cam = body.camera
    f = 0.5 * (cam.fx + cam.fy)
    visible = cam.in_image(uv, margin_px) & (z > depth_range_m[0]) & (z < depth_range_m[1])
    noise = s_cam.standard_normal((n, 3))
    detected = visible & (s_cam.random(n) >= dropout)
    zc = np.where(visible, z, 0.0)
    sigma = np.column_stack([0.5 * zc * corner_noise_px / f] * 2
                            + [zc**2 * corner_noise_px / (f * marker_side_m)])
    p_est_cam = p_cam + sigma * noise
    p_est = p_est_cam @ T[:3, :3].T + T[:3, 3]
    p_est[~detected] = np.nan
    return BodySession(body.name, q_meas, p_true, p_est, detected, float(frame_rate_hz), seed)


__all__ = ["BodySession", "babble_body"]
