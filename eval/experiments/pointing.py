"""The paper's pointing experiment (Sec. 4): a person moves an object, the robot reaches for it.

A simulated person moves the object (``babbling.person``) around the body's
shoulder, within and beyond its arm's reach: the person's distances are the
Nao's (:class:`~babbling.person.PersonConfig`'s defaults), scaled on another
body by the ratio of its arm's reach to the Nao's (:func:`person_for`), and
so are the object's tag and the detector's farthest depth
(:func:`pointing_observation`: the scene is the Nao's, scaled). The robot's
head tracks the object at the camera's 30 Hz through the same camera, noise
and dropout model as the babbling marker (``babbling.Observer``; the
object's tag faces the camera, so no viewing-angle gate); the experiment logs
``PersonConfig.n_frames`` of those frames, evenly spaced (about 1,400, as the
paper's t(1400)). On every logged frame the object is detected, the larger
model (the paper's 15x15) sets the arm; the smaller model's (the paper's 5x5)
and the body's IK's postures are computed on the same observation and logged.
The Nao's closed-form IK tracks (its preferred posture is its previous
answer); a numerical IK solves every frame in one batch from the body's rest
posture (frame by frame it would take minutes). Between detections every
model holds its last posture. Each model is tagged by its map size's label
(``"15x15"``) and the IK by :data:`~eval.experiments.metrics.IK_LABEL`.

Errors compare the reached marker with the observed object, as the paper
did; ``reach_true_mm`` compares it with where the object really was.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass

import numpy as np

from babbling import BabblingConfig, ObservationConfig, Observer
from babbling.person import PersonConfig, PersonTrajectory, person_trajectory
from eval.errors import EvalInputError
from eval.experiments.metrics import IK_LABEL, reach_errors
from eval.experiments.robots import has_closed_form_ik, ik_label, rest_posture
from eval.experiments.stats import PairedTTest, Summary
from eval.experiments.training import model_size
from eval.io import write_text
from nao_kin import solve_ik
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.body import Body, as_body
from nao_kin.ik import REACHED
from nao_kin.ik.numerical import reach_bound_m

#: Rate at which the head tracks the object (the camera's frame rate, babbling's), Hz.
CAMERA_RATE_HZ = BabblingConfig().frame_rate_hz


@dataclass(frozen=True)
class ModelTrack:
    """One model's postures and errors over the experiment, shape (n, ...) per frame."""

    q: np.ndarray
    reached_m: np.ndarray
    error_mm: np.ndarray
    pointing_deg: np.ndarray
    error_true_mm: np.ndarray


@dataclass(frozen=True)
class PointingResult:
    """Every frame of the experiment.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
    target_true_m : ndarray, shape (n, 3)
        Where the object was (torso frame).
    target_obs_m : ndarray, shape (n, 3)
        Where the camera put it; NaN when not detected.
    detected : ndarray of bool, shape (n,)
    reachable : ndarray of bool, shape (n,)
        Whether the body's IK reaches the observed (or, undetected, the
        true) object position exactly.
    tracks : dict of str -> ModelTrack
        By tag, in column order: the larger map's label (it drives the arm),
        the smaller map's, then :data:`IK_LABEL`.
    maps : tuple of str
        The two maps' tags, ``(larger, smaller)``.
    robot : str
        The body's registry name.
    baseline_label : str
        The IK's name (:func:`eval.experiments.robots.ik_label`).
    """

    t_s: np.ndarray
    target_true_m: np.ndarray
    target_obs_m: np.ndarray
    detected: np.ndarray
    reachable: np.ndarray
    tracks: dict
    maps: tuple[str, str]
    robot: str = NAO
    baseline_label: str = ""

    @property
    def n_frames(self) -> int:
        """Frames simulated."""
        return int(self.t_s.shape[0])

    def summary(self) -> dict:
        """Mean and SD per model over detected frames (all, within reach, beyond), and the t-test.

        The paired t-test (``scipy.stats.ttest_rel``) compares the smaller
        map's errors (``a``) with the larger's (``b``) frame by frame, as the
        paper's t(1400) compared 5x5 with 15x15. ``baseline`` names the IK's
        tag, ``baseline_label`` the IK (``"analytic IK"``), ``robot`` the body.
        """
        d = self.detected
        groups = {"all": d, "within_reach": d & self.reachable, "beyond_reach": d & ~self.reachable}
        models = {}
        for tag, tr in self.tracks.items():
            models[tag] = {
                g: {
                    "error_mm": Summary.of(tr.error_mm[m]).to_dict(),
                    "error_true_mm": Summary.of(tr.error_true_mm[m]).to_dict(),
                    "pointing_deg": Summary.of(tr.pointing_deg[m]).to_dict(),
                }
                for g, m in groups.items()
            }
        large, small = self.maps
        ttest = PairedTTest.of(self.tracks[small].error_mm[d], self.tracks[large].error_mm[d])
        return {
            "n_frames": self.n_frames,
            "n_detected": int(d.sum()),
            "n_within_reach": int((d & self.reachable).sum()),
            "duration_s": float(self.t_s[-1] - self.t_s[0]) if self.n_frames else 0.0,
            "models": models,
            "baseline": IK_LABEL,
            "ttest": {"a": small, "b": large, **ttest.to_dict()},
            "robot": self.robot,
            "baseline_label": self.baseline_label,
        }

    def to_csv(self) -> str:
        """Frames as CSV (the columns ``nao-pointing view --pointing`` reads)."""
        cols = ["t_s", "target_x_m", "target_y_m", "target_z_m",
                "obs_x_m", "obs_y_m", "obs_z_m", "detected", "reachable"]
        for tag, track in self.tracks.items():
            cols += [f"{tag}_q{k}" for k in range(track.q.shape[1])]
            cols += [f"{tag}_hand_{a}_m" for a in "xyz"]
            cols += [f"{tag}_error_mm", f"{tag}_pointing_deg"]
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(cols)
        for i in range(self.n_frames):
            row = [self.t_s[i], *self.target_true_m[i], *self.target_obs_m[i],
                   int(self.detected[i]), int(self.reachable[i])]
            for tr in self.tracks.values():
                row += [*tr.q[i], *tr.reached_m[i], tr.error_mm[i], tr.pointing_deg[i]]
            w.writerow(["" if isinstance(v, float) and math.isnan(v) else f"{v:.9g}"
                        for v in map(float, row)])
        return buf.getvalue()

    def write_csv(self, path) -> None:
        """Write :meth:`to_csv` atomically."""
        write_text(path, self.to_csv())


def _hold(q: np.ndarray, detected: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Postures held between detections: each frame takes the last detected frame's posture."""
    idx = np.where(detected, np.arange(len(detected)), -1)
    last = np.maximum.accumulate(idx)
    out = np.where((last >= 0)[:, None], q[np.maximum(last, 0)], start)
    return out


def _ik_tracking(body: Body, targets: np.ndarray, frame: str) -> tuple[np.ndarray, np.ndarray]:
    """IK postures frame by frame, each preferring the previous answer (a moving target)."""
    q = np.empty((len(targets), body.n_arm))
    reached = np.empty(len(targets), dtype=bool)
    prev = rest_posture(body)
    for i, p in enumerate(targets):
        res = solve_ik(body, p, q_preferred=prev, frame=frame)
        q[i] = prev = res.q
        reached[i] = res.status == REACHED
    return q, reached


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
    distances, looks to the camera as on the Nao. On the Nao: ``config`` itself.
    """
    cfg = ObservationConfig() if config is None else config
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
        :func:`person_for`).
    seed : int
        Seeds the trajectory and the camera noise (two child streams).
    observer : babbling.Observer, optional
        Camera and head; by default the babbling defaults on ``body``
        (:func:`pointing_observation`) at the experiment's frame rate.
    """
    body = as_body(body)
    frame = body.marker_frame
    maps = (model_size(large).label, model_size(small).label)
    if maps[0] == maps[1]:
        raise EvalInputError(f"the two models must differ in map size; both are {maps[0]}")
    cfg = person_for(body, person)
    traj_rng, obs_rng = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(2))
    n_dense = max(cfg.n_frames, int(round(cfg.duration_s * CAMERA_RATE_HZ)))
    dense = person_trajectory(cfg.replace(n_frames=n_dense), traj_rng, body=body)
    obs_model = observer or Observer(pointing_observation(body),
                                     frame_rate_hz=n_dense / cfg.duration_s, body=body)
    obs = obs_model.observe(dense.p_torso_m, None, rng=obs_rng)
    logged = np.round(np.linspace(0, n_dense - 1, cfg.n_frames)).astype(np.int64)
    traj = PersonTrajectory(dense.t_s[logged], dense.p_torso_m[logged], dense.speed_m_s[logged])
    detected = obs.detected[logged]
    p_obs = obs.p_est_torso_m[logged]
    # what each model is given: the observation, or, between detections, nothing new
    target_for = np.where(detected[:, None], p_obs, traj.p_torso_m)
    seen = target_for[detected]
    q_ik_seen, reachable = _ik_postures(body, target_for, traj.p_torso_m, detected, frame)
    postures = {IK_LABEL: q_ik_seen}
    for tag, model in zip(maps, (large, small), strict=True):
        postures[tag] = model.predict(seen) if len(seen) else np.empty((0, body.n_arm))
    tracks = {}
    for tag in (*maps, IK_LABEL):
        q = np.empty((len(detected), body.n_arm))
        q[detected] = postures[tag]
        q = _hold(q, detected, rest_posture(body))
        reached_m, _, angle = reach_errors(body, q, target_for, frame)
        err = 1000.0 * np.linalg.norm(reached_m - p_obs, axis=-1)  # NaN where not detected
        err_true = 1000.0 * np.linalg.norm(reached_m - traj.p_torso_m, axis=-1)
        angle = np.where(detected, angle, np.nan)
        tracks[tag] = ModelTrack(q, reached_m, err, angle, err_true)
    return PointingResult(traj.t_s, traj.p_torso_m, p_obs, detected, reachable, tracks, maps,
                          body.name, ik_label(body))
