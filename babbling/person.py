"""A person moving an object in front of the robot (the paper's pointing experiment, Sec. 4).

The object travels through random waypoints around the body's shoulder (the
root of its babbling arm), some within the arm's reach and some beyond it,
along minimum-jerk segments of random duration, so that its speed varies from
still to fast, as a person moving it by hand for about 2.5 minutes.
Waypoints are drawn in spherical coordinates about the shoulder: radius,
azimuth (from +x towards +y, the robot's left) and elevation. The default
distances are the Nao's scale (its arm reaches 147 mm to 220 mm); scale
``radius_m`` to another body's reach.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from babbling import _body
from babbling._validate import check_float, check_instance, check_int, check_range
from babbling.config import Config
from nao_kin.body import Body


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
        self._set("duration_s", check_float(self.duration_s, "duration_s"))
        self._set("n_frames", check_int(self.n_frames, "n_frames", 2))
        self._set("radius_m", check_range(self.radius_m, "radius_m", 0.0, 5.0))
        self._set("azimuth_deg", check_range(self.azimuth_deg, "azimuth_deg", -180, 180))
        self._set("elevation_deg", check_range(self.elevation_deg, "elevation_deg", -90, 90))
        self._set("segment_s", check_range(self.segment_s, "segment_s", 1e-3, 1e4))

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
        Object centre in the body's base frame (the Nao's torso).
    speed_m_s : ndarray, shape (n,)
    """

    t_s: np.ndarray
    p_torso_m: np.ndarray
    speed_m_s: np.ndarray


def _waypoints(cfg: PersonConfig, n: int, rng: np.random.Generator, shoulder: np.ndarray
               ) -> np.ndarray:
    r = rng.uniform(*cfg.radius_m, n)
    az = np.radians(rng.uniform(*cfg.azimuth_deg, n))
    el = np.radians(rng.uniform(*cfg.elevation_deg, n))
    direction = np.stack(
        [np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1
    )
    return shoulder + r[:, None] * direction


def person_trajectory(
    config: PersonConfig | None = None, seed: int | np.random.Generator = 0,
    body: Body | None = None,
) -> PersonTrajectory:
    """Draw the object's trajectory around ``body``'s shoulder.

    Parameters
    ----------
    config : PersonConfig, optional
    seed : int or numpy.random.Generator
        Same seed and config: the same trajectory.
    body : nao_kin.body.Body, optional
        Whose shoulder (``body.shoulder_position``) the waypoints surround;
        None is the Nao.

    Returns
    -------
    PersonTrajectory
    """
    cfg = PersonConfig() if config is None else config
    check_instance(cfg, "config", PersonConfig)
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    # enough segments to cover the duration even if every one is the shortest
    n_seg = int(math.ceil(cfg.duration_s / cfg.segment_s[0])) + 1
    durations = rng.uniform(*cfg.segment_s, n_seg)
    points = _waypoints(cfg, n_seg + 1, rng, _body.resolve(body).shoulder_position)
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
