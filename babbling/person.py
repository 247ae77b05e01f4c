"""A person moving an object in front of the robot (the paper's pointing experiment, Sec. 4).

The object travels through random waypoints around the body's shoulder (the
root of its babbling arm), some within the arm's reach and some beyond it,
along minimum-jerk segments of random duration, so that its speed varies from
still to fast, as a person moving it by hand ("movements at varying speed were
random and covered the space within and beyond the reach of the robot's hand").
Waypoints are drawn in spherical coordinates about the shoulder: radius,
azimuth (from +x towards +y, the robot's left) and elevation, each uniform in
its range. The default distances are the Nao's scale (its marker gets 147 mm
to 220 mm from the shoulder); scale ``radius_m`` to another body's reach.

How many frames the experiment logs is part of the configuration too:
by default frames are logged at ``log_rate_hz`` until ``n_detected`` of them
are detected (the paper's t(1400) has 1,401 pairs), at most ``max_frames``.
The paper states only the duration (about 2.5 minutes) and the t-test's
degrees of freedom; everything else here is our guess, and each default says
where it comes from (docs/pointing.md).

Draws are prefix-stable: each segment takes one row of four uniform draws
(duration, radius, azimuth, elevation), so a longer trajectory of the same
seed begins with the shorter one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from babbling import _body
from babbling._validate import check_float, check_instance, check_int, check_range
from babbling.config import BabblingConfig, Config
from babbling.defaults import PERSON_DURATION_S, PERSON_FRAMES
from babbling.errors import ConfigError
from nao_kin.body import Body

#: The paper's t(1400): the paired t-test had 1,401 pairs of detected frames.
PAPER_DETECTED = 1401
#: The paper's "approximately 2.5 minutes", s.
PAPER_DURATION_S = PERSON_DURATION_S
#: The fastest frames can be logged: the camera's frame rate (babbling's), Hz.
MAX_LOG_RATE_HZ = BabblingConfig().frame_rate_hz


@dataclass(frozen=True)
class PersonConfig(Config):
    """How the simulated person moves the object, and how many frames are logged.

    Attributes
    ----------
    duration_s : float
        The paper's "approximately 2.5 minutes". Used only with ``n_frames``
        (a run of fixed length): its frames are spread over ``duration_s``.
        A default run lasts until ``n_detected`` frames are detected.
    n_frames : int or None
        None (default): log until ``n_detected`` frames are detected. An
        integer: log exactly that many frames over ``duration_s``, detected or
        not (the design before issue 13; its t-test's df is whatever the
        detections give).
    n_detected : int
        Detected frames to log (default 1,401: the paper's t(1400), df + 1).
    max_frames : int
        Cap on the frames logged while waiting for ``n_detected`` detections
        (our choice: five times the default ``n_detected``; a run that hits it
        lost four frames in five, and the experiment raises).
    log_rate_hz : float
        Frames logged per second (our guess: 1,400 frames in the paper's 150 s,
        9.33 Hz); at most the camera's frame rate.
    radius_m : (float, float)
        Distance of the waypoints from the shoulder, m. Our guess: from just
        inside the Nao's shortest reach (0.147 m) to about twice its longest
        (0.220 m), "within and beyond the reach" as the paper says; the paper
        gives no distances.
    azimuth_deg, elevation_deg : (float, float)
        Directions of the waypoints seen from the shoulder, deg. Our guess: in
        front, leaning to the robot's left, where its left arm works, and
        within the head's view.
    segment_s : (float, float)
        Duration of one waypoint-to-waypoint movement, s (our guess): short
        segments are fast movements, long ones slow; the peak speed of a
        segment is 1.875 times its length over its duration.
    """

    duration_s: float = PAPER_DURATION_S
    n_frames: int | None = None
    n_detected: int = PAPER_DETECTED
    max_frames: int = 5 * PAPER_DETECTED
    log_rate_hz: float = PERSON_FRAMES / PAPER_DURATION_S
    radius_m: tuple[float, float] = (0.14, 0.40)
    azimuth_deg: tuple[float, float] = (-35.0, 60.0)
    elevation_deg: tuple[float, float] = (-35.0, 35.0)
    segment_s: tuple[float, float] = (0.6, 3.0)

    def __post_init__(self) -> None:
        self._set("duration_s", check_float(self.duration_s, "duration_s"))
        if self.n_frames is not None:
            self._set("n_frames", check_int(self.n_frames, "n_frames", 2))
        self._set("n_detected", check_int(self.n_detected, "n_detected", 2))
        self._set("max_frames", check_int(self.max_frames, "max_frames", 2))
        if self.max_frames < self.n_detected:
            raise ConfigError(f"max_frames ({self.max_frames}) must be at least n_detected "
                              f"({self.n_detected}): raise max_frames or lower n_detected")
        self._set("log_rate_hz", check_float(self.log_rate_hz, "log_rate_hz", 0.0,
                                             MAX_LOG_RATE_HZ))
        if self.rate_hz > MAX_LOG_RATE_HZ:
            raise ConfigError(f"n_frames / duration_s is {self.rate_hz:g} Hz, faster than the "
                              f"camera's {MAX_LOG_RATE_HZ:g} Hz: lower n_frames or lengthen "
                              "duration_s")
        self._set("radius_m", check_range(self.radius_m, "radius_m", 0.0, 5.0))
        self._set("azimuth_deg", check_range(self.azimuth_deg, "azimuth_deg", -180, 180))
        self._set("elevation_deg", check_range(self.elevation_deg, "elevation_deg", -90, 90))
        self._set("segment_s", check_range(self.segment_s, "segment_s", 1e-3, 1e4))

    @property
    def fixed_length(self) -> bool:
        """Whether the run logs exactly ``n_frames`` frames (else: until ``n_detected``)."""
        return self.n_frames is not None

    @property
    def rate_hz(self) -> float:
        """Rate at which frames are logged, Hz."""
        return self.n_frames / self.duration_s if self.fixed_length else self.log_rate_hz

    @property
    def frame_budget(self) -> int:
        """The most frames a run logs: ``n_frames``, or ``max_frames``."""
        return self.n_frames if self.fixed_length else self.max_frames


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


def _segments(cfg: PersonConfig, n: int, rng: np.random.Generator, shoulder: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
    """``n`` segment durations (s) and ``n + 1`` waypoints (m), one row of draws each."""
    u = rng.random((n + 1, 4))

    def scale(col: int, bounds: tuple[float, float]) -> np.ndarray:
        return bounds[0] + (bounds[1] - bounds[0]) * u[:, col]

    durations = scale(0, cfg.segment_s)[:n]
    r = scale(1, cfg.radius_m)
    az = np.radians(scale(2, cfg.azimuth_deg))
    el = np.radians(scale(3, cfg.elevation_deg))
    direction = np.stack(
        [np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=-1
    )
    return durations, shoulder + r[:, None] * direction


def person_trajectory(
    config: PersonConfig | None = None, seed: int | np.random.Generator = 0,
    body: Body | None = None, *, t_s: np.ndarray | None = None,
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
    t_s : ndarray, shape (n,), optional
        Times to sample (s, non-decreasing, from 0); by default the config's
        :attr:`~PersonConfig.frame_budget` frames at its
        :attr:`~PersonConfig.rate_hz`. The path does not depend on them: the
        same seed samples the same path at any times.

    Returns
    -------
    PersonTrajectory
    """
    cfg = PersonConfig() if config is None else config
    check_instance(cfg, "config", PersonConfig)
    t = (np.arange(cfg.frame_budget) / cfg.rate_hz if t_s is None
         else np.asarray(t_s, dtype=np.float64))
    if t.ndim != 1 or not np.isfinite(t).all() or (t < 0).any() or (np.diff(t) < 0).any():
        raise ConfigError("t_s must be a 1-D array of finite, non-decreasing times >= 0 s")
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    span = float(t[-1]) if t.size else 0.0
    # enough segments to cover the span even if every one is the shortest
    n_seg = int(math.ceil(span / cfg.segment_s[0])) + 1
    durations, points = _segments(cfg, n_seg, rng, _body.resolve(body).shoulder_position)
    starts = np.concatenate([[0.0], np.cumsum(durations)])
    k = np.searchsorted(starts, t, side="right") - 1
    tau = (t - starts[k]) / durations[k]
    # minimum-jerk profile between consecutive waypoints (zero speed at both ends)
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = 30 * tau**2 * (1 - tau) ** 2 / durations[k]
    delta = points[k + 1] - points[k]
    p = points[k] + s[:, None] * delta
    speed = ds * np.linalg.norm(delta, axis=-1)
    return PersonTrajectory(t_s=t, p_torso_m=p, speed_m_s=speed)
