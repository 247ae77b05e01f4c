"""``nao-pointing study``: the comparisons beyond the paper, measured and written up.

Four comparisons per map size, each from the one seed (child seeds by numpy's
SeedSequence):

- **readouts**: one pair trained on a random-targets session, every readout
  of :mod:`som.readouts` scored by :mod:`eval.experiments.readouts` on the
  same test targets (a separate session);
- **growth**: a :data:`GROWTH_FROM` pair trained for half the iterations,
  grown to the size (:mod:`som.growth`) and trained for the other half,
  against the pair from scratch with all iterations, same training samples;
- **goal vs random babbling**: at equal numbers of samples (the first ``n``
  detections of each session), coverage (occupied 1 cm voxels) and the reach
  error of a pair trained on them, on a test session of ``uniform`` postures
  (neutral between the two);
- **other bodies**: each body of :attr:`StudyConfig.bodies` (any names of
  the registry, :func:`nao_kin.bodies.available_bodies`), readouts against
  the body's own IK (:mod:`eval.experiments.bodies`).

The first three run on the study's body (:attr:`StudyConfig.robot`, the Nao
by default). The babbling sessions are shared by every size. The comparisons run directly
here, not through the sweep machinery (:mod:`eval.sweep`), whose cells vary
map size, data and readout of the ``som`` package but not growth,
equal-sample strategy comparisons or bodies. The write-up (tables, figures,
findings) is :mod:`eval.report.study_page`.
"""

from __future__ import annotations

import shlex
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

import eval.experiments.paper as paper
from babbling import babble, occupied_voxels
from eval.errors import EvalInputError
from eval.experiments import defaults
from eval.experiments.bodies import body_comparison
from eval.experiments.readouts import readout_errors
from eval.experiments.robots import NAO, robot_name, robot_names
from eval.experiments.stats import Summary
from eval.experiments.training import child_seeds, map_sizes, train_pair
from eval.io import ResultFolder, write_json, write_text
from eval.progress import Progress
from eval.report.study_page import findings, render, tables_markdown, write_figures
from nao_kin.bodies import available_bodies, get_body
from som import PAPER_TRAINING, MapSize, TrainingConfig
from som.growth import grow_association

#: The 5 mm goal of the readout comparison (issue 9).
GOAL_MM = 5.0
#: The size growth starts from (the paper's small map).
GROWTH_FROM = defaults.GROWTH_FROM


@dataclass(frozen=True)
class StudyConfig:
    """Sizes of the study; the defaults finish in a few minutes on 2 cores.

    Attributes
    ----------
    seed : int
    robot : str
        The body the readouts, growth and goal comparisons run on (a name of
        :func:`nao_kin.bodies.available_bodies`; default the Nao).
    bodies : tuple of str
        The bodies whose readouts are compared with their own IK; a comma
        list or a sequence of registry names (default: every registered body
        but :attr:`robot`; empty, ``()`` or ``""``: none).
    train_minutes, test_minutes : float
        Sessions (training: readouts, growth, goal vs random, other bodies; test).
    maps : tuple of som.MapSize
        The sizes compared, each at least :data:`GROWTH_FROM` (growth starts
        there); any spelling of :func:`~eval.experiments.training.map_sizes`.
        Default: the paper's large map, 15x15.
    n_iterations : int
        Online iterations per model (growth: half small, half grown).
    sample_counts : tuple of int
        Goal vs random: numbers of samples compared.
    n_test : int
        Test targets used (the first of the test session).
    n_ik : int
        Test targets given to each other body's IK.
    """

    seed: int = defaults.STUDY_SEED
    robot: str = NAO
    bodies: tuple[str, ...] | None = None
    train_minutes: float = paper.TRAIN_MINUTES
    test_minutes: float = paper.SHORT_TEST_MINUTES
    maps: tuple[MapSize, ...] = paper.MAP_SIZES[-1:]
    n_iterations: int = PAPER_TRAINING.n_iterations
    sample_counts: tuple[int, ...] = (1000, 3000, 10000, 30000)
    n_test: int = 10000
    n_ik: int = 200

    def __post_init__(self) -> None:
        if int(self.seed) < 0:
            raise EvalInputError("seed must be >= 0")
        robot_name(self.robot)
        if self.bodies is None:
            bodies = tuple(n for n in available_bodies() if n != self.robot)
        elif self.bodies in ((), [], ""):
            bodies = ()
        else:
            bodies = robot_names(self.bodies, "bodies")
        object.__setattr__(self, "bodies", bodies)
        for name in ("train_minutes", "test_minutes"):
            if not float(getattr(self, name)) > 0:
                raise EvalInputError(f"{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("n_iterations", "n_test", "n_ik"):
            if int(getattr(self, name)) < 2:
                raise EvalInputError(f"{name} must be an integer >= 2, got {getattr(self, name)}")
        maps = map_sizes(self.maps, "maps")
        small = [m.label for m in maps if m.rows < GROWTH_FROM.rows or m.cols < GROWTH_FROM.cols]
        if small:
            raise EvalInputError(f"maps must be at least {GROWTH_FROM.label} (growth starts "
                                 f"there), got {', '.join(small)}")
        object.__setattr__(self, "maps", maps)
        counts = tuple(int(n) for n in self.sample_counts)
        if not counts or min(counts) < 10 or list(counts) != sorted(set(counts)):
            raise EvalInputError(f"sample_counts must increase and be >= 10, got {counts}")
        object.__setattr__(self, "sample_counts", counts)

    @property
    def training(self) -> TrainingConfig:
        """The paper's training settings with :attr:`n_iterations`."""
        return TrainingConfig(n_iterations=self.n_iterations)

    def to_dict(self) -> dict:
        """Plain dict (for results.json); map sizes as labels."""
        return {**asdict(self), "bodies": list(self.bodies), "maps": [m.label for m in self.maps]}

    def command(self, out_dir: str | Path) -> str:
        """The ``nao-pointing study`` command line of this config writing into ``out_dir``.

        The settings without a flag (test session, sample counts, test targets)
        are in results.json.
        """
        return shlex.join(["nao-pointing", "study", "--out", str(out_dir), "--seed",
                           str(self.seed), "--robot", self.robot, "--bodies",
                           ",".join(self.bodies), "--minutes", f"{self.train_minutes:g}",
                           "--map", ",".join(m.label for m in self.maps),
                           "--iterations", str(self.n_iterations)])


def _mean(values: np.ndarray) -> float:
    return float(np.mean(values))


def compare_readouts(body, train, X_test, cfg: StudyConfig, size: MapSize, seed: int) -> dict:
    """Reach error (mm) of every readout of one pair of ``size`` on the same targets."""
    model = train_pair(train.X, train.Y, size, seed=seed, training=cfg.training)
    errors = readout_errors(body, model, X_test, train.X, train.Y)
    return {"reach_mm": {k: Summary.of(v.reach_mm).to_dict() for k, v in errors.items()},
            "quantization_mm": Summary.of(errors["winner"].quantization_mm).to_dict()}


def compare_growth(body, train, X_test, cfg: StudyConfig, size: MapSize, seed: int) -> dict:
    """Grown (:data:`GROWTH_FROM` for half the iterations, then ``size``) against scratch."""
    s_scratch, s_small, s_draws = child_seeds(seed, 3)
    half = cfg.n_iterations // 2
    scratch = train_pair(train.X, train.Y, size, seed=s_scratch, training=cfg.training)
    small = train_pair(train.X, train.Y, GROWTH_FROM, seed=s_small,
                       training=TrainingConfig(n_iterations=half))
    grown = grow_association(small, size.rows, size.cols, n_iterations=cfg.n_iterations - half)
    idx = np.random.default_rng(s_draws).integers(0, train.X.shape[0], cfg.n_iterations - half)
    grown.partial_fit(train.X[idx], train.Y[idx])
    out = {}
    for label, model in (("grown", grown), ("scratch", scratch)):
        e = readout_errors(body, model, X_test, train.X, train.Y,
                           readouts=("winner", "local_linear"))
        out[label] = {"winner": _mean(e["winner"].reach_mm),
                      "local_linear": _mean(e["local_linear"].reach_mm),
                      "quantization_mm": _mean(e["winner"].quantization_mm)}
    return out


def compare_goal(body, sessions: dict, X_test, cfg: StudyConfig, size: MapSize,
                 seed: int) -> dict:
    """Coverage and reach error against the number of samples, per babbling strategy."""
    n_max = min(s.X.shape[0] for s in sessions.values())
    counts = [n for n in cfg.sample_counts if n <= n_max] or [n_max]
    out: dict = {"n_samples": counts}
    for name, s in sessions.items():
        rows = []
        for n in counts:
            X, Y = s.X[:n], s.Y[:n]
            model = train_pair(X, Y, size, seed=seed, training=cfg.training)
            e = readout_errors(body, model, X_test, X, Y, readouts=("winner", "local_linear"))
            rows.append({"n": n, "voxels": occupied_voxels(X),
                         "winner": _mean(e["winner"].reach_mm),
                         "local_linear": _mean(e["local_linear"].reach_mm)})
        out[name] = rows
    return out


def compare_body(name: str, cfg: StudyConfig, size: MapSize, seed: int) -> dict:
    """Body ``name``: the readouts of a pair of ``size`` against the body's own IK."""
    r = body_comparison(get_body(name), train_minutes=cfg.train_minutes,
                        test_minutes=cfg.test_minutes, size=size, training=cfg.training,
                        seed=seed, n_test=cfg.n_test, n_ik=cfg.n_ik)
    return {"n_train": r.n_train, "n_voxels": r.n_voxels, "baseline": r.baseline,
            "reach_mm": {k: v.to_dict() for k, v in r.summaries().items()}}


def run_study(cfg: StudyConfig, out_dir: str | Path, progress: bool = True, *,
              force: bool = False) -> dict:
    """Run every comparison for every size, write tables, figures and ``README.md``.

    ``out_dir`` is checked before any computing and written all or nothing,
    with a ``MANIFEST.json`` (:class:`eval.io.ResultFolder`; ``force``
    replaces a non-empty folder that holds no manifest).

    Returns
    -------
    dict
        The results (also written to ``results.json``): ``config`` (with
        ``robot`` and ``bodies``), ``goal_mm``, ``growth_from``, ``voxels`` (the
        study body's training coverage) and, by map label, ``maps[label]`` with
        ``readouts``, ``growth``, ``goal`` and ``bodies[name]``.
    """
    folder = ResultFolder(out_dir, cfg.command(out_dir), force)
    s_train, s_goal, s_test, s_uniform, s_models, s_bodies = child_seeds(cfg.seed, 6)
    body = get_body(cfg.robot)
    results: dict = {"config": cfg.to_dict(), "goal_mm": GOAL_MM,
                     "growth_from": GROWTH_FROM.label}
    with Progress(2 + (3 + len(cfg.bodies)) * len(cfg.maps), "study", enabled=progress) as bar:
        bar.label = "study: babbling   "
        train = babble(cfg.train_minutes, s_train, "random_targets", body=body)
        results["voxels"] = occupied_voxels(train.X)
        X_test = babble(cfg.test_minutes, s_test, "random_targets", body=body).X[:cfg.n_test]
        sessions = {"random_targets": train,
                    "goal": babble(cfg.train_minutes, s_goal, "goal", body=body)}
        X_uniform = babble(cfg.test_minutes, s_uniform, "uniform", body=body).X[:cfg.n_test]
        bar.update(2)
        results["maps"] = {}
        for size in cfg.maps:
            part = results["maps"][size.label] = {}
            found = part["bodies"] = {}
            steps = [
                (part, "readouts", lambda s=size: compare_readouts(body, train, X_test, cfg, s,
                                                                   s_models)),
                (part, "growth", lambda s=size: compare_growth(body, train, X_test, cfg, s,
                                                               s_models)),
                (part, "goal", lambda s=size: compare_goal(body, sessions, X_uniform, cfg, s,
                                                           s_models)),
            ] + [(found, name, lambda s=size, n=name: compare_body(n, cfg, s, s_bodies))
                 for name in cfg.bodies]
            for where, name, step in steps:
                bar.label = f"study: {size.label} {name:<8}"
                where[name] = step()
                bar.update(1)
    with folder as out:
        figures = write_figures(results, out)
        write_json(out / "results.json", results)
        write_text(out / "tables.md", tables_markdown(results))
        write_text(out / "README.md", render(results, figures))
    return results


def stdout_text(r: dict) -> str:
    """What the command prints: the findings, one paragraph each."""
    return "\n\n".join(findings(r)) + "\n"


__all__ = ["GOAL_MM", "GROWTH_FROM", "StudyConfig", "run_study", "stdout_text"]
