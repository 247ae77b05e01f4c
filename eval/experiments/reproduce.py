"""``nao-pointing reproduce``: the paper's results rebuilt from nothing, with the IK beside them.

Two babbling sessions (training, 40 min; test, 30 min, independent seeds),
six models (5x5 and 15x15 on the first 1%, 10% and 100%), Table 1, the
pointing experiment, figures and a report page, all from one seed.
"""

from __future__ import annotations

import importlib.metadata
import platform
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from babbling import babble
from babbling.person import PersonConfig
from eval.errors import EvalInputError
from eval.experiments.pointing import run_pointing
from eval.experiments.table1 import reach_by_model, run_table1
from eval.experiments.table1 import write as write_table1
from eval.experiments.training import child_seeds, map_label, parse_map_size
from eval.io import write_json, write_text
from eval.progress import Progress
from eval.report import figures
from eval.report.page import render
from eval.report.tables import table1_markdown
from nao_kin import NaoModel


@dataclass(frozen=True)
class ReproduceConfig:
    """What the reproduction runs; defaults are the paper's.

    Attributes
    ----------
    seed : int
        The one seed everything derives from (child seeds by numpy's
        SeedSequence: training session, test session, models, experiment).
    train_minutes, test_minutes : float
        Babbling durations (the paper: about 40 and 30 minutes).
    maps : tuple of str
        Map sizes, smallest first (the paper: 5x5 and 15x15).
    fractions : tuple of float
        Shares of the training session, in time order (the paper: 1%, 10%, 100%).
    n_iterations : int
        Online training iterations per model (the paper: 20,000).
    person : PersonConfig
        The pointing experiment's object motion (about 2.5 min, 1,400 frames).
    """

    seed: int = 0
    train_minutes: float = 40.0
    test_minutes: float = 30.0
    maps: tuple[str, ...] = ("5x5", "15x15")
    fractions: tuple[float, ...] = (0.01, 0.1, 1.0)
    n_iterations: int = 20000
    person: PersonConfig = field(default_factory=PersonConfig)

    def __post_init__(self) -> None:
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise EvalInputError(f"seed must be an integer >= 0, got {self.seed!r}")
        for name in ("train_minutes", "test_minutes"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise EvalInputError(f"{name} must be a positive number of minutes, got {v!r}")
        if len(self.maps) < 2:
            raise EvalInputError("maps needs at least two sizes (the small and the large model)")
        for m in self.maps:
            parse_map_size(m)
        if not self.fractions or any(not (0 < f <= 1) for f in self.fractions):
            raise EvalInputError(f"fractions must lie in (0, 1], got {self.fractions!r}")
        if not isinstance(self.n_iterations, int) or self.n_iterations < 1:
            raise EvalInputError(f"n_iterations must be an integer >= 1, got {self.n_iterations!r}")

    def to_dict(self) -> dict:
        """Plain dict (for summary.json)."""
        d = asdict(self)
        d["person"] = self.person.to_dict()
        return d


def versions() -> dict[str, str]:
    """Versions of the packages that made the numbers."""
    out = {"python": platform.python_version()}
    for dist in ("nao-pointing", "numpy", "scipy", "numba", "pin", "matplotlib", "pyarrow"):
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
    nao = NaoModel.load()
    n_models = len(cfg.maps) * len(cfg.fractions)
    bar = Progress(n_models + 5, "reproduce", enabled=progress)
    with bar:
        train = babble(cfg.train_minutes, seed=s_train, model=nao)
        test = babble(cfg.test_minutes, seed=s_test, model=nao)
        bar.update(2)
        maps = tuple(parse_map_size(m) for m in cfg.maps)
        rows, models = run_table1(nao, train, test, maps=maps, fractions=cfg.fractions,
                                  seed=s_models, n_iterations=cfg.n_iterations,
                                  on_step=lambda _: bar.update())
        small, large = map_label(*maps[0]), map_label(*maps[-1])
        full = max(cfg.fractions)
        pointing = run_pointing(nao, models[(large, full)], models[(small, full)],
                                person=cfg.person, seed=s_point)
        bar.update()
        figs = {
            "lattice_5x5": f"fig_lattice_{small}.png",
            "lattice_15x15": f"fig_lattice_{large}.png",
            "trajectory": "fig_pointing_trajectory.png",
            "errors": "fig_errors.png",
        }
        X_train = train.X
        for key, label in (("lattice_5x5", small), ("lattice_15x15", large)):
            figures.lattice_figure(models[(label, full)], X_train, out / figs[key],
                                   f"{label} input map over the training marker positions")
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
        write_text(out / "README.md", render(rows, point_summary, figs, meta))
        bar.update()
    return ReproduceResult(rows, pointing, summary, out)


def pointing_text(summary: dict) -> str:
    """The pointing summary as a few plain-text lines (for stdout)."""
    lines = ["Pointing experiment (detected frames; error = |reached marker - observed object|):"]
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
    lines.append(f"  paired t-test 5x5 vs 15x15: t({t['df']}) = {t['t']:.2f}, p = {t['p']:.3g}")
    return "\n".join(lines)


def stdout_text(result: ReproduceResult) -> str:
    """What ``nao-pointing reproduce`` prints: Table 1 and the pointing summary."""
    return (
        "Table 1 (test session; mean ± SD)\n\n" + table1_markdown(result.table1) + "\n"
        + pointing_text(result.summary["pointing"]) + "\n"
        + f"\nReport written to {result.out_dir}/README.md\n"
    )
