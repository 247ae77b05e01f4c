"""The exploration loop closed on the camera: choose, execute, observe, learn, evaluate.

Per motor execution ``i`` (:func:`explore`):

1. the interest model chooses (``choose(rng)``): a posture (motor space) is
   executed as is; a goal (goal space) becomes the sensorimotor model's
   ``inverse(goal)`` (a posture uniform in the body's babbling ranges while
   the model has no sample) plus Gaussian exploration noise, clipped to the
   arm's limits;
2. the arm holds the posture and the camera takes one frame of the marker
   (:mod:`babbling.explore.attempt`: the statistical observation model, the
   head looking at the marker);
3. detected: the outcome is the camera's estimate (base frame, measured head
   angles); the sensorimotor model adds (encoder-measured posture, outcome);
   the error is ``|goal - outcome|``. Not detected: a failed attempt, error
   ``failure_error_m``, nothing added; the FK answer is never used;
4. the interest model records (choice, outcome or NaN, error or NaN for a
   motor choice).

At each checkpoint the run stores the reach error on the evaluation set
(:mod:`babbling.explore.evaluation`: FK of the model's inverse, for analysis
only), the coverage (:mod:`babbling.explore.coverage`) and the interest
model's regions. Random streams, spawned from ``seed``: the interest model's,
the exploration's (noise and the postures of an empty model), the camera's
and arm encoders', and the evaluation set's (its own, so that every strategy
of a seed is evaluated on the same targets).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from babbling._validate import check_float, check_instance, check_int
from babbling.config import BabblingConfig, ObservationConfig
from babbling.config_base import Config, field_default
from babbling.errors import ConfigError
from babbling.explore.attempt import CameraAttempt
from babbling.explore.coverage import occupied_voxels
from babbling.explore.evaluation import evaluation_targets, reach_errors
from babbling.explore.protocols import GOAL, make_interest, make_sensorimotor
from babbling.explore.result import ExplorationRun
from babbling.goal import GoalBabbling, goal_box
from nao_kin.body import Body

#: Exploration noise (rad, per joint): the project's goal babbling's (``GoalBabbling.noise_rad``).
EXPLORATION_NOISE_RAD = field_default(GoalBabbling, "noise_rad")
#: Arm encoder noise (rad): ``BabblingConfig.arm_encoder_noise_rad``'s default.
ARM_ENCODER_NOISE_RAD = field_default(BabblingConfig, "arm_encoder_noise_rad")
#: Seed of the evaluation set: one fixed set per body and camera configuration, the same
#: for every strategy and seed, so that learning curves are compared on the same targets.
EVAL_SEED = 0
#: What an interest model can be told of an attempt (:attr:`ExploreConfig.competence`).
COMPETENCES = ("camera", "model_fk")


def _params(value: object, name: str) -> tuple:
    """``value`` as a tuple of ``(str, value)`` pairs."""
    try:
        pairs = tuple((k, v) for k, v in value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be (name, value) pairs, got {value!r}") from None
    if not all(isinstance(k, str) for k, _ in pairs):
        raise ConfigError(f"{name} must be (name, value) pairs with str names, got {value!r}")
    return tuple((k, v) for k, v in pairs)


@dataclass(frozen=True)
class ExploreConfig(Config):
    """What an exploration run does (frozen, validated; :meth:`to_dict` / :meth:`from_dict`).

    Attributes
    ----------
    budget : int
        Motor executions (>= 1; 20,000: the issue's equal budget).
    interest, sensorimotor : str
        Registered model names (:func:`babbling.explore.protocols.make_interest`,
        ``make_sensorimotor``); checked when the run starts.
    interest_params, sensorimotor_params : tuple of (str, value)
        Keyword parameters of the models' factories.
    exploration_noise_rad : float
        Standard deviation of the Gaussian noise added, per joint, to the
        inverse's posture for a goal choice (>= 0; 0.15 rad, the project's
        goal babbling's ``noise_rad``, :class:`babbling.goal.GoalBabbling`,
        a choice of this project: Rolf et al. 2010 tune it per arm).
    arm_encoder_noise_rad : float
        Standard deviation of the arm encoders: the sensorimotor model learns
        the measured posture (>= 0; ``BabblingConfig.arm_encoder_noise_rad``'s
        0.0017 rad).
    failure_error_m : float or None
        The error of an attempt the camera did not see (> 0); None: the goal
        box's diagonal (the largest error a goal in it can have).
    checkpoints : int
        Evaluations spread evenly over the budget (>= 1, <= budget; 20: a
        curve point every 1,000 executions of the issue's 20,000); one more
        is made at 0 executions (NaN reach errors: the model has no sample;
        coverage 0), so a run has ``checkpoints + 1``.
    n_eval_targets : int
        Evaluation targets (>= 1; 200: the issue's brief, a 95% CI of a mean
        error about +/- 14% of its spread).
    observation : ObservationConfig
        The camera model (its ``observer`` must be ``"model"``).
    goal_box_scale : float
        The goal space: the body's goal box (:func:`babbling.goal.goal_box`)
        scaled about its centre by this factor (> 0; 1, the default: the box
        itself; above 1 it holds goals the arm cannot reach). The evaluation
        targets stay in the unscaled box.
    """

    budget: int = 20_000
    interest: str = "learning_progress"
    sensorimotor: str = "nearest"
    interest_params: tuple = ()
    sensorimotor_params: tuple = ()
    exploration_noise_rad: float = EXPLORATION_NOISE_RAD
    arm_encoder_noise_rad: float = ARM_ENCODER_NOISE_RAD
    failure_error_m: float | None = None
    checkpoints: int = 20
    n_eval_targets: int = 200
    observation: ObservationConfig = ObservationConfig()
    goal_box_scale: float = 1.0
    competence: str = "camera"

    def __post_init__(self) -> None:
        self._set("budget", check_int(self.budget, "budget", 1))
        for name in ("interest", "sensorimotor"):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise ConfigError(f"{name} must be a model name (str), got "
                                  f"{getattr(self, name)!r}")
        self._set("interest_params", _params(self.interest_params, "interest_params"))
        self._set("sensorimotor_params", _params(self.sensorimotor_params,
                                                 "sensorimotor_params"))
        for name in ("exploration_noise_rad", "arm_encoder_noise_rad"):
            self._set(name, check_float(getattr(self, name), name, 0, math.pi, low_open=False))
        if self.failure_error_m is not None:
            self._set("failure_error_m", check_float(self.failure_error_m, "failure_error_m",
                                                     0, 100))
        self._set("checkpoints", check_int(self.checkpoints, "checkpoints", 1))
        if self.checkpoints > self.budget:
            raise ConfigError(f"checkpoints = {self.checkpoints} exceeds budget = "
                              f"{self.budget}; give checkpoints <= budget")
        self._set("n_eval_targets", check_int(self.n_eval_targets, "n_eval_targets", 1))
        self._set("goal_box_scale", check_float(self.goal_box_scale, "goal_box_scale", 0, 100))
        if self.competence not in COMPETENCES:
            raise ConfigError(f"competence must be one of {', '.join(COMPETENCES)}, got "
                              f"{self.competence!r}")
        check_instance(self.observation, "observation", ObservationConfig)
        if self.observation.observer != "model":
            raise ConfigError("observation.observer must be 'model' (the statistical camera) "
                              f"for exploration, got {self.observation.observer!r}")

    def checkpoint_executions(self) -> np.ndarray:
        """Executions done at each checkpoint, shape (checkpoints + 1,), from 0 to budget."""
        return np.round(np.linspace(0, self.budget, self.checkpoints + 1)).astype(np.int64)


def explore(body: Body, config: ExploreConfig = ExploreConfig(), seed: int = 0,
            progress: Callable[[int, int], None] | None = None) -> ExplorationRun:
    """Run one exploration of ``body`` closed on its camera.

    Parameters
    ----------
    body : nao_kin.body.Body
    config : ExploreConfig
    seed : int
        Seeds every random stream (>= 0); the same seed, the same run.
    progress : callable, optional
        ``progress(done, budget)`` at each checkpoint.

    Returns
    -------
    ExplorationRun

    Raises
    ------
    ConfigError
        On a bad configuration or seed, an unknown model name, bad model
        parameters, or a body whose evaluation set cannot be drawn.
    """
    return run_with_camera(body, config, seed, progress, CameraAttempt)


def run_with_camera(body: Body, config: ExploreConfig, seed: int,
                    progress: Callable[[int, int], None] | None, camera_class: type
                    ) -> ExplorationRun:
    """:func:`explore` with another camera (``camera_class(body, observation, noise_rad)``
    with :class:`CameraAttempt`'s ``draw``, ``see``, ``measured``; the bench's baseline)."""
    check_instance(config, "config", ExploreConfig)
    seed = check_int(seed, "seed", 0)
    observation = config.observation.bind(body)
    low, high = (np.asarray(b, dtype=np.float64) for b in goal_box(body))
    centre, half = 0.5 * (low + high), 0.5 * config.goal_box_scale * (high - low)
    box = (low, high) if config.goal_box_scale == 1.0 else (centre - half, centre + half)
    interest = make_interest(config.interest, body, box, **dict(config.interest_params))
    model = make_sensorimotor(config.sensorimotor, body, **dict(config.sensorimotor_params))
    failure_m = (float(np.linalg.norm(box[1] - box[0])) if config.failure_error_m is None
                 else config.failure_error_m)
    s_interest, s_explore, s_camera = np.random.SeedSequence(seed).spawn(3)
    rng_interest = np.random.default_rng(s_interest)
    n, k = config.budget, body.n_arm
    rng_explore = np.random.default_rng(s_explore)
    ranges = np.asarray(body.babbling_ranges_rad)
    noise = rng_explore.standard_normal((n, k)) * config.exploration_noise_rad
    blind = rng_explore.uniform(ranges[:, 0], ranges[:, 1], (n, k))
    camera = camera_class(body, observation, config.arm_encoder_noise_rad)
    draws = camera.draw(n, np.random.default_rng(s_camera))
    targets = evaluation_targets(body, config.n_eval_targets, EVAL_SEED, observation)
    marks = config.checkpoint_executions()
    rec = _empty_record(n, k, len(marks), config.n_eval_targets)
    q_rad, goal_m, detected, outcome_m, outcome_fk_m, error_m = (rec[name] for name in (
        "q_rad", "goal_m", "detected", "outcome_m", "outcome_fk_m", "error_m"))
    lower, upper = body.arm_lower, body.arm_upper
    told_fk = config.competence == "model_fk"
    c = 0
    for i in range(n + 1):
        while c < len(marks) and marks[c] == i:  # checkpoint c: reach error, coverage, regions
            rec["reach_error_m"][c] = reach_errors(body, model, targets)
            rec["coverage_voxels"][c] = occupied_voxels(outcome_m)  # NaN rows skipped
            rec["regions"].append(list(interest.regions()))
            if progress is not None:
                progress(i, n)
            c += 1
        if i == n:
            break
        choice = np.asarray(interest.choose(rng_interest), dtype=np.float64)
        if interest.space == GOAL:
            q = model.inverse(choice)
            q = blind[i] if q is None else np.asarray(q, dtype=np.float64)
            if told_fk:
                q_fk = np.minimum(np.maximum(q, lower), upper)
                fk_error = float(np.linalg.norm(body.marker_position(q_fk) - choice))
            q = np.minimum(np.maximum(q + noise[i], lower), upper)
            goal_m[i] = choice
        else:
            q = np.minimum(np.maximum(choice, lower), upper)
        seen = camera.see(q, draws, i)
        q_rad[i], outcome_fk_m[i], detected[i] = q, seen.marker_m, seen.detected
        error = math.nan
        if seen.detected:
            outcome_m[i] = seen.outcome_m
            model.add(camera.measured(q, draws, i), seen.outcome_m)
            if interest.space == GOAL:
                error = float(np.linalg.norm(choice - seen.outcome_m))
        elif interest.space == GOAL:
            error = failure_m
        if told_fk and interest.space == GOAL:
            error = fk_error
        error_m[i] = error
        interest.record(choice, outcome_m[i].copy(), error)
    return ExplorationRun(body_name=body.name, config=config, seed=seed, executions=marks,
                          eval_targets_m=targets, **rec)


def _empty_record(n: int, k: int, n_marks: int, n_targets: int) -> dict:
    """The arrays a run fills, by :class:`ExplorationRun` field name (NaN: not yet, or none)."""
    return {"q_rad": np.zeros((n, k)), "goal_m": np.full((n, 3), np.nan),
            "detected": np.zeros(n, dtype=bool), "outcome_m": np.full((n, 3), np.nan),
            "outcome_fk_m": np.zeros((n, 3)), "error_m": np.full(n, np.nan),
            "reach_error_m": np.full((n_marks, n_targets), np.nan),
            "coverage_voxels": np.zeros(n_marks, dtype=np.int64), "regions": []}


__all__ = ["ARM_ENCODER_NOISE_RAD", "COMPETENCES", "EVAL_SEED", "EXPLORATION_NOISE_RAD",
           "ExplorationRun", "ExploreConfig", "explore", "run_with_camera"]
