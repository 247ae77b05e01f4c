"""``nao-pointing reproduce``: the paper's results rebuilt from nothing, over seeds, claims tested.

For each seed (ten by default, :data:`DEFAULT_SEEDS`): two babbling sessions
(training and test, independent child seeds), a model per map size and
share of the training session, the random control, Table 1 and the
pointing experiment (:func:`eval.experiments.seed_run.run_seed`), on one
body of the registry (``robot``, the Nao by default). Seeds run in parallel
over the cores (joblib's loky processes), and the results are those of a
sequential run. Then Table 1 over seeds
(:mod:`eval.experiments.over_seeds`), the paper's claims tested over seeds
(:mod:`eval.experiments.claims`), figures and a report page whose prose is
built from the claims' verdicts. The defaults are the paper's
(:mod:`eval.experiments.paper`): 40 and 30 minutes, six models (5x5 and
15x15 on the first 1%, 10% and 100%). On another body the protocol is the
same; its IK is the baseline, the person's distances scale with its arm
(:func:`eval.experiments.pointing.person_for`), and the paper's figures, the
Nao's, are not compared.
"""

from __future__ import annotations

import os
import shlex
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

import eval.experiments.paper as paper
from babbling.person import PersonConfig
from eval.errors import EvalInputError
from eval.experiments.arm_motion import DEFAULT_ARM_MOTION, ArmMotion
from eval.experiments.claims import pointing_claims, table1_claims
from eval.experiments.over_seeds import aggregate
from eval.experiments.presets import get_preset
from eval.experiments.reproduce_report import (
    WRITE_STAGES,
    body_summary,
    presets_compared,
    versions,
    write_report,
)
from eval.experiments.robots import NAO, robot_name
from eval.experiments.seed_run import (
    DEFAULT_SEEDS,
    parse_seeds,
    run_seed,
    seed_stages,
    seeds_text,
    stage_names,
)
from eval.experiments.table1 import FIRST
from eval.experiments.training import map_sizes, size_labels
from eval.io import ResultFolder
from eval.progress import Progress
from eval.report.tables import claims_markdown, table1_markdown
from nao_kin.bodies import get_body
from som import PAPER_TRAINING, MapSize, TrainingConfig


@dataclass(frozen=True)
class ReproduceConfig:
    """What the reproduction runs; defaults are the paper's (:mod:`eval.experiments.paper`).

    Attributes
    ----------
    seeds : tuple of int
        The seeds (default 0 to 9); any spelling of :func:`parse_seeds` is
        accepted and stored sorted. Each seed's child seeds (numpy's
        SeedSequence: training session, test session, models, pointing
        experiment, random control) are derived as
        :func:`eval.experiments.seed_run.run_seed` says.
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
    preset : str
        The unstated settings (a name of
        :func:`~eval.experiments.presets.preset_names`; default ``"default"``,
        the configs' defaults): the babbling strategy and session config and
        the training settings of every seed (:mod:`eval.experiments.presets`).
    arm_motion : str
        How the pointing experiment's arm reaches its postures (a mode of
        :class:`~eval.experiments.arm_motion.ArmMotion`, with the babbling's
        limits): ``"instant"`` (default, as before) or ``"follow"``.
    """

    seeds: tuple[int, ...] = DEFAULT_SEEDS
    robot: str = NAO
    train_minutes: float = paper.TRAIN_MINUTES
    test_minutes: float = paper.TEST_MINUTES
    maps: tuple[MapSize, ...] = paper.MAP_SIZES
    fractions: tuple[float, ...] = paper.FRACTIONS
    n_iterations: int = PAPER_TRAINING.n_iterations
    person: PersonConfig = field(default_factory=PersonConfig)
    preset: str = "default"
    arm_motion: str = DEFAULT_ARM_MOTION

    def __post_init__(self) -> None:
        object.__setattr__(self, "seeds", parse_seeds(self.seeds))
        if not isinstance(self.preset, str):
            raise EvalInputError(f"preset must be a preset's name, got {self.preset!r}")
        get_preset(self.preset)
        ArmMotion(mode=self.arm_motion)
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
        """The preset's training settings with :attr:`n_iterations` (default: the paper's)."""
        return get_preset(self.preset).training(self.n_iterations)

    def command(self) -> str:
        """The ``nao-pointing reproduce`` command line of this config (flags that differ only).

        Fractions and the person's motion but its number of frames have no flag;
        they are in summary.json.
        """
        default = ReproduceConfig()
        flags = [f"--seeds {seeds_text(self.seeds)}"]
        if self.robot != default.robot:
            flags.append(f"--robot {self.robot}")
        if self.preset != default.preset:
            flags.append(f"--preset {self.preset}")
        if self.arm_motion != default.arm_motion:
            flags.append(f"--arm-motion {self.arm_motion}")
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
        d["seeds"] = list(self.seeds)
        d["person"] = self.person.to_dict()
        return d


@dataclass(frozen=True)
class ReproduceResult:
    """What a run produced.

    Attributes
    ----------
    table1 : list of eval.experiments.over_seeds.Table1Cell
        Table 1 over seeds.
    seeds : list of eval.experiments.seed_run.SeedResult
        Every seed's results, in seed order.
    claims : list of eval.experiments.claims.Claim
    summary : dict
        summary.json's content.
    out_dir : Path
    """

    table1: list
    seeds: list
    claims: list
    summary: dict
    out_dir: Path

    @property
    def pointing(self):
        """The first seed's pointing experiment (the one ``pointing.csv`` holds)."""
        return self.seeds[0].pointing


def resolve_jobs(jobs: int | None, n_tasks: int) -> int:
    """Worker processes for ``n_tasks`` seeds: ``jobs`` (None: every core), at most ``n_tasks``.

    Raises
    ------
    EvalInputError
        If ``jobs`` is not an integer >= 1 (or None).
    """
    if jobs is None:
        jobs = os.cpu_count() or 1
    if isinstance(jobs, bool) or not isinstance(jobs, (int, np.integer)) or jobs < 1:
        raise EvalInputError(f"jobs must be an integer >= 1 (worker processes), got {jobs!r}")
    return max(1, min(int(jobs), n_tasks))


def run_seeds(cfg: ReproduceConfig, *, jobs: int | None = None, on_seed=None,
              on_stage=None) -> list:
    """Every seed of ``cfg`` run (:func:`run_seed`), in seed order, over ``jobs`` processes.

    This process and ``jobs - 1`` loky workers take the tasks from one queue
    (:func:`eval.workers.share_tasks`): first the parts of a seed's compiled
    kernels (:mod:`eval.experiments.warm_up`: on an empty numba cache each
    part is compiled once, by one process, into the shared cache, instead of
    every process compiling every kernel), then, once they are all done (so
    that no process compiles a kernel another is compiling), the seeds. The first seed,
    which keeps its models and training positions (for the figures), runs
    in this process (nothing to pickle). With one job everything runs here,
    seeds only. Each seed's results depend on its seed only, so any ``jobs``
    gives the same results. ``on_seed`` is called with each seed as its
    results arrive (progress); ``on_stage``, with one job only, with the name
    of each stage of each seed as it starts
    (:func:`~eval.experiments.seed_run.stage_names`).
    """
    from eval.experiments.warm_up import PARTS
    from eval.workers import share_tasks

    n_jobs = resolve_jobs(jobs, len(cfg.seeds))
    first = cfg.seeds[0]
    stages = on_stage if n_jobs == 1 else None
    warm = [("warm", cfg, part) for part in PARTS] if n_jobs > 1 else []
    seeds = [("seed", cfg, seed, seed == first, stages) for seed in cfg.seeds]

    def arrived(task: tuple, result) -> None:
        if task[0] == "seed" and on_seed is not None:
            on_seed(result.seed)

    results = share_tasks(_run_task, warm + seeds, n_jobs, own=len(warm), first=len(warm),
                          on_result=arrived)
    return results[len(warm):]


def _run_task(task: tuple):
    """One task of :func:`run_seeds`: ``("warm", cfg, part)`` or ``("seed", cfg, seed, keep,
    on_stage)`` (:func:`~eval.experiments.warm_up.warm_up`, :func:`run_seed`)."""
    if task[0] == "warm":
        from eval.experiments.warm_up import warm_up

        return warm_up(task[2], task[1])
    return run_seed(*task[1:])


def claims_of(cfg: ReproduceConfig, cells: list, results: list) -> list:
    """The paper's claims tested over the seeds: Table 1's, then the pointing experiment's."""
    means = {(c.map, c.fraction): {m: v for m, v in c.per_seed.items() if v is not None}
             for c in cells if c.sample == FIRST}
    labels = [m.label for m in cfg.maps]
    claims = table1_claims(means, labels, list(cfg.fractions))
    large, small = results[0].pointing.maps
    point = {tag: {m: np.array([r.pointing_means[tag][m] for r in results])
                   for m in results[0].pointing_means[tag]} for tag in (small, large)}
    return claims + pointing_claims(point, small, large)


def reproduce(
    config: ReproduceConfig | None = None, out_dir: str | Path = "report", *,
    progress: bool = True, jobs: int | None = None, force: bool = False,
) -> ReproduceResult:
    """Run every seed and write the report into ``out_dir``, all or nothing.

    Files: ``table1.csv`` (over seeds), ``table1_seeds.csv`` (every seed's
    rows), ``table1.md``, ``pointing.csv`` (the first seed's frames),
    ``summary.json`` (with the ``claims``), ``fig_lattice_<map>.png``,
    ``fig_pointing_trajectory.png``, ``fig_errors.png``,
    ``fig_table1_seeds.png``, ``README.md`` and ``MANIFEST.json`` (written
    last). ``out_dir`` is checked before any computing
    (:class:`eval.io.ResultFolder`: a new folder, an empty one, or one of an
    earlier run; ``force`` replaces any other folder); the files are built in
    a temporary folder beside it and swapped in at the end, so an interrupt
    leaves the old folder as it was.
    ``jobs``: worker processes (None: every core; see :func:`run_seeds`).
    Progress: one bar over the seeds, on stderr.
    """
    cfg = ReproduceConfig() if config is None else config
    n_jobs = resolve_jobs(jobs, len(cfg.seeds))
    folder = ResultFolder(out_dir, f"{cfg.command()} --out {shlex.quote(str(out_dir))}", force)
    body = get_body(cfg.robot)
    per_seed_stages = seed_stages(cfg)
    total = len(cfg.seeds) * per_seed_stages + len(WRITE_STAGES) + 2
    with Progress(total, _start_label(cfg, n_jobs), enabled=progress) as bar:
        stage = _Stages(bar)
        results = run_seeds(cfg, jobs=n_jobs, on_stage=stage,
                            on_seed=None if n_jobs == 1 else _seed_done(bar, cfg, n_jobs))
        stage("testing the claims over the seeds")
        cells = aggregate([r.rows for r in results])
        claims = claims_of(cfg, cells, results)
        with folder as out:
            figs, summary = write_report(cfg, body, results, cells, claims, out, stage=stage)
            stage("writing MANIFEST.json and moving the folder into place")
        stage.finish()
    return ReproduceResult(cells, results, claims, summary, Path(out_dir))


def _start_label(cfg: ReproduceConfig, n_jobs: int) -> str:
    """The bar's first label (with one job, the first seed's first stage replaces it)."""
    if n_jobs == 1:
        return stage_names(cfg, cfg.seeds[0])[0]
    return f"{len(cfg.seeds)} seed(s) over {n_jobs} processes: running"


class _Stages:
    """Names each stage on the bar as it starts; the stage before it counts as done then."""

    def __init__(self, bar: Progress) -> None:
        self.bar = bar
        self.running = False

    def __call__(self, name: str) -> None:
        self.bar.stage(name, 1 if self.running else 0)
        self.running = True

    def finish(self) -> None:
        """Count the last stage as done."""
        self.bar.update(1 if self.running else 0)
        self.running = False


def _seed_done(bar: Progress, cfg: ReproduceConfig, n_jobs: int):
    """With several jobs, a seed's stages all count as done when its results arrive."""
    done: list[int] = []
    n = seed_stages(cfg)

    def seed_done(seed: int) -> None:
        done.append(seed)
        bar.stage(f"{len(done)} of {len(cfg.seeds)} seed(s) done over {n_jobs} processes "
                  f"(seed {seed} last)", n)

    return seed_done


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
    """What ``nao-pointing reproduce`` prints: Table 1, the claims, the first seed's pointing."""
    seeds = result.summary["seeds"]
    return (
        f"Table 1, robot {result.summary['body']['robot']}, {len(seeds)} seed(s) "
        f"({seeds_text(tuple(seeds))}; test session)\n\n"
        + table1_markdown(result.table1) + "\n"
        + claims_markdown(result.claims) + "\n"
        + f"Seed {result.summary['pointing']['seed']}: "
        + pointing_text(result.summary["pointing"]) + "\n"
        + f"\nReport written to {result.out_dir}/README.md\n"
    )


__all__ = ["ReproduceConfig", "ReproduceResult", "body_summary", "claims_of", "presets_compared",
           "reproduce", "resolve_jobs", "run_seeds", "stdout_text", "versions"]
