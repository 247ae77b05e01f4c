"""The paper's pointing experiment (Sec. 4): a person moves an object, the robot reaches for it.

A simulated person moves the object (``babbling.person``) within and beyond
the arm's reach. The robot's head tracks it at the camera's 30 Hz through the
same bottom camera, noise and dropout model as the babbling marker
(``babbling.Observer``; the object's tag faces the camera, so no
viewing-angle gate); the experiment logs ``PersonConfig.n_frames`` of those
frames, evenly spaced (about 1,400, as the paper's t(1400)). On every logged
frame the object is detected, the larger model (the paper's 15x15) sets the
arm; the smaller model's (the paper's 5x5) and the analytic IK's postures are
computed on the same observation and logged (the IK tracks: its preferred
posture is its previous answer). Between detections every model holds its
last posture. Each model is tagged by its map size's label (``"15x15"``) and
the IK by :data:`~eval.experiments.metrics.IK_LABEL`.

Errors compare the reached marker with the observed object, as the paper
did; ``reach_true_mm`` compares it with where the object really was.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass

import numpy as np

from babbling import BabblingConfig, Observer
from babbling.person import PersonConfig, PersonTrajectory, person_trajectory
from eval.errors import EvalInputError
from eval.experiments.metrics import IK_LABEL, REACH_FRAME, reach_errors
from eval.experiments.stats import PairedTTest, Summary
from eval.experiments.training import model_size
from eval.io import write_text
from nao_kin import NaoModel, solve_ik
from nao_kin.ik import REST_POSTURE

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
        Whether the analytic IK reaches the observed (or, undetected, the
        true) object position exactly.
    tracks : dict of str -> ModelTrack
        By tag, in column order: the larger map's label (it drives the arm),
        the smaller map's, then :data:`IK_LABEL`.
    maps : tuple of str
        The two maps' tags, ``(larger, smaller)``.
    """

    t_s: np.ndarray
    target_true_m: np.ndarray
    target_obs_m: np.ndarray
    detected: np.ndarray
    reachable: np.ndarray
    tracks: dict
    maps: tuple[str, str]

    @property
    def n_frames(self) -> int:
        """Frames simulated."""
        return int(self.t_s.shape[0])

    def summary(self) -> dict:
        """Mean and SD per model over detected frames (all, within reach, beyond), and the t-test.

        The paired t-test (``scipy.stats.ttest_rel``) compares the smaller
        map's errors (``a``) with the larger's (``b``) frame by frame, as the
        paper's t(1400) compared 5x5 with 15x15. ``baseline`` names the IK's tag.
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
        }

    def to_csv(self) -> str:
        """Frames as CSV (the columns ``nao-pointing view --pointing`` reads)."""
        cols = ["t_s", "target_x_m", "target_y_m", "target_z_m",
                "obs_x_m", "obs_y_m", "obs_z_m", "detected", "reachable"]
        for tag in self.tracks:
            cols += [f"{tag}_q{k}" for k in range(4)]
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


def _ik_tracking(nao: NaoModel, targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """IK postures frame by frame, each preferring the previous answer (a moving target)."""
    q = np.empty((len(targets), 4))
    reached = np.empty(len(targets), dtype=bool)
    prev = REST_POSTURE
    for i, p in enumerate(targets):
        res = solve_ik(nao, p, q_preferred=prev, frame=REACH_FRAME)
        q[i] = prev = res.q
        reached[i] = res.status == "reached"
    return q, reached


def run_pointing(
    nao: NaoModel,
    large,
    small,
    *,
    person: PersonConfig | None = None,
    seed: int = 0,
    observer: Observer | None = None,
) -> PointingResult:
    """Run the pointing experiment with two trained models and the IK.

    Parameters
    ----------
    nao : NaoModel
    large, small : som.HebbianAssociation
        The model that drives the arm (the paper's 15x15) and the one logged
        beside it (the paper's 5x5); tagged by their maps' sizes, which must differ.
    person : babbling.person.PersonConfig, optional
    seed : int
        Seeds the trajectory and the camera noise (two child streams).
    observer : babbling.Observer, optional
        Camera and head; by default the babbling defaults at the experiment's
        frame rate.
    """
    maps = (model_size(large).label, model_size(small).label)
    if maps[0] == maps[1]:
        raise EvalInputError(f"the two models must differ in map size; both are {maps[0]}")
    cfg = PersonConfig() if person is None else person
    traj_rng, obs_rng = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(2))
    n_dense = max(cfg.n_frames, int(round(cfg.duration_s * CAMERA_RATE_HZ)))
    dense = person_trajectory(cfg.replace(n_frames=n_dense), traj_rng)
    obs_model = observer or Observer(frame_rate_hz=n_dense / cfg.duration_s, model=nao)
    obs = obs_model.observe(dense.p_torso_m, None, rng=obs_rng)
    logged = np.round(np.linspace(0, n_dense - 1, cfg.n_frames)).astype(np.int64)
    traj = PersonTrajectory(dense.t_s[logged], dense.p_torso_m[logged], dense.speed_m_s[logged])
    detected = obs.detected[logged]
    p_obs = obs.p_est_torso_m[logged]
    # what each model is given: the observation, or, between detections, nothing new
    target_for = np.where(detected[:, None], p_obs, traj.p_torso_m)
    seen = target_for[detected]
    q_ik_seen, reached_seen = _ik_tracking(nao, seen)
    reachable = np.empty(len(detected), dtype=bool)
    reachable[detected] = reached_seen
    if (~detected).any():
        reachable[~detected] = solve_ik(nao, traj.p_torso_m[~detected],
                                        frame=REACH_FRAME).status == "reached"
    postures = {IK_LABEL: q_ik_seen}
    for tag, model in zip(maps, (large, small), strict=True):
        postures[tag] = model.predict(seen) if len(seen) else np.empty((0, 4))
    tracks = {}
    for tag in (*maps, IK_LABEL):
        q = np.empty((len(detected), 4))
        q[detected] = postures[tag]
        q = _hold(q, detected, REST_POSTURE)
        reached_m, _, angle = reach_errors(nao, q, target_for)
        err = 1000.0 * np.linalg.norm(reached_m - p_obs, axis=-1)  # NaN where not detected
        err_true = 1000.0 * np.linalg.norm(reached_m - traj.p_torso_m, axis=-1)
        angle = np.where(detected, angle, np.nan)
        tracks[tag] = ModelTrack(q, reached_m, err, angle, err_true)
    return PointingResult(traj.t_s, traj.p_torso_m, p_obs, detected, reachable, tracks, maps)
