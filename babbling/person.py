"""A person moving an object in front of the robot (the paper's pointing experiment, Sec. 4).

The object travels through random waypoints around the left shoulder, some
within the arm's reach and some beyond it, along minimum-jerk segments of
random duration, so that its speed varies from still to fast, as a person
moving it by hand for about 2.5 minutes. Waypoints are drawn in spherical
coordinates about the shoulder: radius, azimuth (from +x towards +y, the
robot's left) and elevation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from babbling._validate import check_float, check_int
from babbling.config import Config, default_model
from babbling.errors import ConfigError


def _check_range(value: object, name: str, low: float, high: float) -> tuple[float, float]:
    try:
        a, b = value  # type: ignore[misc]
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a pair (low, high), got {value!r}") from None
    a = check_float(a, f"{name}[0]", low, high, low_open=False)
    b = check_float(b, f"{name}[1]", low, high, low_open=False)
    if not a < b:
        raise ConfigError(f"{name} must have low < high, got ({a}, {b})")
    return (a, b)


@dataclass(frozen=True)
class PersonConfig(Config):
    """How the simulated person moves the object.

    Attributes
    ----------
    duration_s : float
        Length of the experiment (the paper: about 2.5 minutes).
    n_frames : int
        Frames sampled over ``duration_s`` (the paper's t(1400) implies about
        1,400 paired frames), i.e. ``n_frames / duration_s`` Hz.
    radius_m : (float, float)
        Distance of the waypoints from the shoulder. The arm reaches 147 mm to
        220 mm, so the default (0.14, 0.40) puts about 30% of the waypoints
        within reach.
    azimuth_deg, elevation_deg : (float, float)
        Directions of the waypoints seen from the shoulder (in front, leaning
        to the robot's left where its left arm works).
    segment_s : (float, float)
        Duration of one waypoint-to-waypoint movement: short segments are fast
        movements, long ones slow.
    """

    duration_s: float = 150.0
    n_frames: int = 1400
    radius_m: tuple[float, float] = (0.14, 0.40)
    azimuth_deg: tuple[float, float] = (-35.0, 60.0)
    elevation_deg: tuple[float, float] = (-35.0, 35.0)
    segment_s: tuple[float, float] = (0.6, 3.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "duration_s", check_float(self.duration_s, "duration_s"))
        object.__setattr__(self, "n_frames", check_int(self.n_frames, "n_frames", 2))
        object.__setattr__(self, "radius_m", _check_range(self.radius_m, "radius_m", 0.0, 5.0))
        object.__setattr__(
            self, "azimuth_deg", _check_range(self.azimuth_deg, "azimuth_deg", -180, 180)
        )
        object.__setattr__(
            self, "elevation_deg", _check_range(self.elevation_deg, "elevation_deg", -90, 90)
        )
        object.__setattr__(
            self, "segment_s", _check_range(self.segment_s, "segment_s", 1e-3, 1e4)
        )

    @property
    def rate_hz(self) -> float:
        """Sampling rate of the frames."""
        return self.n_frames / self.duration_s


@dataclass(frozen=True)
class PersonTrajectory:
    """The object's path, frame by frame.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
    p_torso_m : ndarray, shape (n, 3)
        Object centre in the torso frame.
    speed_m_s : ndarray, shape (n,)
    """

    t_s: np.ndarray
    p_torso_m: np.ndarray
    speed_m_s: np.ndarray


def _waypoints(cfg: PersonConfig, n: int, rng: np.random.Generator) -> np.ndarray:
    r = rng.uniform(*cfg.radius_m, n)
    az = np.radians(rng.uniform(*cfg.azimuth_deg, n))
    el = np.radians(rng.uniform(*cfg.elevation_deg, n))
    direction = np.stack(
        [np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1
    )
    return default_model().shoulder_position + r[:, None] * direction


def person_trajectory(
    config: PersonConfig | None = None, seed: int | np.random.Generator = 0
) -> PersonTrajectory:
    """Draw the object's trajectory.

    Parameters
    ----------
    config : PersonConfig, optional
    seed : int or numpy.random.Generator
        Same seed and config: the same trajectory.

    Returns
    -------
    PersonTrajectory
    """
    cfg = PersonConfig() if config is None else config
    if not isinstance(cfg, PersonConfig):
        raise ConfigError(f"config must be a PersonConfig, got {type(cfg).__name__}")
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    # enough segments to cover the duration even if every one is the shortest
    n_seg = int(math.ceil(cfg.duration_s / cfg.segment_s[0])) + 1
    durations = rng.uniform(*cfg.segment_s, n_seg)
    points = _waypoints(cfg, n_seg + 1, rng)
    starts = np.concatenate([[0.0], np.cumsum(durations)])
    t = np.arange(cfg.n_frames) / cfg.rate_hz
    k = np.searchsorted(starts, t, side="right") - 1
    tau = (t - starts[k]) / durations[k]
    # minimum-jerk profile between consecutive waypoints (zero speed at both ends)
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2 / durations[k]
    delta = points[k + 1] - points[k]
    p = points[k] + s[:, None] * delta
    speed = ds * np.linalg.norm(delta, axis=-1)
    return PersonTrajectory(t_s=t, p_torso_m=p, speed_m_s=speed)
