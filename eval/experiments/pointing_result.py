"""What the pointing experiment logged, frame by frame, and its summary and CSV.

Two readings of the paper's "hand positions determined by the SOMs" are kept
for each map, each with its own paired t-test between the smaller map and
the larger (the paper's t(1400) compared 5x5 with 15x15):

- ``winner``: the weights of the input map's winning unit for the observed
  object (a hand position the map holds: the measure of the paper's Table 1);
- ``posture``: the marker at the posture the maps choose, by forward
  kinematics (where the robot's hand would really go).

The IK has no map, so only the ``posture`` reading. Errors are taken over the
detected frames against the observed object, as the paper did
("the 3D position of the marker was taken as a ground truth").
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field

import numpy as np

import eval.experiments.paper as paper
from babbling.observation import FrameStatus
from babbling.person import PersonConfig
from eval.experiments.metrics import IK_LABEL
from eval.experiments.stats import PairedTTest, Summary
from eval.io import write_text
from nao_kin.bodies.registry import NAO

#: The readings of "hand positions determined by the SOMs", in the order reported.
READINGS = ("winner", "posture")
#: The reading that ``summary()["ttest"]`` and ``models[...]["error_mm"]`` hold (as before).
TTEST_READING = "posture"
#: Why a frame was lost, by FrameStatus, in the summary's ``lost`` (every one, 0 or not).
LOST_STATUSES = tuple(s for s in FrameStatus if s != FrameStatus.DETECTED)


@dataclass(frozen=True)
class ModelTrack:
    """One model's postures and errors over the experiment, shape (n, ...) per frame.

    ``reached_m`` is the marker at the posture (forward kinematics),
    ``error_mm`` its distance from the observed object (NaN where the object
    was not detected), ``error_true_mm`` from the true object.
    """

    q: np.ndarray
    reached_m: np.ndarray
    error_mm: np.ndarray
    pointing_deg: np.ndarray
    error_true_mm: np.ndarray


@dataclass(frozen=True)
class WinnerTrack:
    """One map's ``winner`` reading: its input winner's weights, shape (n, 3) m, and error.

    Held between detections like the postures; ``error_mm`` (n,) is NaN
    where the object was not detected.
    """

    winner_m: np.ndarray
    error_mm: np.ndarray


@dataclass(frozen=True)
class PointingResult:
    """Every logged frame of the experiment.

    Attributes
    ----------
    t_s : ndarray, shape (n,)
        Time of each logged frame from the start, s.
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
        the smaller map's, then :data:`IK_LABEL` (the ``posture`` reading).
    maps : tuple of str
        The two maps' tags, ``(larger, smaller)``.
    robot : str
        The body's registry name.
    baseline_label : str
        The IK's name (:func:`eval.experiments.robots.ik_label`).
    status : ndarray of int8, shape (n,), optional
        A :class:`babbling.observation.FrameStatus` per frame: why it was lost.
    winners : dict of str -> WinnerTrack
        The ``winner`` reading, by map tag.
    distance_m : ndarray, shape (n,), optional
        The true object's distance from the shoulder.
    speed_m_s : ndarray, shape (n,), optional
        The object's speed.
    arm_reach_m : float
        How far the marker gets from the shoulder
        (:func:`eval.experiments.pointing.arm_reach_m`).
    person : babbling.person.PersonConfig, optional
        The motion and logging rule the run used (scaled to the body).
    arm_motion : dict, optional
        How the arm reached the chosen postures
        (:meth:`eval.experiments.arm_motion.ArmMotion.to_dict`: ``mode``, limits).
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
    status: np.ndarray | None = None
    winners: dict = field(default_factory=dict)
    distance_m: np.ndarray | None = None
    speed_m_s: np.ndarray | None = None
    arm_reach_m: float = math.nan
    person: PersonConfig | None = None
    arm_motion: dict | None = None

    @property
    def n_frames(self) -> int:
        """Frames logged."""
        return int(self.t_s.shape[0])

    def reading_errors(self, reading: str) -> dict[str, np.ndarray]:
        """Error per frame (mm, NaN where not detected) of each model under ``reading``.

        ``"winner"``: the maps only; ``"posture"``: the maps and the IK.
        """
        if reading == "winner":
            return {tag: w.error_mm for tag, w in self.winners.items()}
        if reading == "posture":
            return {tag: tr.error_mm for tag, tr in self.tracks.items()}
        raise ValueError(f"reading must be one of {READINGS}, got {reading!r}")

    def _groups(self) -> dict[str, np.ndarray]:
        d = self.detected
        return {"all": d, "within_reach": d & self.reachable, "beyond_reach": d & ~self.reachable}

    def _reading(self, reading: str) -> dict:
        """One reading's per-model summaries by group and its paired t-test (small vs large)."""
        groups = self._groups()
        errors = self.reading_errors(reading)
        large, small = self.maps
        d = self.detected
        ttest = PairedTTest.of(errors[small][d], errors[large][d])
        return {
            "models": {tag: {g: Summary.of(e[m]).to_dict() for g, m in groups.items()}
                       for tag, e in errors.items()},
            "ttest": {"a": small, "b": large, **ttest.to_dict()},
        }

    def summary(self) -> dict:
        """Mean and SD per model over detected frames (all, within reach, beyond), and the t-tests.

        The keys of before keep their meaning: ``models`` and ``ttest`` hold
        the ``posture`` reading (``ttest_reading``); the paired t-test
        (``scipy.stats.ttest_rel``) compares the smaller map's errors (``a``)
        with the larger's (``b``) frame by frame. ``readings`` holds both
        readings, each with its ``models`` and ``ttest``. ``n_lost`` frames
        were not detected, ``lost`` says why (by
        :class:`~babbling.observation.FrameStatus`, lower case; they add up to
        ``n_lost``); ``stop`` is the logging rule; ``within_reach_share`` the
        share of detected frames the IK reaches; ``distance_m`` the object's
        distance from the shoulder over the logged frames, beside the arm's
        reach; ``person`` the person's config as run (scaled to the body);
        ``paper`` the paper's figures (None on a body other than the Nao);
        ``arm_motion`` how the arm reached the chosen postures (``mode``
        ``"instant"`` or ``"follow"``, and the follower's limits).
        """
        d = self.detected
        groups = self._groups()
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
        readings = {r: self._reading(r) for r in READINGS if r != "winner" or self.winners}
        n_detected = int(d.sum())
        n_within = int((d & self.reachable).sum())
        return {
            "n_frames": self.n_frames,
            "n_detected": n_detected,
            "n_within_reach": n_within,
            "duration_s": float(self.t_s[-1] - self.t_s[0]) if self.n_frames else 0.0,
            "models": models,
            "baseline": IK_LABEL,
            "ttest": readings[TTEST_READING]["ttest"],
            "robot": self.robot,
            "baseline_label": self.baseline_label,
            "n_lost": self.n_frames - n_detected,
            "lost": self._lost(),
            "stop": self._stop_rule(),
            "within_reach_share": n_within / n_detected if n_detected else math.nan,
            "distance_m": self._distances(),
            "speed_m_s": (None if self.speed_m_s is None else
                          Summary.of(self.speed_m_s).to_dict()),
            "ttest_reading": TTEST_READING,
            "readings": readings,
            "person": None if self.person is None else self.person.to_dict(),
            "paper": paper_figures(self.robot, self.maps),
            "arm_motion": self.arm_motion,
        }

    def _lost(self) -> dict[str, int] | None:
        if self.status is None:
            return None
        return {s.name.lower(): int((self.status == s).sum()) for s in LOST_STATUSES}

    def _stop_rule(self) -> dict | None:
        p = self.person
        if p is None:
            return None
        return {"rule": "n_frames" if p.fixed_length else "n_detected",
                "n_detected": None if p.fixed_length else p.n_detected,
                "max_frames": p.frame_budget, "rate_hz": p.rate_hz}

    def _distances(self) -> dict | None:
        if self.distance_m is None:
            return None
        r = self.distance_m
        within = r <= self.arm_reach_m
        return {"arm_reach_m": self.arm_reach_m, "all": Summary.of(r).to_dict(),
                "detected": Summary.of(r[self.detected]).to_dict(),
                "within_arm_reach_share": float(within.mean()) if r.size else math.nan}

    def to_csv(self) -> str:
        """Frames as CSV (the columns ``nao-pointing view --pointing`` reads, and more).

        Per model tag: the posture ``TAG_q0..``, the marker at it
        ``TAG_marker_{x,y,z}_m``, its error ``TAG_error_mm`` and pointing angle;
        per map also its winner's weights ``TAG_winner_{x,y,z}_m`` and
        ``TAG_winner_error_mm``. ``status`` names each frame's
        :class:`~babbling.observation.FrameStatus` (lower case).
        """
        cols = ["t_s", "target_x_m", "target_y_m", "target_z_m",
                "obs_x_m", "obs_y_m", "obs_z_m", "detected", "reachable"]
        extra = [name for name, v in (("distance_m", self.distance_m),
                                      ("speed_m_s", self.speed_m_s)) if v is not None]
        cols += extra
        for tag, track in self.tracks.items():
            cols += [f"{tag}_q{k}" for k in range(track.q.shape[1])]
            cols += [f"{tag}_marker_{a}_m" for a in "xyz"]
            cols += [f"{tag}_error_mm", f"{tag}_pointing_deg"]
            if tag in self.winners:
                cols += [f"{tag}_winner_{a}_m" for a in "xyz"] + [f"{tag}_winner_error_mm"]
        blocks = [self.t_s, self.target_true_m, self.target_obs_m, self.detected,
                  self.reachable, *(getattr(self, name) for name in extra)]
        for tag, tr in self.tracks.items():
            blocks += [tr.q, tr.reached_m, tr.error_mm, tr.pointing_deg]
            if tag in self.winners:
                blocks += [self.winners[tag].winner_m, self.winners[tag].error_mm]
        # one float64 table, its rows as Python floats: no numpy scalar per cell
        table = np.column_stack([np.asarray(b, dtype=np.float64) for b in blocks])
        status = (None if self.status is None else
                  [FrameStatus(int(v)).name.lower() for v in self.status.tolist()])
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(cols + ([] if status is None else ["status"]))
        for i, row in enumerate(table.tolist()):
            cells = ["" if math.isnan(v) else f"{v:.9g}" for v in row]
            if status is not None:
                cells.append(status[i])
            w.writerow(cells)
        return buf.getvalue()

    def write_csv(self, path) -> None:
        """Write :meth:`to_csv` atomically."""
        write_text(path, self.to_csv())


def paper_figures(robot: str, maps: tuple[str, ...]) -> dict | None:
    """The paper's pointing figures for the maps it ran, or None (another body, or neither map).

    ``models``: label -> ``[mean, sd]`` (mm) of the maps among ``maps`` that
    the paper ran; ``t`` and ``df`` of its t-test when it ran both.
    """
    if robot != NAO:
        return None
    known = {m.label: list(v) for m, v in paper.POINTING.items()}
    models = {tag: known[tag] for tag in maps if tag in known}
    if not models:
        return None
    out = {"models": models}
    if len(models) == len(maps) == len(known):
        out.update(paper.POINTING_TTEST)
    return out
