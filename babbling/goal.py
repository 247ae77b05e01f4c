"""Goal babbling: reaching for goals in task space with the inverse model learned so far.

In the spirit of Rolf, Steil & Gienger (2010), "Goal babbling permits direct
learning of inverse kinematics": instead of random joint commands, the robot
tries to reach goals drawn in task space (a box in front of it, in view),
using its current inverse estimate, with exploratory noise in joint space,
and learns from what it actually reached.

Each frame ``t``:

1. the goal ``x*_t`` moves along a straight path towards a random goal point
   in the box at ``goal_speed_m_s``; a new point is drawn when it arrives
   (the box: the body's tuned one, :data:`TUNED_GOAL_BOXES_M`, or else the
   box the marker spans over the body's babbling ranges, :func:`goal_box`);
2. the inverse estimate ``g`` is a nearest-neighbour model of the outcomes so
   far: the posture that reached the stored outcome nearest ``x*_t`` (one
   stored sample per ``memory_voxel_m`` voxel, the latest; rebuilt every
   ``update_s``);
3. the command is ``g(x*_t)`` plus Ornstein-Uhlenbeck noise in joint space
   (``noise_rad``, ``noise_time_s``), clipped to the ranges, moved towards
   under the speed limits;
4. the outcome ``x_t`` (the marker's position at the command, from forward
   kinematics) joins the memory.

The strategy interface is open-loop (``trajectory(n, rate, rng, body)``), so the
closed loop runs inside the strategy on the *kinematic* outcome: the learner
sees where the marker went without the camera's noise, gating or head lag
(as if every frame were observed). The dataset itself then goes through the
same observation pipeline as every other strategy (:func:`babbling.babble`,
``strategy="goal"``): the camera, its noise and dropout decide the samples.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from babbling._motion import ar1_filter
from babbling._validate import check_float, check_vector
from babbling.errors import ConfigError
from babbling.strategies import StrategyConfig, check_start_free, register_strategy
from nao_kin.body import Body

#: Goal boxes chosen by hand for a body, ``(low, high)`` in its base frame (m), used
#: in place of the derived :func:`goal_box`. The Nao's lies in front of its left
#: shoulder, in view (the figures of docs/beyond.md were measured with it).
TUNED_GOAL_BOXES_M = {"nao": ((0.08, -0.02, -0.04), (0.24, 0.24, 0.24))}
#: Postures per joint of the grid :func:`goal_box` spans the workspace with (at most).
_GRID_MAX_POINTS = 20_000


@dataclass(frozen=True)
class GoalRollout:
    """What a goal-babbling run did, frame by frame.

    Attributes
    ----------
    q_rad : ndarray, shape (n, n_arm)
        Commanded postures.
    goals_m : ndarray, shape (n, 3)
        The goal of each frame (base frame).
    outcomes_m : ndarray, shape (n, 3)
        Where the marker went (forward kinematics of the command).
    n_held : int or None
        Frames the arm-collision protection held the arm (None: it was off).
    """

    q_rad: np.ndarray
    goals_m: np.ndarray
    outcomes_m: np.ndarray
    n_held: int | None = None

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
    ranges_rad : n_arm (low, high) pairs, rad, or None
        Commands stay inside these sub-ranges of the joint limits (None: the body's).
    goal_low_m, goal_high_m : 3 floats, m, or None
        The goal box (base frame); None (both): the body's (:func:`goal_box`).
    goal_speed_m_s : float
        Speed of the goal along its path.
    noise_rad : float or n_arm floats
        Stationary standard deviation of the exploratory joint noise.
    noise_time_s : float
        Correlation time of the exploratory noise.
    max_speed_rad_s : float or n_arm floats
        Per-joint speed limits of the arm.
    update_s : float
        How often the inverse estimate is rebuilt from the outcomes.
    memory_voxel_m : float
        The memory keeps the latest outcome per voxel of this side.
    start_rad : n_arm floats or None
        Initial posture; None starts in the middle of the ranges.
    """

    name: ClassVar[str] = "goal"
    per_joint: ClassVar[dict[str, float]] = {"noise_rad": 10.0, "max_speed_rad_s": 100.0}

    ranges_rad: tuple[tuple[float, float], ...] | None = None
    goal_low_m: tuple[float, ...] | None = None
    goal_high_m: tuple[float, ...] | None = None
    goal_speed_m_s: float = 0.10
    noise_rad: float | tuple[float, ...] = 0.15
    noise_time_s: float = 1.0
    max_speed_rad_s: float | tuple[float, ...] = 0.5
    update_s: float = 0.5
    memory_voxel_m: float = 0.01
    start_rad: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        self.check_common()
        if (self.goal_low_m is None) != (self.goal_high_m is None):
            raise ConfigError("give both goal_low_m and goal_high_m (the goal box), or neither "
                              "(the body's box)")
        if self.goal_low_m is not None:
            lo = check_vector(self.goal_low_m, "goal_low_m", 3, -10.0, 10.0)
            hi = check_vector(self.goal_high_m, "goal_high_m", 3, -10.0, 10.0)
            if not all(a < b for a, b in zip(lo, hi, strict=True)):
                raise ConfigError(f"goal box {lo} .. {hi} is empty; give goal_low_m < goal_high_m")
            self._set("goal_low_m", lo)
            self._set("goal_high_m", hi)
        self._set("goal_speed_m_s", check_float(self.goal_speed_m_s, "goal_speed_m_s", 0, 10))
        self._set("noise_time_s", check_float(self.noise_time_s, "noise_time_s", 0, 3600))
        self._set("update_s", check_float(self.update_s, "update_s", 0, 3600))
        self._set("memory_voxel_m", check_float(self.memory_voxel_m, "memory_voxel_m", 0, 1))

    def bind(self, body: Body) -> GoalBabbling:
        """:meth:`StrategyConfig.bind`, and the goal box of the body when it is None."""
        bound = super().bind(body)
        if bound.goal_low_m is not None:
            return bound
        low, high = goal_box(body)
        return bound.replace(goal_low_m=low, goal_high_m=high)

    def trajectory(self, n_frames, frame_rate_hz, rng, body):
        return self.rollout(n_frames, frame_rate_hz, rng, body).q_rad

    def trajectory_free(self, n_frames, frame_rate_hz, rng, body, guard):
        """The closed loop with the arm-collision protection: the arm stops short.

        Each frame's step (a straight joint-space segment, at most the speed
        limit over one frame) is checked with ``guard``; a blocked step is not
        taken, the arm holds its posture that frame (as the real robot's
        protection stops the motion), and the goals move on. No draw changes,
        so the session stays deterministic by ``rng``. The count returned is
        of the frames held.
        """
        rollout = self.rollout(n_frames, frame_rate_hz, rng, body, guard)
        return rollout.q_rad, rollout.n_held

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
        """Ornstein-Uhlenbeck joint noise with the configured SD, shape (n, n_arm), rad.

        Of a bound strategy (``noise_rad`` one value per joint).
        """
        sd = np.atleast_1d(np.array(self.noise_rad))
        a = np.exp(-1.0 / (frame_rate_hz * self.noise_time_s))
        white = rng.standard_normal((n_frames, sd.shape[0])) * np.sqrt(1.0 - a * a)
        white[0] /= np.sqrt(1.0 - a * a)  # start in the stationary distribution
        return ar1_filter(white, a) * sd

    def rollout(self, n_frames: int, frame_rate_hz: float, rng: np.random.Generator,
                body: Body, guard: object | None = None) -> GoalRollout:
        """Run the closed loop on ``body``: goals, inverse estimate, noisy commands, outcomes.

        Takes the arguments of :meth:`trajectory` and returns a :class:`GoalRollout`;
        the outcomes are the positions of ``body.marker_frame``. With a
        :class:`~babbling._selfcollision.PathGuard`, a step whose segment is
        blocked is not taken (:meth:`trajectory_free`).

        Raises
        ------
        ConfigError
            With ``guard``, if the start posture is within its margin.
        """
        s = self.bind(body)
        chain = body.chain(body.marker_frame)
        low, high = s.low, s.high
        goals = s.goal_path(n_frames, frame_rate_hz, rng)
        noise = s.exploration_noise(n_frames, frame_rate_hz, rng)
        max_step = np.array(s.max_speed_rad_s) / frame_rate_hz
        block = max(1, int(round(s.update_s * frame_rate_hz)))
        # Row 0 is the start; row t + 1 is frame t.
        q = np.empty((n_frames + 1, body.n_arm))
        from scipy.spatial import cKDTree  # imported here: keeps ``import babbling`` light

        outcomes = np.empty((n_frames + 1, 3))
        q[0] = s._start(s.start_rad)
        if guard is not None:
            check_start_free(guard, q[0])
        n_held = 0
        outcomes[0] = chain.positions(q[:1])[0]
        memory = dict(zip(_voxel_keys(outcomes[:1], s.memory_voxel_m).tolist(), [0],
                          strict=True))
        for lo in range(1, n_frames + 1, block):
            hi = min(lo + block, n_frames + 1)
            rows = np.fromiter(memory.values(), dtype=np.int64, count=len(memory))
            _, nearest = cKDTree(outcomes[rows]).query(goals[lo - 1:hi - 1])
            wanted = np.clip(q[rows[nearest]] + noise[lo - 1:hi - 1], low, high)
            current = q[lo - 1]
            for t in range(lo, hi):
                step = np.minimum(np.maximum(wanted[t - lo] - current, -max_step), max_step)
                if guard is not None and not guard.segments_free(
                        np.vstack([current, current + step]))[0]:
                    n_held += 1
                else:
                    current = current + step
                q[t] = current
            outcomes[lo:hi] = chain.positions(q[lo:hi])
            memory.update(zip(_voxel_keys(outcomes[lo:hi], s.memory_voxel_m).tolist(),
                              range(lo, hi), strict=True))
        q, outcomes = q[1:], outcomes[1:]
        return GoalRollout(q_rad=q, goals_m=goals, outcomes_m=outcomes,
                           n_held=n_held if guard is not None else None)


def goal_box(body: Body) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The goal box of ``body``, ``(low, high)`` in its base frame (m).

    The tuned box of :data:`TUNED_GOAL_BOXES_M` when the body has one;
    otherwise the box the marker spans over a grid of postures in the body's
    babbling ranges (about 20,000 postures), widened to whole centimetres.
    """
    if body.name in TUNED_GOAL_BOXES_M:
        return TUNED_GOAL_BOXES_M[body.name]
    ranges = np.asarray(body.babbling_ranges_rad)
    per_joint = max(2, int(_GRID_MAX_POINTS ** (1.0 / body.n_arm)))
    grid = np.array(list(itertools.product(*(np.linspace(lo, hi, per_joint)
                                             for lo, hi in ranges))))
    p = body.marker_position(grid)
    low = tuple(math.floor(v * 100.0) / 100.0 for v in p.min(axis=0))
    high = tuple(math.ceil(v * 100.0) / 100.0 for v in p.max(axis=0))
    return low, high


def _voxel_keys(p: np.ndarray, side_m: float) -> np.ndarray:
    """One int64 key per point's voxel, shape (n,)."""
    k = np.floor(p / side_m).astype(np.int64) + (1 << 20)
    return (k[:, 0] << 42) | (k[:, 1] << 21) | k[:, 2]


__all__ = ["TUNED_GOAL_BOXES_M", "GoalBabbling", "GoalRollout", "goal_box"]
