"""Motor babbling strategies: how the commanded arm posture evolves, frame by frame.

A strategy is a frozen configuration dataclass (a :class:`StrategyConfig`)
whose :meth:`~StrategyConfig.trajectory` turns a number of frames, the frame
rate and a ``numpy.random.Generator`` into the commanded postures
``(n_frames, 4)`` (rad, :data:`nao_kin.ARM_JOINTS` order). Strategies are
looked up by name in a small registry, so that new ones (e.g. goal babbling)
plug in with :func:`register_strategy` and are then usable everywhere a name
is accepted (``babble(strategy=...)``, ``nao-pointing babble --strategy``,
dataset files).

Built in:

``random_targets`` (the paper's)
    For each joint a random target angle within a sub-range of its limits;
    the joints move there under per-joint speed and acceleration limits and a
    new target is drawn when the old one is reached. Consecutive frames are
    correlated, so the first minutes cover only part of the workspace.
``uniform``
    Independent postures, uniform in the ranges: the control without time
    correlation (as if each frame were taken at rest; no motion blur).
``random_walk``
    Smooth random walk: velocities follow an Ornstein-Uhlenbeck process,
    clipped to the speed limits, reflected at the range bounds.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from babbling import _motion
from babbling._validate import check_bool, check_float, check_posture, check_ranges, check_vector
from babbling.config import Config, default_model
from babbling.errors import ConfigError

#: The default babbling ranges (rad), [LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll]:
#: the sub-ranges of the limits in which the back-of-hand marker stays visible to a
#: tracking head for about 95% of uniformly drawn postures (see docs/babbling.md).
DEFAULT_RANGES_RAD = ((-0.75, 0.50), (-0.30, 0.70), (0.55, 1.30), (-1.50, -0.10))

_REGISTRY: dict[str, type[StrategyConfig]] = {}


class StrategyConfig(Config):
    """Base of the strategy configurations.

    Subclasses are frozen dataclasses with a class attribute ``name`` (the
    registry key) and ``continuous`` (False when consecutive frames are not
    a continuous motion, which switches off motion blur), and implement
    :meth:`trajectory`.
    """

    name: ClassVar[str] = ""
    continuous: ClassVar[bool] = True

    def trajectory(self, n_frames: int, frame_rate_hz: float, rng: np.random.Generator
                   ) -> np.ndarray:
        """Commanded arm postures.

        Parameters
        ----------
        n_frames : int
        frame_rate_hz : float
        rng : numpy.random.Generator
            The only source of randomness.

        Returns
        -------
        ndarray, shape (n_frames, 4), rad, within the arm's joint limits
        """
        raise NotImplementedError

    def _check_common(self) -> None:
        m = default_model()
        self._set("ranges_rad", check_ranges(self.ranges_rad, "ranges_rad", m.arm_joints,
                                             m.arm_lower, m.arm_upper))

    @property
    def low(self) -> np.ndarray:
        """Lower ends of the ranges, shape (4,), rad."""
        return np.array([r[0] for r in self.ranges_rad])

    @property
    def high(self) -> np.ndarray:
        """Upper ends of the ranges, shape (4,), rad."""
        return np.array([r[1] for r in self.ranges_rad])

    def _start(self, start: tuple[float, ...] | None) -> np.ndarray:
        return 0.5 * (self.low + self.high) if start is None else np.array(start)


def register_strategy(cls: type[StrategyConfig]) -> type[StrategyConfig]:
    """Class decorator: make a :class:`StrategyConfig` subclass available by its ``name``.

    Raises
    ------
    ConfigError
        If ``cls`` is not a StrategyConfig with a non-empty ``name``, or the
        name is taken by another class.
    """
    if not (isinstance(cls, type) and issubclass(cls, StrategyConfig) and cls.name):
        raise ConfigError(f"{cls!r} must subclass StrategyConfig and set a class attribute name")
    other = _REGISTRY.get(cls.name)
    if other is not None and other.__qualname__ != cls.__qualname__:
        raise ConfigError(f"strategy name {cls.name!r} is already registered by {other!r}")
    _REGISTRY[cls.name] = cls
    return cls


def strategy_names() -> list[str]:
    """The registered strategy names, sorted."""
    return sorted(_REGISTRY)


def get_strategy(strategy: str | StrategyConfig, **params: object) -> StrategyConfig:
    """A strategy configuration from a name (with parameters) or an instance.

    Raises
    ------
    ConfigError
        On an unknown name (listing the known ones), bad parameters, or
        parameters given together with an instance.
    """
    if isinstance(strategy, StrategyConfig):
        if params:
            raise ConfigError("pass parameters with a strategy name, not with a configuration")
        return strategy
    if not isinstance(strategy, str) or strategy not in _REGISTRY:
        raise ConfigError(f"unknown strategy {strategy!r}; choose one of {strategy_names()}")
    return _REGISTRY[strategy].from_dict(params)


def strategy_to_dict(strategy: StrategyConfig) -> dict:
    """``{"name": ..., "params": {...}}``, the stored form of a strategy."""
    return {"name": strategy.name, "params": strategy.to_dict()}


def strategy_from_dict(d: Mapping) -> StrategyConfig:
    """Inverse of :func:`strategy_to_dict`."""
    if not isinstance(d, Mapping) or set(d) != {"name", "params"}:
        raise ConfigError(f"a stored strategy is {{'name': ..., 'params': {{...}}}}, got {d!r}")
    return get_strategy(d["name"], **d["params"])


def _check_speeds(cfg: StrategyConfig, name: str) -> None:
    cfg._set(name, check_vector(getattr(cfg, name), name, 4, 0, 100))


@register_strategy
@dataclass(frozen=True)
class RandomTargets(StrategyConfig):
    """The paper's babbling: random joint targets reached under speed/acceleration limits.

    Attributes
    ----------
    ranges_rad : 4 (low, high) pairs, rad
        Targets are uniform in these sub-ranges of the joint limits.
    max_speed_rad_s : float or 4 floats
        Per-joint speed limits (the motors allow about 7-8 rad/s).
    max_accel_rad_s2 : float, 4 floats, or None
        Per-joint acceleration limits; None moves at full speed at once.
    synchronized : bool
        True: one posture target for all four joints, which start and arrive
        together (the slowest joint sets the pace). False: each joint has its
        own target and draws a new one when it arrives.
    dwell_s : float
        Rest at each reached target before the next one (>= 0).
    start_rad : 4 floats or None
        Initial posture; None starts in the middle of the ranges.
    """

    name: ClassVar[str] = "random_targets"

    ranges_rad: tuple[tuple[float, float], ...] = DEFAULT_RANGES_RAD
    max_speed_rad_s: tuple[float, ...] = (0.5, 0.5, 0.5, 0.5)
    max_accel_rad_s2: tuple[float, ...] | None = (2.0, 2.0, 2.0, 2.0)
    synchronized: bool = True
    dwell_s: float = 0.0
    start_rad: tuple[float, ...] | None = None

    #: Targets are drawn in blocks of this many (fixed, so draws do not depend on n_frames).
    _BLOCK: ClassVar[int] = 256

    def __post_init__(self) -> None:
        self._check_common()
        _check_speeds(self, "max_speed_rad_s")
        if self.max_accel_rad_s2 is not None:
            self._set("max_accel_rad_s2",
                      check_vector(self.max_accel_rad_s2, "max_accel_rad_s2", 4, 0, 1e4))
        self._set("synchronized", check_bool(self.synchronized, "synchronized"))
        self._set("dwell_s", check_float(self.dwell_s, "dwell_s", 0, 3600, low_open=False))
        _check_start(self)

    def trajectory(self, n_frames, frame_rate_hz, rng):
        t_s = np.arange(n_frames) / frame_rate_hz
        v = np.array(self.max_speed_rad_s)
        a = None if self.max_accel_rad_s2 is None else np.array(self.max_accel_rad_s2)
        waypoints = self._start(self.start_rad)[None, :]
        tracks = [slice(None)] if self.synchronized else [slice(k, k + 1) for k in range(4)]
        need = t_s[-1]
        out = np.empty((n_frames, 4))
        while True:
            block = rng.uniform(self.low, self.high, (self._BLOCK, 4))
            waypoints = np.concatenate([waypoints, block])
            profiles = [_motion.segment_profiles(waypoints[:, k], v[k], a if a is None else a[k])
                        for k in tracks]
            if all(np.sum(T + self.dwell_s) > need for _, _, T in profiles):
                break
        for k, (V, A, T) in zip(tracks, profiles, strict=True):
            out[:, k] = _motion.sample_segments(waypoints[:, k], V, A, T, self.dwell_s, t_s)
        return out


@register_strategy
@dataclass(frozen=True)
class Uniform(StrategyConfig):
    """Independent postures uniform in the ranges: no time correlation.

    Frames are treated as taken at rest (no motion blur); the head still
    tracks with its speed limit, so it lags more than with the smooth
    strategies and the detection rate is lower.

    Attributes
    ----------
    ranges_rad : 4 (low, high) pairs, rad
    """

    name: ClassVar[str] = "uniform"
    continuous: ClassVar[bool] = False

    ranges_rad: tuple[tuple[float, float], ...] = DEFAULT_RANGES_RAD

    def __post_init__(self) -> None:
        self._check_common()

    def trajectory(self, n_frames, frame_rate_hz, rng):
        return rng.uniform(self.low, self.high, (n_frames, 4))


@register_strategy
@dataclass(frozen=True)
class RandomWalk(StrategyConfig):
    """A smooth random walk in joint space, reflected at the range bounds.

    Attributes
    ----------
    ranges_rad : 4 (low, high) pairs, rad
    speed_sd_rad_s : float or 4 floats
        Stationary standard deviation of each joint's velocity.
    correlation_time_s : float
        Time constant of the velocities (how long a direction persists).
    max_speed_rad_s : float or 4 floats
        Velocities are clipped to this.
    start_rad : 4 floats or None
        Initial posture; None starts in the middle of the ranges.
    """

    name: ClassVar[str] = "random_walk"

    ranges_rad: tuple[tuple[float, float], ...] = DEFAULT_RANGES_RAD
    speed_sd_rad_s: tuple[float, ...] = (0.3, 0.3, 0.3, 0.3)
    correlation_time_s: float = 1.0
    max_speed_rad_s: tuple[float, ...] = (0.5, 0.5, 0.5, 0.5)
    start_rad: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        self._check_common()
        _check_speeds(self, "speed_sd_rad_s")
        _check_speeds(self, "max_speed_rad_s")
        self._set("correlation_time_s",
                  check_float(self.correlation_time_s, "correlation_time_s", 0, 3600))
        _check_start(self)

    def trajectory(self, n_frames, frame_rate_hz, rng):
        noise = rng.standard_normal((n_frames, 4))
        q = _motion.smooth_walk(
            self._start(self.start_rad), n_frames, 1.0 / frame_rate_hz,
            np.array(self.speed_sd_rad_s), self.correlation_time_s,
            np.array(self.max_speed_rad_s), noise,
        )
        return _motion.fold(q, self.low, self.high)


def _check_start(cfg: StrategyConfig) -> None:
    if cfg.start_rad is None:
        return
    start = check_posture(cfg.start_rad, "start_rad", default_model().arm_joints,
                          cfg.low, cfg.high, bounds="ranges_rad")
    cfg._set("start_rad", start)


__all__ = [
    "DEFAULT_RANGES_RAD",
    "RandomTargets",
    "RandomWalk",
    "StrategyConfig",
    "Uniform",
    "get_strategy",
    "register_strategy",
    "strategy_from_dict",
    "strategy_names",
    "strategy_to_dict",
]
