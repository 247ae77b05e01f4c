"""Goal babbling: reaching for goals in task space with the inverse model learned so far.

In the spirit of Rolf, Steil & Gienger (2010), "Goal babbling permits direct
learning of inverse kinematics": instead of random joint commands, the robot
tries to reach goals drawn in task space (a box in front of it, in view),
using its current inverse estimate, with exploratory noise in joint space,
and learns from what it actually reached.

Each frame ``t``:

1. the goal ``x*_t`` moves along a straight path towards a random goal point
   in the box at ``goal_speed_m_s``; a new point is drawn when it arrives;
2. the inverse estimate ``g`` is a nearest-neighbour model of the outcomes so
   far: the posture that reached the stored outcome nearest ``x*_t`` (one
   stored sample per ``memory_voxel_m`` voxel, the latest; rebuilt every
   ``update_s``);
3. the command is ``g(x*_t)`` plus Ornstein-Uhlenbeck noise in joint space
   (``noise_rad``, ``noise_time_s``), clipped to the ranges, moved towards
   under the speed limits;
4. the outcome ``x_t`` (the marker's position at the command, from forward
   kinematics) joins the memory.

The strategy interface is open-loop (``trajectory(n, rate, rng)``), so the
closed loop runs inside the strategy on the *kinematic* outcome: the learner
sees where the marker went without the camera's noise, gating or head lag
(as if every frame were observed). The dataset itself then goes through the
same observation pipeline as every other strategy (:func:`babbling.babble`,
``strategy="goal"``): the camera, its noise and dropout decide the samples.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from scipy.signal import lfilter
from scipy.spatial import cKDTree

from babbling._validate import check_float, check_vector
from babbling.config import default_model
from babbling.errors import ConfigError
from babbling.strategies import DEFAULT_RANGES_RAD, StrategyConfig, _check_start, register_strategy
from nao_kin.model import MARKER_FRAME

#: Default goal box in the torso frame (m): in front of the left shoulder, in view.
DEFAULT_GOAL_BOX_M = ((0.08, -0.02, -0.04), (0.24, 0.24, 0.24))


@dataclass(frozen=True)
class GoalRollout:
    """What a goal-babbling run did, frame by frame.

    Attributes
    ----------
    q_rad : ndarray, shape (n, 4)
        Commanded postures.
    goals_m : ndarray, shape (n, 3)
        The goal of each frame (torso frame).
    outcomes_m : ndarray, shape (n, 3)
        Where the marker went (forward kinematics of the command).
    """

    q_rad: np.ndarray
    goals_m: np.ndarray
    outcomes_m: np.ndarray

    @property
    def goal_error_m(self) -> np.ndarray:
        """Distance from each outcome to its goal, shape (n,), m."""
        return np.linalg.norm(self.outcomes_m - self.goals_m, axis=1)


@register_strategy
@dataclass(frozen=True)
class GoalBabbling(StrategyConfig):
    """Goal babbling with a nearest-neighbour inverse model (Rolf et al. 2010, in spirit).

    Attributes
    ----------
    ranges_rad : 4 (low, high) pairs, rad
        Commands stay inside these sub-ranges of the joint limits.
    goal_low_m, goal_high_m : 3 floats, m
        The goal box (torso frame).
    goal_speed_m_s : float
        Speed of the goal along its path.
    noise_rad : float or 4 floats
        Stationary standard deviation of the exploratory joint noise.
    noise_time_s : float
        Correlation time of the exploratory noise.
    max_speed_rad_s : float or 4 floats
        Per-joint speed limits of the arm.
    update_s : float
        How often the inverse estimate is rebuilt from the outcomes.
    memory_voxel_m : float
        The memory keeps the latest outcome per voxel of this side.
    start_rad : 4 floats or None
        Initial posture; None starts in the middle of the ranges.
    """

    name: ClassVar[str] = "goal"

    ranges_rad: tuple[tuple[float, float], ...] = DEFAULT_RANGES_RAD
    goal_low_m: tuple[float, ...] = DEFAULT_GOAL_BOX_M[0]
    goal_high_m: tuple[float, ...] = DEFAULT_GOAL_BOX_M[1]
    goal_speed_m_s: float = 0.10
    noise_rad: tuple[float, ...] = (0.15, 0.15, 0.15, 0.15)
    noise_time_s: float = 1.0
    max_speed_rad_s: tuple[float, ...] = (0.5, 0.5, 0.5, 0.5)
    update_s: float = 0.5
    memory_voxel_m: float = 0.01
    start_rad: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        self._check_common()
        lo = check_vector(self.goal_low_m, "goal_low_m", 3, -2.0, 2.0)
        hi = check_vector(self.goal_high_m, "goal_high_m", 3, -2.0, 2.0)
        if not all(a < b for a, b in zip(lo, hi, strict=True)):
            raise ConfigError(f"goal box {lo} .. {hi} is empty; give goal_low_m < goal_high_m")
        self._set("goal_low_m", lo)
        self._set("goal_high_m", hi)
        self._set("goal_speed_m_s", check_float(self.goal_speed_m_s, "goal_speed_m_s", 0, 10))
        self._set("noise_rad", check_vector(self.noise_rad, "noise_rad", 4, 0, 10))
        self._set("noise_time_s", check_float(self.noise_time_s, "noise_time_s", 0, 3600))
        self._set("max_speed_rad_s", check_vector(self.max_speed_rad_s, "max_speed_rad_s", 4,
                                                  0, 100))
        self._set("update_s", check_float(self.update_s, "update_s", 0, 3600))
        self._set("memory_voxel_m", check_float(self.memory_voxel_m, "memory_voxel_m", 0, 1))
        _check_start(self)

    def trajectory(self, n_frames, frame_rate_hz, rng):
        return self.rollout(n_frames, frame_rate_hz, rng).q_rad

    # ------------------------------------------------------------------ pieces
    def goal_path(self, n_frames: int, frame_rate_hz: float, rng: np.random.Generator
                  ) -> np.ndarray:
        """Goals moving at constant speed between random points of the box, shape (n, 3)."""
        lo, hi = np.array(self.goal_low_m), np.array(self.goal_high_m)
        step = self.goal_speed_m_s / frame_rate_hz
        points = [0.5 * (lo + hi)]
        length = 0.0
        while length < step * n_frames:
            nxt = rng.uniform(lo, hi)
            length += float(np.linalg.norm(nxt - points[-1]))
            points.append(nxt)
        points = np.array(points)
        cum = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
        s = np.arange(n_frames) * step
        return np.column_stack([np.interp(s, cum, points[:, k]) for k in range(3)])

    def exploration_noise(self, n_frames: int, frame_rate_hz: float,
                          rng: np.random.Generator) -> np.ndarray:
        """Ornstein-Uhlenbeck joint noise with the configured SD, shape (n, 4), rad."""
        a = np.exp(-1.0 / (frame_rate_hz * self.noise_time_s))
        white = rng.standard_normal((n_frames, 4)) * np.sqrt(1.0 - a * a)
        white[0] /= np.sqrt(1.0 - a * a)  # start in the stationary distribution
        return lfilter([1.0], [1.0, -a], white, axis=0) * np.array(self.noise_rad)

    def rollout(self, n_frames: int, frame_rate_hz: float, rng: np.random.Generator
                ) -> GoalRollout:
        """Run the closed loop: goals, inverse estimate, noisy commands, outcomes.

        Takes the arguments of :meth:`trajectory` and returns a :class:`GoalRollout`.
        """
        chain = default_model().chain(MARKER_FRAME)
        low, high = self.low, self.high
        goals = self.goal_path(n_frames, frame_rate_hz, rng)
        noise = self.exploration_noise(n_frames, frame_rate_hz, rng)
        max_step = np.array(self.max_speed_rad_s) / frame_rate_hz
        block = max(1, int(round(self.update_s * frame_rate_hz)))
        # Row 0 is the start; row t + 1 is frame t.
        q = np.empty((n_frames + 1, 4))
        outcomes = np.empty((n_frames + 1, 3))
        q[0] = self._start(self.start_rad)
        outcomes[0] = chain.positions(q[:1])[0]
        memory = dict(zip(_voxel_keys(outcomes[:1], self.memory_voxel_m).tolist(), [0],
                          strict=True))
        for lo in range(1, n_frames + 1, block):
            hi = min(lo + block, n_frames + 1)
            rows = np.fromiter(memory.values(), dtype=np.int64, count=len(memory))
            _, nearest = cKDTree(outcomes[rows]).query(goals[lo - 1:hi - 1])
            wanted = np.clip(q[rows[nearest]] + noise[lo - 1:hi - 1], low, high)
            current = q[lo - 1]
            for t in range(lo, hi):
                step = np.minimum(np.maximum(wanted[t - lo] - current, -max_step), max_step)
                current = current + step
                q[t] = current
            outcomes[lo:hi] = chain.positions(q[lo:hi])
            memory.update(zip(_voxel_keys(outcomes[lo:hi], self.memory_voxel_m).tolist(),
                              range(lo, hi), strict=True))
        q, outcomes = q[1:], outcomes[1:]
        return GoalRollout(q_rad=q, goals_m=goals, outcomes_m=outcomes)


def _voxel_keys(p: np.ndarray, side_m: float) -> np.ndarray:
    """One int64 key per point's voxel, shape (n,)."""
    k = np.floor(p / side_m).astype(np.int64) + (1 << 20)
    return (k[:, 0] << 42) | (k[:, 1] << 21) | k[:, 2]


__all__ = ["DEFAULT_GOAL_BOX_M", "GoalBabbling", "GoalRollout"]
