"""A synthetic babbling session: strategy -> arm -> kinematics -> head and camera -> dataset.

:func:`babble` is the whole pipeline. The random draws come from three
independent streams spawned from ``seed`` (strategy, arm encoders, camera and
head), so changing the strategy does not change the sensor noise and the same
``(minutes, seed, strategy, config)`` always gives the same bytes.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from babbling.config import BabblingConfig, default_model
from babbling.dataset import BabblingDataset
from babbling.errors import ConfigError
from babbling.frames import Frames
from babbling.observation import Observation, ObservationNoise, Observer
from babbling.strategies import StrategyConfig, get_strategy
from nao_kin import NaoModel
from nao_kin.errors import NaoKinError
from nao_kin.model import MARKER_FRAME

#: Stages reported to ``progress``, in order.
STAGES = ("strategy", "kinematics", "camera", "dataset")


@dataclass(frozen=True)
class SessionDraws:
    """Every random draw of a session and the strategy's commands, before any kinematics.

    Attributes
    ----------
    arm_cmd_rad : ndarray, shape (n, 4)
        Commanded arm postures.
    arm_noise_rad : ndarray, shape (n, 4)
        Arm encoder errors.
    observation : ObservationNoise
    """

    arm_cmd_rad: np.ndarray
    arm_noise_rad: np.ndarray
    observation: ObservationNoise

    def head(self, n: int) -> SessionDraws:
        """The draws of the first ``n`` frames."""
        return SessionDraws(self.arm_cmd_rad[:n], self.arm_noise_rad[:n],
                            self.observation.head(n))


def n_frames_for(minutes: float, frame_rate_hz: float) -> int:
    """Number of frames of a session of ``minutes`` (at least 1)."""
    return max(1, int(round(minutes * 60.0 * frame_rate_hz)))


def check_session(minutes: object, seed: object) -> tuple[float, int]:
    """Validate ``minutes`` (> 0, finite) and ``seed`` (int >= 0)."""
    if isinstance(minutes, bool) or not isinstance(minutes, numbers.Real) or not (
        math.isfinite(minutes) and 0 < minutes <= 24 * 60
    ):
        raise ConfigError(f"minutes must be a number in (0, 1440], got {minutes!r}")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ConfigError(f"seed must be an integer >= 0, got {seed!r}")
    return float(minutes), int(seed)


def draw_session(
    n_frames: int, seed: int, strategy: StrategyConfig, config: BabblingConfig,
    observer: Observer, model: NaoModel,
) -> SessionDraws:
    """The strategy's commands and all sensor noise of a session.

    Raises
    ------
    ConfigError
        If the strategy returns postures of the wrong shape, non-finite, or
        outside the joint limits.
    """
    s_strategy, s_arm, s_obs = np.random.SeedSequence(seed).spawn(3)
    q_cmd = strategy.trajectory(n_frames, config.frame_rate_hz, np.random.default_rng(s_strategy))
    q_cmd = np.array(q_cmd, dtype=np.float64, order="C")  # ours: the dataset keeps it
    if q_cmd.shape != (n_frames, 4):
        raise ConfigError(
            f"strategy {strategy.name!r} returned shape {q_cmd.shape}, expected ({n_frames}, 4)"
        )
    try:
        model.check_arm(q_cmd)
    except NaoKinError as exc:
        raise ConfigError(
            f"strategy {strategy.name!r} commanded an invalid posture: {exc}"
        ) from None
    arm_noise = np.random.default_rng(s_arm).standard_normal((n_frames, 4))
    arm_noise *= config.arm_encoder_noise_rad
    obs_noise = observer.draw_noise(n_frames, np.random.default_rng(s_obs))
    return SessionDraws(q_cmd, arm_noise, obs_noise)


def arm_motion(
    draws: SessionDraws, lag_frames: int, model: NaoModel
) -> tuple[np.ndarray, np.ndarray]:
    """Real and measured arm postures: the command delayed, plus encoder noise.

    Returns
    -------
    q_true, q_meas : ndarray, shape (n, 4), rad
        The measured angles are clipped to the joint limits (encoders read
        within the mechanical range).
    """
    q_cmd = draws.arm_cmd_rad
    lag = min(lag_frames, q_cmd.shape[0])
    q_true = np.empty_like(q_cmd)
    q_true[:lag] = q_cmd[0]
    q_true[lag:] = q_cmd[: q_cmd.shape[0] - lag]
    q_meas = q_true + draws.arm_noise_rad
    np.maximum(q_meas, model.arm_lower, out=q_meas)
    np.minimum(q_meas, model.arm_upper, out=q_meas)
    return q_true, q_meas


def babble(
    minutes: float = 40.0,
    seed: int = 0,
    strategy: str | StrategyConfig = "random_targets",
    config: BabblingConfig | None = None,
    *,
    model: NaoModel | None = None,
    progress: Callable[[str], None] | None = None,
) -> BabblingDataset:
    """Simulate a babbling session of the Nao's left arm, watched by its bottom camera.

    Parameters
    ----------
    minutes : float
        Duration; the session has ``round(minutes * 60 * frame_rate_hz)`` frames.
    seed : int
        Seeds every random draw (>= 0).
    strategy : str or StrategyConfig
        A registered name (``random_targets``, ``uniform``, ``random_walk``, ...)
        with its default parameters, or a configured strategy.
    config : BabblingConfig, optional
        Frame rate, arm sensors, camera and head tracking; defaults if None.
    model : NaoModel, optional
        The body (the project's URDF by default).
    progress : callable, optional
        Called with each stage's name (:data:`STAGES`) as it starts.

    Returns
    -------
    BabblingDataset
        Every frame, and ``X`` (estimated marker positions of the detections,
        torso frame, m) with ``Y`` (the measured arm joints of the same frames).

    Raises
    ------
    ConfigError
        On an invalid duration, seed, strategy or configuration.
    """
    minutes, seed = check_session(minutes, seed)
    strategy = get_strategy(strategy)
    config = BabblingConfig() if config is None else config
    if not isinstance(config, BabblingConfig):
        raise ConfigError(f"config must be a BabblingConfig, got {type(config).__name__}")
    model = default_model() if model is None else model
    report = progress if progress is not None else (lambda stage: None)
    n = n_frames_for(minutes, config.frame_rate_hz)
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, model)

    report("strategy")
    draws = draw_session(n, seed, strategy, config, observer, model)
    report("kinematics")
    q_true, q_meas = arm_motion(draws, config.arm_lag_frames, model)
    marker, normal = marker_points(model, q_true)
    hand = model.hand_position(q_true)
    report("camera")
    obs = observer.observe(marker, normal, noise=draws.observation,
                           continuous=strategy.continuous)
    report("dataset")
    frames = session_frames(config.frame_rate_hz, draws, q_meas, hand, marker, obs)
    return BabblingDataset(frames, config=config, strategy=strategy, seed=seed, minutes=minutes)


def marker_points(model: NaoModel, q_arm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The marker's centre and normal in the torso frame for validated postures.

    The normal is the marker frame's z axis, taken as the difference of two
    points of that frame (its origin and the point 1 m along z), both from the
    batched position kernel, which is several times faster than full poses.

    Parameters
    ----------
    model : NaoModel
    q_arm : ndarray, shape (n, 4), rad, within the limits

    Returns
    -------
    p_torso : ndarray, shape (n, 3), m
    normal_torso : ndarray, shape (n, 3), unit vectors
    """
    chain = model.chain(MARKER_FRAME)
    tip = dataclasses.replace(chain, end_t=chain.end_t + chain.end_R[:, 2])
    p = chain.positions(q_arm)
    return p, tip.positions(q_arm) - p


def session_frames(
    frame_rate_hz: float, draws: SessionDraws, q_meas: np.ndarray, hand_m: np.ndarray,
    marker_m: np.ndarray, obs: Observation,
) -> Frames:
    """Assemble the per-frame records."""
    n = q_meas.shape[0]
    return Frames.adopt(
        t_s=np.arange(n) / frame_rate_hz,
        arm_cmd_rad=draws.arm_cmd_rad,
        arm_meas_rad=q_meas,
        head_true_rad=obs.head_true_rad,
        head_meas_rad=obs.head_meas_rad,
        hand_true_m=hand_m,
        marker_true_m=marker_m,
        marker_est_m=obs.p_est_torso_m,
        uv_px=obs.uv_px,
        depth_m=obs.depth_m,
        status=obs.status,
    )
