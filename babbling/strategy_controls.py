"""The two babbling controls without targets: uniform postures and a smooth random walk.

Registered under ``uniform`` and ``random_walk`` (see :mod:`babbling.strategies`);
importable from there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from babbling import _motion
from babbling._validate import check_float
from babbling.errors import ConfigError
from babbling.strategies import StrategyConfig, register_strategy


@register_strategy
@dataclass(frozen=True)
class Uniform(StrategyConfig):
    """Independent postures uniform in the ranges: no time correlation.

    Frames are treated as taken at rest (no motion blur); the head still
    tracks with its speed limit, so it lags more than with the smooth
    strategies and the detection rate is lower.

    Attributes
    ----------
    ranges_rad : n_arm (low, high) pairs, rad, or None (the body's)
    """

    name: ClassVar[str] = "uniform"
    continuous: ClassVar[bool] = False

    ranges_rad: tuple[tuple[float, float], ...] | None = None

    def __post_init__(self) -> None:
        self.check_common()

    def trajectory(self, n_frames, frame_rate_hz, rng, body):
        s = self.bind(body)
        return rng.uniform(s.low, s.high, (n_frames, body.n_arm))

    def trajectory_free(self, n_frames, frame_rate_hz, rng, body, guard):
        """Postures within the margin are drawn again; the count is of the frames redrawn."""
        q = self.trajectory(n_frames, frame_rate_hz, rng, body)
        s = self.bind(body)
        bad = np.flatnonzero(~guard.postures_free(q))
        n_redrawn = bad.size
        for _ in range(1000):
            if not bad.size:
                return q, int(n_redrawn)
            q[bad] = rng.uniform(s.low, s.high, (bad.size, body.n_arm))
            bad = bad[~guard.postures_free(q[bad])]
        raise ConfigError("uniform: postures kept colliding after 1000 redraws; the ranges "
                          "lie within the self-collision margin")


@register_strategy
@dataclass(frozen=True)
class RandomWalk(StrategyConfig):
    """A smooth random walk in joint space, reflected at the range bounds.

    Attributes
    ----------
    ranges_rad : n_arm (low, high) pairs, rad, or None (the body's)
    speed_sd_rad_s : float or n_arm floats
        Stationary standard deviation of each joint's velocity.
    correlation_time_s : float
        Time constant of the velocities (how long a direction persists).
    max_speed_rad_s : float or n_arm floats
        Velocities are clipped to this.
    start_rad : n_arm floats or None
        Initial posture; None starts in the middle of the ranges.
    """

    name: ClassVar[str] = "random_walk"
    per_joint: ClassVar[dict[str, float]] = {"speed_sd_rad_s": 100.0, "max_speed_rad_s": 100.0}

    ranges_rad: tuple[tuple[float, float], ...] | None = None
    speed_sd_rad_s: float | tuple[float, ...] = 0.3
    correlation_time_s: float = 1.0
    max_speed_rad_s: float | tuple[float, ...] = 0.5
    start_rad: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        self.check_common()
        self._set("correlation_time_s",
                  check_float(self.correlation_time_s, "correlation_time_s", 0, 3600))

    def trajectory(self, n_frames, frame_rate_hz, rng, body):
        s = self.bind(body)
        noise = rng.standard_normal((n_frames, body.n_arm))
        q = _motion.smooth_walk(
            s._start(s.start_rad), n_frames, 1.0 / frame_rate_hz,
            np.array(s.speed_sd_rad_s), s.correlation_time_s,
            np.array(s.max_speed_rad_s), noise,
        )
        return _motion.fold(q, s.low, s.high)

    def trajectory_free(self, n_frames, frame_rate_hz, rng, body, guard):
        """Refused: a walk has no target to skip, and stopping it would bias its statistics."""
        raise ConfigError("random_walk does not support self_collision: it has no targets "
                          "to skip, and holding or reflecting the walk at the body would "
                          "change its velocity statistics (speed_sd_rad_s, "
                          "correlation_time_s); use random_targets, uniform or goal, or "
                          "switch self_collision off")


__all__ = ["RandomWalk", "Uniform"]
