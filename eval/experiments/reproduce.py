"""``nao-pointing reproduce``: the paper's results rebuilt from nothing, with the IK beside them.

Two babbling sessions (training and test, independent seeds), a model per
map size and share of the training session, Table 1, the pointing
experiment, figures and a report page, all from one seed, on one body of the
registry (``robot``, the Nao by default). The defaults are the paper's
(:mod:`eval.experiments.paper`): 40 and 30 minutes, six models (5x5 and
15x15 on the first 1%, 10% and 100%). On another body the protocol is the
same; its IK is the baseline, the person's distances scale with its arm
(:func:`eval.experiments.pointing.person_for`), and the paper's figures, the
Nao's, are not compared.
"""

from __future__ import annotations

import importlib.metadata
import platform
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

import eval.experiments.paper as paper
from babbling import babble
from babbling.person import PersonConfig
from eval.errors import EvalInputError
from eval.experiments.pointing import (
    arm_reach_m,
    person_for,
    person_scale,
    pointing_observation,
    run_pointing,
)
from eval.experiments.robots import NAO, ik_label, robot_name
from eval.experiments.table1 import reach_by_model, run_table1
from eval.experiments.table1 import write as write_table1
from eval.experiments.training import child_seeds, map_sizes, size_labels
from eval.io import write_json, write_text
from eval.progress import Progress
from eval.report import figures
from eval.report.page import render
from eval.report.tables import table1_markdown
from nao_kin.bodies import get_body
from nao_kin.files import package_version
from som import PAPER_TRAINING, MapSize, TrainingConfig


@dataclass(frozen=True)
class ReproduceConfig:
    """What the reproduction runs; defaults are the paper's (:mod:`eval.experiments.paper`).

    Attributes
    ----------
    seed : int
        The one seed everything derives from (child seeds by numpy's
        SeedSequence: training session, test session, models, experiment).
    robot : str
        The body (a name of :func:`nao_kin.bodies.available_bodies`; default
        the Nao, the paper's robot).
    train_minutes, test_minutes : float
        Babbling durations (the paper: about 40 and 30 minutes).
    maps : tuple of som.MapSize
        Map sizes, at least two different ones; any spelling of
        :func:`~eval.experiments.training.map_sizes` (``"7x7,12x12"``) is
        accepted and stored smallest first (the paper: 5x5 and 15x15). The
        pointing experiment drives the arm with the largest and logs the smallest.
    fractions : tuple of float
        Shares of the training session, in time order (the paper: 1%, 10%, 100%).
    n_iterations : int
        Online training iterations per model (the paper's:
        ``som.PAPER_TRAINING.n_iterations``); the other training settings are
        the paper's.
    person : PersonConfig
        The pointing experiment's object motion (about 2.5 min, 1,400 frames)
        at the Nao's scale; scaled to another body's arm by
        :func:`~eval.experiments.pointing.person_for`.
    """

    seed: int = 0
    robot: str = NAO
    train_minutes: float = paper.TRAIN_MINUTES
    test_minutes: float = paper.TEST_MINUTES
    maps: tuple[MapSize, ...] = paper.MAP_SIZES
    fractions: tuple[float, ...] = paper.FRACTIONS
    n_iterations: int = PAPER_TRAINING.n_iterations
    person: PersonConfig = field(default_factory=PersonConfig)

    def __post_init__(self) -> None:
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise EvalInputError(f"seed must be an integer >= 0, got {self.seed!r}")
        robot_name(self.robot)
        for name in ("train_minutes", "test_minutes"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise EvalInputError(f"{name} must be a positive number of minutes, got {v!r}")
        maps = tuple(sorted(map_sizes(self.maps, "maps"),
                            key=lambda m: (m.n_units, m.rows, m.cols)))
        if len(maps) < 2:
            raise EvalInputError("maps needs at least two different sizes (the small and the "
                                 f"large model), got {size_labels(maps)}")
        object.__setattr__(self, "maps", maps)
        if not self.fractions or any(not (0 < f <= 1) for f in self.fractions):
            raise EvalInputError(f"fractions must lie in (0, 1], got {self.fractions!r}")
        if not isinstance(self.n_iterations, int) or self.n_iterations < 1:
            raise EvalInputError(f"n_iterations must be an integer >= 1, got {self.n_iterations!r}")

    @property
    def training(self) -> TrainingConfig:
        """The paper's training settings with :attr:`n_iterations`."""
        return TrainingConfig(n_iterations=self.n_iterations)

    def command(self) -> str:
        """The ``nao-pointing reproduce`` command line of this config (flags that differ only).

        Fractions and the person's motion but its number of frames have no flag;
        they are in summary.json.
        """
        default = ReproduceConfig()
        flags = [f"--seed {self.seed}"]
        if self.robot != default.robot:
            flags.append(f"--robot {self.robot}")
        for flag, name in (("--map", "maps"), ("--train-minutes", "train_minutes"),
                           ("--test-minutes", "test_minutes"), ("--iterations", "n_iterations")):
            value = getattr(self, name)
            if value != getattr(default, name):
                flags.append(f"{flag} {size_labels(value) if name == 'maps' else f'{value:g}'}")
        if self.person.n_frames != default.person.n_frames:
            flags.append(f"--pointing-frames {self.person.n_frames}")
        return "nao-pointing reproduce " + " ".join(flags)

    def to_dict(self) -> dict:
        """Plain dict (for summary.json); map sizes as labels."""
        d = asdict(self)
        d["maps"] = [m.label for m in self.maps]
        d["person"] = self.person.to_dict()
        return d


def versions() -> dict[str, str]:
    """Versions of the packages that made the numbers."""
    out = {"python": platform.python_version(), "nao-pointing": package_version()}
    for dist in ("numpy", "scipy", "numba", "pin", "matplotlib", "pyarrow"):
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            out[dist] = "not installed"
    return out


@dataclass(frozen=True)
class ReproduceResult:
    """What a run produced: Table 1 rows, the pointing result and summary, the summary.json dict."""

    table1: list
    pointing: object
    summary: dict
    out_dir: Path


def reproduce(
    config: ReproduceConfig | None = None, out_dir: str | Path = "report", *, progress: bool = True
) -> ReproduceResult:
    """Run everything and write the report into ``out_dir`` (created if missing).

    Files: ``table1.csv``, ``table1.md``, ``pointing.csv``, ``summary.json``,
    ``fig_lattice_<map>.png``, ``fig_pointing_trajectory.png``,
    ``fig_errors.png`` and ``README.md``; each written atomically.
    """
    cfg = ReproduceConfig() if config is None else config
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    s_train, s_test, s_models, s_point = child_seeds(cfg.seed, 4)
    body = get_body(cfg.robot)
    n_models = len(cfg.maps) * len(cfg.fractions)
    bar = Progress(n_models + 5, "reproduce", enabled=progress)
    with bar:
        train = babble(cfg.train_minutes, seed=s_train, body=body)
        test = babble(cfg.test_minutes, seed=s_test, body=body)
        bar.update(2)
        rows, models = run_table1(body, train, test, maps=cfg.maps, fractions=cfg.fractions,
                                  seed=s_models, training=cfg.training,
                                  on_step=lambda _: bar.update())
        full = max(cfg.fractions)
        pointing = run_pointing(body, models[(cfg.maps[-1], full)], models[(cfg.maps[0], full)],
                                person=cfg.person, seed=s_point)
        bar.update()
        figs = {**{f"lattice_{m.label}": f"fig_lattice_{m.label}.png" for m in cfg.maps},
                "trajectory": "fig_pointing_trajectory.png", "errors": "fig_errors.png"}
        for m in cfg.maps:
            figures.lattice_figure(models[(m, full)], train.X, out / figs[f"lattice_{m.label}"],
                                   f"{m.label} input map over {body.name}'s training marker "
                                   "positions")
        figures.trajectory_figure(pointing, out / figs["trajectory"])
        figures.errors_figure(reach_by_model(rows), out / figs["errors"])
        bar.update()
        point_summary = pointing.summary()
        meta = {
            "seed": cfg.seed,
            "child_seeds": {"train": s_train, "test": s_test, "models": s_models,
                            "pointing": s_point},
            "config": cfg.to_dict(),
            "versions": versions(),
            "train": {"minutes": cfg.train_minutes, "n_frames": train.n_frames,
                      "n_detections": train.n_detections,
                      "detection_rate": train.detection_rate},
            "test": {"minutes": cfg.test_minutes, "n_frames": test.n_frames,
                     "n_detections": test.n_detections, "detection_rate": test.detection_rate},
            "body": body_summary(body, cfg),
        }
        summary = {
            **meta,
            "table1": [r.to_record() for r in rows],
            "pointing": point_summary,
            "figures": figs,
        }
        write_table1(rows, out)
        pointing.write_csv(out / "pointing.csv")
        write_json(out / "summary.json", summary)
        write_text(out / "README.md", render(rows, point_summary, figs, meta,
                                             paper_pointing(body.name), cfg.command()))
        bar.update()
    return ReproduceResult(rows, pointing, summary, out)


def body_summary(body, cfg: ReproduceConfig) -> dict:
    """What summary.json says of the body: its name, its IK, its reach, the person's motion.

    ``person`` is the motion the experiment ran (:func:`person_for`), the
    config's ``person`` scaled by ``person_scale``, and ``object`` the tag's
    side and the detector's farthest depth (:func:`pointing_observation`).
    """
    person = person_for(body, cfg.person)
    camera = pointing_observation(body)
    return {"robot": body.name, "baseline": ik_label(body), "arm_reach_m": arm_reach_m(body),
            "person_scale": person_scale(body), "person": person.to_dict(),
            "object": {"marker_side_m": camera.marker_side_m,
                       "depth_max_m": camera.depth_max_m}}


def paper_pointing(robot: str) -> dict | None:
    """The paper's pointing results as the report page takes them (labels, not sizes).

    None for a body other than the Nao: the paper has no figures for it.
    """
    if robot != NAO:
        return None
    return {"models": {m.label: v for m, v in paper.POINTING.items()}, **paper.POINTING_TTEST}


def pointing_text(summary: dict) -> str:
    """The pointing summary as a few plain-text lines (for stdout)."""
    lines = [f"Pointing experiment, robot {summary['robot']} (detected frames; error = "
             "|reached marker - observed object|):"]
    lines.append(f"  frames {summary['n_frames']}, detected {summary['n_detected']}, "
                 f"within reach {summary['n_within_reach']}")
    lines.append(f"  {'model':<6} {'all (mm)':>18} {'within reach':>18} {'beyond reach':>18}")
    for tag, groups in summary["models"].items():
        cells = []
        for g in ("all", "within_reach", "beyond_reach"):
            e = groups[g]["error_mm"]
            cells.append(f"{e['mean']:8.2f} ± {e['sd']:6.2f}")
        lines.append(f"  {tag:<6} " + " ".join(f"{c:>18}" for c in cells))
    t = summary["ttest"]
    lines.append(f"  paired t-test {t['a']} vs {t['b']}: t({t['df']}) = {t['t']:.2f}, "
                 f"p = {t['p']:.3g}")
    return "\n".join(lines)


def stdout_text(result: ReproduceResult) -> str:
    """What ``nao-pointing reproduce`` prints: Table 1 and the pointing summary."""
    return (
        f"Table 1, robot {result.summary['body']['robot']} (test session; mean ± SD)\n\n"
        + table1_markdown(result.table1) + "\n"
        + pointing_text(result.summary["pointing"]) + "\n"
        + f"\nReport written to {result.out_dir}/README.md\n"
    )
