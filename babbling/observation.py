"""The observation model: a head that tracks, a camera that sees, a detector that errs.

:class:`Observer` watches any moving point given in a body's base frame (the
hand's marker during babbling; an object moved by a person in the pointing
experiment) through that body's camera (``body.camera`` at the configured
resolution), the same way for every body, with

- **head tracking**: while the marker was detected in the previous frame, the
  head turns towards the posture that centres its *estimated* position
  (``look_at``), speed-limited and within the head limits; when it is lost
  the head holds still, or returns to a search posture (``TrackingConfig``);
  with ``yaw_dependent_pitch`` on, the gaze target's pitch and the head's
  after each step stay within the body's yaw-dependent pitch table (the
  Nao's anti-collision table, :mod:`nao_kin.gaze.pitch_limits`);
- **gating**: a frame is a detection only if the marker lies in front of the
  camera within the depth range, wholly inside the image (a margin of its
  projected half-diagonal plus ``margin_px``), and faces the camera within
  ``max_view_angle_rad``; with ``occlusion`` on (off by default), the line
  of sight from the camera's optical centre to the marker must not pass
  through the body's own collision geometry (:mod:`nao_kin.occlusion`;
  status ``OCCLUDED``, not a detection, so the head does not re-aim); then
  random dropout with probability
  ``base + (1 - base)(1 - exp(-blur/blur_scale))``, ``blur`` being the
  marker's image speed times the exposure;
- **noise**: corner pixel noise ``sigma`` gives the pose estimate a depth
  error along the line of sight of ``z^2 sigma/(f s)`` and a lateral error of
  ``0.5 z sigma/f`` (the factor is configurable) (Abawi et al. 2004, see NAO_FACTS.md); head encoder
  noise; the estimate is mapped to the base frame with the *measured* head
  angles, as the robot would;
- **gross outliers** (``outlier_rate``, default 0): a detection is, with that
  probability, a wrong one; its estimate is replaced by a point drawn
  uniformly in the ball of radius ``outlier_scale_m`` around the true marker,
  and its status is ``OUTLIER`` (still a detection). The outliers are applied
  after the tracking loop, so the head is not misled by them (a
  simplification: a real head would glance at the wrong detection).

A body with a fixed camera (no head joints) is watched the same way, with
tracking off.

The sequential loop is :func:`babbling._tracking.track` (numba); every random
draw is made up front by :meth:`Observer.draw_noise`, so that any other
implementation fed the same draws gives the same frames. The outliers' draws
come after all the others, and only when ``outlier_rate > 0``, so that a zero
rate leaves every stream, and so every dataset, exactly as before.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from babbling import _body, _head, _tracking
from babbling._validate import as_matrix, check_float, check_instance
from babbling.config import ObservationConfig, TrackingConfig
from babbling.errors import DataError
from babbling.frames import OUTLIER_CODE
from babbling.observation_noise import ObservationNoise
from nao_kin import occlusion
from nao_kin.body import Body
from nao_kin.occlusion._kernel import no_occluders
from nao_kin.occlusion._placement import moving_centres

_NO_OCCLUDERS = no_occluders()
_NO_ARM = np.zeros((0, 0))
_NO_CENTRES = np.zeros((0, 0, 3))
_NO_FOUND = np.zeros(0, dtype=np.bool_)
_NO_CAM = np.zeros((0, 3))


class FrameStatus(IntEnum):
    """Why a frame is, or is not, a detection (stored per frame)."""

    DETECTED = _tracking.DETECTED
    #: Behind the camera, or outside the detector's depth range.
    DEPTH = _tracking.DEPTH
    #: Not wholly inside the image.
    OUT_OF_IMAGE = _tracking.OUT_OF_IMAGE
    #: Seen at too grazing an angle (or from behind).
    GRAZING = _tracking.GRAZING
    #: Visible, but missed (base rate plus motion blur).
    DROPOUT = _tracking.DROPOUT
    #: Hidden by the body's own collision geometry (``ObservationConfig.occlusion``).
    OCCLUDED = _tracking.OCCLUDED
    #: Not detected, reason not recorded (real robot logs).
    UNKNOWN = 5
    #: Detected, but wrongly: a gross outlier far from the marker (still in ``X``).
    OUTLIER = OUTLIER_CODE


@dataclass(frozen=True)
class Observation:
    """What the camera and the head did in each frame.

    Attributes
    ----------
    head_true_rad, head_meas_rad : ndarray, shape (n, n_head)
        Real and measured head angles, pan then tilt (rad; width 0 for a fixed camera).
    uv_px : ndarray, shape (n, 2)
        Where the marker's centre projects (px); NaN when behind the camera.
    depth_m : ndarray, shape (n,)
        The marker's depth (optical z, m); negative behind the camera.
    p_est_torso_m : ndarray, shape (n, 3)
        Estimated marker position in the base frame (m); NaN where not detected.
    status : ndarray of int8, shape (n,)
        A :class:`FrameStatus` per frame.
    """

    head_true_rad: np.ndarray
    head_meas_rad: np.ndarray
    uv_px: np.ndarray
    depth_m: np.ndarray
    p_est_torso_m: np.ndarray
    status: np.ndarray

    @property
    def detected(self) -> np.ndarray:
        """Boolean mask of the detections (outliers included), shape (n,)."""
        return (self.status == FrameStatus.DETECTED) | (self.status == FrameStatus.OUTLIER)

    @property
    def outlier(self) -> np.ndarray:
        """Boolean mask of the detections that are gross outliers, shape (n,)."""
        return self.status == FrameStatus.OUTLIER


class Observer:
    """The head, the camera and the marker detector of one configuration and body.

    Parameters
    ----------
    config : ObservationConfig, optional
    tracking : TrackingConfig, optional
        Bound to the body (:meth:`TrackingConfig.bind`): the stored attribute
        is the bound configuration.
    frame_rate_hz : float
        Frames per second of the rows given to :meth:`observe`.
    body : nao_kin.body.Body, optional
        The body whose camera watches; None is the Nao.
    model : nao_kin.body.Body, optional
        Deprecated spelling of ``body``.

    Raises
    ------
    ConfigError
        On a configuration of the wrong type, one that does not fit the body,
        or a bad frame rate.
    """

    def __init__(
        self,
        config: ObservationConfig | None = None,
        tracking: TrackingConfig | None = None,
        frame_rate_hz: float = 30.0,
        body: Body | None = None,
        *,
        model: Body | None = None,
    ) -> None:
        config = ObservationConfig() if config is None else config
        tracking = TrackingConfig() if tracking is None else tracking
        check_instance(config, "config", ObservationConfig)
        check_instance(tracking, "tracking", TrackingConfig)
        self.frame_rate_hz = check_float(frame_rate_hz, "frame_rate_hz", 0, 1000)
        self.body = _body.resolve(body, model)
        self.config = config.bind(self.body)
        self.tracking = tracking.bind(self.body)
        self.camera = self.config.camera(self.body)
        self.head = _head.HeadGeometry.of(self.body)
        #: The yaw-dependent pitch table applied to the head (``tracking.yaw_dependent_pitch``
        #: on and the body has one, :attr:`nao_kin.body.Body.head_pitch_limits`), else None.
        self.pitch_limits = (self.body.head_pitch_limits
                             if self.tracking.yaw_dependent_pitch and self.body.has_head
                             else None)
        #: The body's occluders when ``config.occlusion`` is on, else None.
        self.occluders = occlusion.occluders(self.body) if self.config.occlusion else None

    @property
    def focal_px(self) -> float:
        """Mean focal length (px), used by the noise model."""
        return 0.5 * (self.camera.fx + self.camera.fy)

    def depth_sigma_m(self, depth_m: np.ndarray) -> np.ndarray:
        """Standard deviation of the depth estimate, ``z^2 sigma_px / (f s)`` (m)."""
        c = self.config
        return np.asarray(depth_m) ** 2 * c.corner_noise_px / (self.focal_px * c.marker_side_m)

    def lateral_sigma_m(self, depth_m: np.ndarray) -> np.ndarray:
        """Standard deviation of each lateral coordinate, ``c z sigma_px / f`` (m, c = 0.5)."""
        c = self.config
        return c.lateral_noise_factor * np.asarray(depth_m) * c.corner_noise_px / self.focal_px

    def draw_noise(self, n_frames: int, rng: np.random.Generator) -> ObservationNoise:
        """All random draws for ``n_frames`` frames, in a fixed order.

        Head encoders, estimate, dropout; then, only if ``outlier_rate > 0``,
        the outliers' (one uniform, then a point in the unit ball per frame,
        for every frame whatever the rate, so that the outliers of a lower
        rate are a subset of those of a higher one, same seed).
        """
        head = rng.standard_normal((n_frames, self.body.n_head))
        head *= self.config.head_encoder_noise_rad
        estimate = rng.standard_normal((n_frames, 3))
        dropout_u = rng.random(n_frames)
        if self.config.outlier_rate == 0.0:
            return ObservationNoise(head, estimate, dropout_u)
        outlier_u = rng.random(n_frames)
        direction = rng.standard_normal((n_frames, 3))
        norm = np.linalg.norm(direction, axis=1, keepdims=True)
        direction /= np.where(norm > 0.0, norm, 1.0)
        radius = np.cbrt(rng.random(n_frames))[:, None]  # uniform in volume
        return ObservationNoise(head, estimate, dropout_u, outlier_u, direction * radius)

    def apply_outliers(self, p_torso: np.ndarray, p_est: np.ndarray, status: np.ndarray,
                       noise: ObservationNoise) -> None:
        """Turn the detections drawn as outliers into wrong ones, in place.

        Parameters
        ----------
        p_torso : ndarray, shape (n, 3), m
            True marker centres (base frame).
        p_est : ndarray, shape (n, 3), m
            Estimates; an outlier's becomes ``p_torso + outlier_scale_m * ball``.
        status : ndarray of int8, shape (n,)
            An outlier's ``DETECTED`` becomes ``OUTLIER``.
        noise : ObservationNoise
            Its ``outlier_u`` and ``outlier_ball`` (nothing happens without them).
        """
        rate = self.config.outlier_rate
        if rate == 0.0 or noise.outlier_u is None:
            return
        hit = (status == FrameStatus.DETECTED) & (noise.outlier_u < rate)
        p_est[hit] = p_torso[hit] + self.config.outlier_scale_m * noise.outlier_ball[hit]
        status[hit] = FrameStatus.OUTLIER

    def params(self, continuous: bool, has_normal: bool) -> _tracking.TrackingParams:
        """The loop's scalars for this configuration."""
        c, tr, cam = self.config, self.tracking, self.camera
        dt = 1.0 / self.frame_rate_hz
        search = self.search_posture()
        return _tracking.TrackingParams(
            fx=cam.fx, fy=cam.fy, cx=cam.cx, cy=cam.cy,
            width=float(cam.width), height=float(cam.height),
            marker_side_m=c.marker_side_m, margin_px=c.margin_px,
            depth_min_m=c.depth_min_m, depth_max_m=c.depth_max_m,
            cos_max_view=math.cos(c.max_view_angle_rad),
            dropout_base=c.dropout_base, exposure_s=c.exposure_s,
            blur_scale_px=c.blur_scale_px, blur_scale_sides=c.blur_scale_sides,
            corner_noise_px=c.corner_noise_px,
            lateral_noise_factor=c.lateral_noise_factor,
            frame_rate_hz=self.frame_rate_hz,
            max_step_pan_rad=tr.max_speed_rad_s[0] * dt,
            max_step_tilt_rad=tr.max_speed_rad_s[1] * dt,
            on_lost=_tracking.SEARCH if tr.on_lost == "search" else _tracking.HOLD,
            search_delay_frames=int(round(tr.search_delay_s * self.frame_rate_hz)),
            search_pan_rad=float(search[0]),
            search_tilt_rad=float(search[1]),
            continuous=bool(continuous), tracking=tr.enabled, has_normal=bool(has_normal),
            occlusion=bool(c.occlusion), end_margin_m=occlusion.END_MARGIN_M,
            yaw_dependent_pitch=self.pitch_limits is not None, external=False,
        )

    def _within_table(self, q_head: np.ndarray) -> np.ndarray:
        """``q_head`` (n_head,) with its pitch clipped to :attr:`pitch_limits` (if any)."""
        q = np.array(q_head, dtype=np.float64)
        if self.pitch_limits is not None:
            q = self.pitch_limits.clip(q)
        return q

    def search_posture(self) -> np.ndarray:
        """Where the head turns when the marker is lost long, shape (2,), rad.

        ``tracking.search_posture_rad`` (zeros for a fixed camera), its pitch
        clipped to :attr:`pitch_limits` when they apply.
        """
        posture = self.tracking.search_posture_rad
        return self._within_table(np.zeros(2) if posture is None else posture)

    def _arm_rows(self, q_arm: object | None, n: int) -> np.ndarray | None:
        """``q_arm`` as C-contiguous rows ``(n, n_arm)`` when occlusion is on; None when off."""
        if self.occluders is None:
            return None
        if q_arm is None:
            raise DataError("occlusion is on (ObservationConfig.occlusion): pass q_arm, the "
                            "arm posture of each frame, to observe")
        q = self.body.check_arm(as_matrix(q_arm, "q_arm", self.body.n_arm, finite=True))
        if q.shape[0] != n:
            raise DataError(f"q_arm holds {q.shape[0]} frames, p_torso {n}")
        return np.ascontiguousarray(q, dtype=np.float64)

    def initial_head(self, p0_base: np.ndarray) -> np.ndarray:
        """Head angles at the first frame, shape (n_head,): configured, or looking at ``p0_base``.

        Within :attr:`pitch_limits` when they apply (the configured posture's
        pitch is clipped to the table).
        """
        if not self.body.has_head:
            return np.empty(0)
        if self.tracking.initial_posture_rad is not None:
            return self._within_table(self.tracking.initial_posture_rad)
        return self.body.look_at(p0_base, yaw_dependent_pitch=self.pitch_limits is not None)[0]

    def observe(
        self,
        p_torso: object,
        normal_torso: object | None = None,
        *,
        noise: ObservationNoise | None = None,
        rng: np.random.Generator | None = None,
        continuous: bool = True,
        q_arm: object | None = None,
    ) -> Observation:
        """Watch a moving point, one frame per row.

        Parameters
        ----------
        p_torso : array-like, shape (n, 3), m
            The marker's centre in the body's base frame, frame by frame.
        normal_torso : array-like, shape (n, 3), optional
            Its unit normal (the side that must face the camera); None skips
            the viewing-angle gate (a marker that always faces the camera).
        noise : ObservationNoise, optional
            The draws to use; otherwise drawn from ``rng``.
        rng : numpy.random.Generator, optional
            Needed when ``noise`` is not given.
        continuous : bool
            False when consecutive rows are not one continuous motion (no
            motion blur then).
        q_arm : array-like, shape (n, n_arm), rad, optional
            The body's real arm posture per frame, which places the arm's
            collision geometry; needed when ``config.occlusion`` is on.

        Returns
        -------
        Observation

        Raises
        ------
        DataError
            On wrong shapes, non-finite positions, missing randomness, or
            occlusion on without ``q_arm``.
        """
        p = np.ascontiguousarray(as_matrix(p_torso, "p_torso", 3, finite=True))
        n = p.shape[0]
        if normal_torso is None:
            normals = np.zeros((n, 3))
        else:
            normals = np.ascontiguousarray(as_matrix(normal_torso, "normal_torso", 3,
                                                     finite=True))
            if normals.shape != p.shape:
                raise DataError(f"normal_torso has shape {normals.shape}, p_torso {p.shape}")
        if noise is None:
            if rng is None:
                raise DataError("pass rng (a numpy.random.Generator) or noise")
            noise = self.draw_noise(n, rng)
        elif len(noise) != n:
            raise DataError(f"noise holds {len(noise)} frames, p_torso {n}")
        elif self.config.outlier_rate > 0.0 and noise.outlier_u is None:
            raise DataError("outlier_rate > 0 needs noise drawn with it (draw_noise)")
        k = self.body.n_head
        out = Observation(
            head_true_rad=np.empty((n, k)), head_meas_rad=np.empty((n, k)),
            uv_px=np.empty((n, 2)), depth_m=np.empty(n), p_est_torso_m=np.empty((n, 3)),
            status=np.empty(n, dtype=np.int8),
        )
        if n == 0:
            return out
        rows_arm = self._arm_rows(q_arm, n)
        prm = self.params(continuous, normal_torso is not None)
        state = _tracking.initial_state(
            np.ascontiguousarray(self.initial_head(p[0]), dtype=np.float64))
        head_rad, estimate, dropout_u = (np.ascontiguousarray(a) for a in (
            noise.head_rad, noise.estimate, noise.dropout_u))
        if rows_arm is None:
            tables, rows_arm, centres = _NO_OCCLUDERS, _NO_ARM, _NO_CENTRES
        else:  # the arm's shapes' centres batched; their points placed in the loop, if need be
            tables = self.occluders.arrays()
            centres = moving_centres(tables, rows_arm)
        _tracking.track(
            p, normals, head_rad, estimate, dropout_u, state, self.head, prm, tables,
            rows_arm, centres, _NO_FOUND, _NO_CAM, out.head_true_rad, out.head_meas_rad,
            out.uv_px, out.depth_m, out.p_est_torso_m, out.status,
        )
        self.apply_outliers(p, out.p_est_torso_m, out.status, noise)
        return out
