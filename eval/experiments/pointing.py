"""The paper's pointing experiment (Sec. 4): a person moves an object, the robot reaches for it.

A simulated person moves the object (``babbling.person``) around the body's
shoulder, within and beyond its arm's reach: the person's distances are the
Nao's (:class:`~babbling.person.PersonConfig`'s defaults), scaled on another
body by the ratio of its arm's reach to the Nao's (:func:`person_for`), and
so are the object's tag and the detector's farthest depth
(:func:`pointing_observation`: the scene is the Nao's, scaled). The robot's
head tracks the object at the camera's 30 Hz through the same camera, noise
and dropout model as the babbling marker (``babbling.Observer``; the
object's tag faces the camera, so no viewing-angle gate). The object is
never occluded: the experiment switches ``ObservationConfig.occlusion`` off
(:func:`without_occlusion`), because the pointing arm's posture depends on
the detections, so the arm hiding the object would need the camera and the
arm in one joint loop, which this experiment does not model.

Frames are logged at ``PersonConfig.rate_hz`` until ``n_detected`` of them
are detected (1,401 by default: the paper's t(1400) needs 1,401 pairs), at
most ``max_frames`` (:class:`EvalInputError` when the cap is hit); with
``PersonConfig.n_frames`` set, exactly that many are logged instead. Every
random draw is prefix-stable (the trajectory row by row, the camera noise in
blocks of :data:`NOISE_BLOCK` frames with their own seeds), so a run that
stops earlier is the beginning of a longer one of the same seed.

On every detected frame the larger model (the paper's 15x15) sets the arm;
the smaller model's (the paper's 5x5) and the body's IK's postures are
computed on the same observation and logged. The Nao's closed-form IK tracks
(its preferred posture is its previous answer); a numerical IK solves every
frame in one batch from the body's rest posture. Between detections every
model holds its last posture. Each model is tagged by its map size's label
(``"15x15"``) and the IK by :data:`~eval.experiments.metrics.IK_LABEL`.
Both readings of the paper's "hand positions determined by the SOMs" are
kept (:mod:`eval.experiments.pointing_result`): each map's input winner
(``winner``) and the marker at the chosen posture (``posture``).

Errors compare the model's hand position with the observed object, as the
paper did; ``error_true_mm`` compares the reached marker with where the
object really was.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from babbling import BabblingConfig, ObservationConfig, Observer
from babbling.observation import FrameStatus, ObservationNoise
from babbling.person import PersonConfig, PersonTrajectory, person_trajectory
from eval.errors import EvalInputError
from eval.experiments.arm_motion import DEFAULT_ARM_MOTION, ArmMotion
from eval.experiments.metrics import IK_LABEL, reach_errors
from eval.experiments.pointing_result import (
    LOST_STATUSES,
    ModelTrack,
    PointingResult,
    WinnerTrack,
)
from eval.experiments.robots import has_closed_form_ik, ik_label, rest_posture
from eval.experiments.training import model_size
from nao_kin import solve_ik
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.body import Body, as_body
from nao_kin.ik import REACHED
from nao_kin.ik.analytic import solve_ik_tracking
from nao_kin.ik.numerical import reach_bound_m

#: Rate at which the head tracks the object (the camera's frame rate, babbling's), Hz.
CAMERA_RATE_HZ = BabblingConfig().frame_rate_hz
#: Camera frames per block of noise draws (each block its own child seed).
NOISE_BLOCK = 4096


@dataclasses.dataclass(frozen=True)
class CameraFrames:
    """Every camera frame (30 Hz) up to the last logged one, shape (m, ...), and the logged ones.

    ``index`` (n,) is each logged frame's camera frame; ``p_obs_m`` is NaN
    where the object was not detected. The moving arm is commanded on these.
    """

    p_true_m: np.ndarray
    p_obs_m: np.ndarray
    detected: np.ndarray
    index: np.ndarray

    def until(self, n_logged: int) -> CameraFrames:
        """The camera frames up to the ``n_logged``-th logged frame."""
        index = self.index[:n_logged]
        m = int(index[-1]) + 1
        return CameraFrames(self.p_true_m[:m], self.p_obs_m[:m], self.detected[:m], index)


@dataclasses.dataclass(frozen=True)
class LoggedFrames:
    """The logged frames: the object's path and what the camera made of it, shape (n, ...).

    ``status`` holds a :class:`~babbling.observation.FrameStatus` per frame;
    ``p_obs_m`` is NaN where the object was not detected. ``camera``: the
    camera's frames behind them.
    """

    trajectory: PersonTrajectory
    p_obs_m: np.ndarray
    status: np.ndarray
    camera: CameraFrames | None = None

    @property
    def detected(self) -> np.ndarray:
        """Boolean mask of the detected frames, shape (n,)."""
        return self.status == FrameStatus.DETECTED


def _noise(observer: Observer, seq: np.random.SeedSequence, n: int) -> ObservationNoise:
    """The camera's draws for ``n`` frames, block by block (prefix-stable in ``n``)."""
    blocks = [observer.draw_noise(NOISE_BLOCK, np.random.default_rng(np.random.SeedSequence(
        seq.entropy, spawn_key=(*seq.spawn_key, b)))) for b in range(-(-n // NOISE_BLOCK))]
    return ObservationNoise(**{f.name: _joined([getattr(b, f.name) for b in blocks], n)
                               for f in dataclasses.fields(ObservationNoise)})


def _joined(parts: list, n: int) -> np.ndarray | None:
    """The first ``n`` rows of the blocks' draws; None for a draw not made (e.g. no outliers)."""
    return None if parts[0] is None else np.concatenate(parts)[:n]


def _observe(body: Body, cfg: PersonConfig, observer: Observer, seqs: tuple,
             n_log: int) -> LoggedFrames:
    """The first ``n_log`` logged frames: the camera watches every frame, every k-th is logged."""
    idx = np.round(np.arange(n_log) * (observer.frame_rate_hz / cfg.rate_hz)).astype(np.int64)
    n_dense = int(idx[-1]) + 1
    dense = person_trajectory(cfg, np.random.default_rng(seqs[0]), body,
                              t_s=np.arange(n_dense) / observer.frame_rate_hz)
    obs = observer.observe(dense.p_torso_m, None, noise=_noise(observer, seqs[1], n_dense))
    traj = PersonTrajectory(dense.t_s[idx], dense.p_torso_m[idx], dense.speed_m_s[idx])
    camera = CameraFrames(dense.p_torso_m, obs.p_est_torso_m,
                          obs.status == FrameStatus.DETECTED, idx)
    return LoggedFrames(traj, obs.p_est_torso_m[idx], obs.status[idx], camera)


def without_occlusion(observer: Observer) -> Observer:
    """``observer`` with ``ObservationConfig.occlusion`` off (itself when it is off already).

    The pointing arm's posture depends on the detections, so the arm hiding
    the object would need one joint loop of camera and arm: the object is
    watched without the occlusion gate (a babbling configuration with
    occlusion on can be passed all the same).
    """
    if not observer.config.occlusion:
        return observer
    return Observer(observer.config.replace(occlusion=False), observer.tracking,
                    observer.frame_rate_hz, observer.body)


def log_frames(body: Body, cfg: PersonConfig, observer: Observer, seed: int) -> LoggedFrames:
    """Log frames until ``cfg.n_detected`` are detected (or exactly ``cfg.n_frames``).

    ``observer`` watches without occlusion (:func:`without_occlusion`).

    The run ends on its ``n_detected``-th detection. The camera is simulated
    over a guess of the frames needed, doubled until enough are detected;
    the draws being prefix-stable, the guess does not change the frames.

    Raises
    ------
    EvalInputError
        When ``cfg.max_frames`` frames hold fewer than ``cfg.n_detected``
        detections (the message counts the lost frames by cause), or when the
        observer's frame rate is below the logging rate.
    """
    if cfg.rate_hz > observer.frame_rate_hz:
        raise EvalInputError(f"the logging rate ({cfg.rate_hz:g} Hz) exceeds the camera's "
                             f"({observer.frame_rate_hz:g} Hz): lower it")
    observer = without_occlusion(observer)
    seqs = tuple(np.random.SeedSequence(seed).spawn(2))
    if cfg.fixed_length:
        return _observe(body, cfg, observer, seqs, cfg.n_frames)
    n_log = min(cfg.max_frames, max(64, math.ceil(1.25 * cfg.n_detected)))
    while True:
        frames = _observe(body, cfg, observer, seqs, n_log)
        count = np.cumsum(frames.detected)
        if count[-1] >= cfg.n_detected:
            stop = int(np.searchsorted(count, cfg.n_detected)) + 1
            return LoggedFrames(PersonTrajectory(*(a[:stop] for a in dataclasses.astuple(
                frames.trajectory))), frames.p_obs_m[:stop], frames.status[:stop],
                frames.camera.until(stop))
        if n_log == cfg.max_frames:
            lost = ", ".join(f"{s.name.lower()} {int((frames.status == s).sum())}"
                             for s in LOST_STATUSES)
            raise EvalInputError(
                f"the object was detected on only {int(count[-1])} of the {n_log} frames "
                f"allowed (max_frames), short of n_detected={cfg.n_detected}; lost: {lost}. "
                "Raise max_frames, lower n_detected, or move the person's object within "
                "the camera's view and depth range")
        n_log = min(cfg.max_frames, 2 * n_log)


def _hold(q: np.ndarray, detected: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Postures held between detections: each frame takes the last detected frame's posture."""
    idx = np.where(detected, np.arange(len(detected)), -1)
    last = np.maximum.accumulate(idx)
    out = np.where((last >= 0)[:, None], q[np.maximum(last, 0)], start)
    return out


def _held(body: Body, q_seen: np.ndarray, detected: np.ndarray) -> np.ndarray:
    """Postures of every frame, shape (n, n_arm): the detected frames' held, from rest."""
    q = np.empty((len(detected), body.n_arm))
    q[detected] = q_seen
    return _hold(q, detected, rest_posture(body))


def _camera_postures(body: Body, camera: CameraFrames, models: dict, frame: str) -> dict:
    """Each model's chosen posture on every camera frame, shape (m, n_arm): the arm's commands.

    As on the logged frames: the maps' on each detection, the IK's (tracking
    from frame to frame when closed form), held between detections, from rest.
    """
    d = camera.detected
    seen = camera.p_obs_m[d]
    if not len(seen):
        chosen = {tag: np.empty((0, body.n_arm)) for tag in (*models, IK_LABEL)}
    else:
        chosen = {tag: model.predict(seen) for tag, model in models.items()}
        chosen[IK_LABEL] = (_ik_tracking(body, seen, frame)[0] if has_closed_form_ik(body)
                            else np.array(solve_ik(body, seen, frame=frame).q))
    return {tag: _held(body, q, d) for tag, q in chosen.items()}


def _ik_tracking(body: Body, targets: np.ndarray, frame: str) -> tuple[np.ndarray, np.ndarray]:
    """IK postures along the frames, each preferring the previous answer (a moving target).

    One batched call (:func:`nao_kin.ik.analytic.solve_ik_tracking`, a
    compiled loop): the answers of a loop of one-target ``solve_ik`` calls.
    """
    res = solve_ik_tracking(body, targets.reshape(-1, 3), rest_posture(body), frame)
    return np.array(res.q), res.status == REACHED


def _ik_postures(body: Body, target_for: np.ndarray, true_m: np.ndarray,
                 detected: np.ndarray, frame: str) -> tuple[np.ndarray, np.ndarray]:
    """The IK's postures on the detected frames, and whether each frame's object is reachable.

    A closed-form IK tracks frame by frame; a numerical one solves all the
    frames (observed or, undetected, true positions) in one batch.
    """
    reachable = np.empty(len(detected), dtype=bool)
    if not has_closed_form_ik(body):
        res = solve_ik(body, target_for, frame=frame)
        reachable[:] = res.status == REACHED
        return np.array(res.q[detected]), reachable
    q_seen, reachable[detected] = _ik_tracking(body, target_for[detected], frame)
    if (~detected).any():
        reachable[~detected] = solve_ik(body, true_m[~detected], frame=frame).status == REACHED
    return q_seen, reachable


def arm_reach_m(body: Body) -> float:
    """How far the marker gets from the shoulder: the marker chain's length (m).

    :func:`nao_kin.ik.numerical.reach_bound_m`, the sum of the chain's link
    lengths: the Nao's 0.198 m, within 1% of the farthest marker of 20,000
    random in-limit postures on every registered body.
    """
    return reach_bound_m(body.chain(body.marker_frame))


def person_scale(body: Body) -> float:
    """``arm_reach_m(body) / arm_reach_m(nao)``: 1.0 on the Nao, about 2.5 on Romeo."""
    return arm_reach_m(body) / arm_reach_m(get_body(NAO))


def person_for(body: Body, person: PersonConfig | None = None) -> PersonConfig:
    """``person`` (given at the Nao's scale) as it moves the object around ``body``.

    The waypoints' distances from the shoulder are scaled by
    :func:`person_scale`, so about the same share of them lies within reach;
    directions and timing are kept. On the Nao: ``person`` itself (the
    identical trajectory).
    """
    cfg = PersonConfig() if person is None else person
    scale = person_scale(body)
    if scale == 1.0:
        return cfg
    return cfg.replace(radius_m=tuple(scale * r for r in cfg.radius_m))


def pointing_observation(body: Body, config: ObservationConfig | None = None
                         ) -> ObservationConfig:
    """The camera's configuration for the person's object on ``body``.

    ``config`` (default the babbling's) with the tag's side
    (``marker_side_m``) and the detector's farthest depth (``depth_max_m``)
    scaled by :func:`person_scale`, so that the object, moved at the scaled
    distances, looks to the camera as on the Nao, and ``occlusion`` off (the
    module docstring says why). On the Nao, occlusion off: ``config`` itself.
    """
    cfg = ObservationConfig() if config is None else config
    if cfg.occlusion:
        cfg = cfg.replace(occlusion=False)
    scale = person_scale(body)
    if scale == 1.0:
        return cfg
    return cfg.replace(marker_side_m=scale * cfg.marker_side_m,
                       depth_max_m=scale * cfg.depth_max_m)


def run_pointing(
    body: Body,
    large,
    small,
    *,
    person: PersonConfig | None = None,
    seed: int = 0,
    observer: Observer | None = None,
    arm_motion: str | ArmMotion = DEFAULT_ARM_MOTION,
) -> PointingResult:
    """Run the pointing experiment with two trained models and the body's IK.

    Parameters
    ----------
    body : nao_kin.body.Body
        The robot (``get_body(name)``) the models were trained on.
    large, small : som.HebbianAssociation
        The model that drives the arm (the paper's 15x15) and the one logged
        beside it (the paper's 5x5); tagged by their maps' sizes, which must differ.
    person : babbling.person.PersonConfig, optional
        The object's motion at the Nao's scale (scaled to ``body`` by
        :func:`person_for`) and how many frames to log (``n_detected``, or a
        fixed ``n_frames``).
    seed : int
        Seeds the trajectory and the camera noise (two child streams).
    observer : babbling.Observer, optional
        Camera and head; by default the babbling defaults on ``body``
        (:func:`pointing_observation`) at the camera's frame rate. Its
        occlusion gate is switched off (:func:`without_occlusion`): the
        arm's posture depends on the detections.
    arm_motion : {"instant", "follow"} or ArmMotion
        How the arm reaches each chosen posture
        (:class:`~eval.experiments.arm_motion.ArmMotion`). ``"instant"`` (the
        default: the moving arm makes every pointing error 8-24 mm larger,
        further from the paper's; docs/realism.md): in the frame it is chosen. ``"follow"``: every
        model, the IK alike, is chosen on every camera frame and commands an
        arm that moves there under the babbling's joint speed and acceleration
        limits, and the errors are those of where its marker really is on each
        logged frame, lag included.

    Raises
    ------
    EvalInputError
        Models of the same size, or too few detections within ``max_frames``
        (:func:`log_frames`).
    """
    body = as_body(body)
    frame = body.marker_frame
    motion = ArmMotion.of(arm_motion)
    maps = (model_size(large).label, model_size(small).label)
    if maps[0] == maps[1]:
        raise EvalInputError(f"the two models must differ in map size; both are {maps[0]}")
    cfg = person_for(body, person)
    obs_model = observer or Observer(pointing_observation(body), frame_rate_hz=CAMERA_RATE_HZ,
                                     body=body)
    log = log_frames(body, cfg, obs_model, seed)
    traj, detected, p_obs = log.trajectory, log.detected, log.p_obs_m
    # what each model is given: the observation, or, between detections, nothing new
    target_for = np.where(detected[:, None], p_obs, traj.p_torso_m)
    seen = target_for[detected]
    q_ik_seen, reachable = _ik_postures(body, target_for, traj.p_torso_m, detected, frame)
    postures = {IK_LABEL: q_ik_seen}
    winners = {}
    for tag, model in zip(maps, (large, small), strict=True):
        postures[tag] = model.predict(seen) if len(seen) else np.empty((0, body.n_arm))
        w = np.empty((len(detected), 3))
        w[detected] = model.input_weights_[model.input_winner(seen)] if len(seen) else 0.0
        w = _hold(w, detected, np.full(3, np.nan))
        winners[tag] = WinnerTrack(w, 1000.0 * np.linalg.norm(w - p_obs, axis=-1))
    if motion.moving:  # the camera frames' choices command the arm, seen on the logged frames
        commands = _camera_postures(body, log.camera, dict(zip(maps, (large, small),
                                                               strict=True)), frame)
        dt_s = 1.0 / obs_model.frame_rate_hz
        postures = {tag: motion.follow(q, rest_posture(body), dt_s)[log.camera.index]
                    for tag, q in commands.items()}
    tracks = {}
    for tag in (*maps, IK_LABEL):
        q = postures[tag] if motion.moving else _held(body, postures[tag], detected)
        reached_m, _, angle = reach_errors(body, q, target_for, frame)
        err = 1000.0 * np.linalg.norm(reached_m - p_obs, axis=-1)  # NaN where not detected
        err_true = 1000.0 * np.linalg.norm(reached_m - traj.p_torso_m, axis=-1)
        angle = np.where(detected, angle, np.nan)
        tracks[tag] = ModelTrack(q, reached_m, err, angle, err_true)
    distance = np.linalg.norm(traj.p_torso_m - body.shoulder_position, axis=-1)
    return PointingResult(traj.t_s, traj.p_torso_m, p_obs, detected, reachable, tracks, maps,
                          body.name, ik_label(body), status=log.status, winners=winners,
                          distance_m=distance, speed_m_s=traj.speed_m_s,
                          arm_reach_m=arm_reach_m(body), person=cfg,
                          arm_motion=motion.to_dict())
