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

import importlib.metadata
import os
import platform
import shlex
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

import eval.experiments.paper as paper
from babbling.person import PersonConfig
from eval.errors import EvalInputError
from eval.experiments.claims import RULES, counts, pointing_claims, table1_claims
from eval.experiments.over_seeds import aggregate, cells_csv, seeds_csv
from eval.experiments.pointing import arm_reach_m, person_for, person_scale, pointing_observation
from eval.experiments.presets import get_preset
from eval.experiments.robots import NAO, ik_label, robot_name
from eval.experiments.seed_run import DEFAULT_SEEDS, parse_seeds, run_seed, seeds_text
from eval.experiments.table1 import FIRST, row_label
from eval.experiments.training import map_sizes, size_labels
from eval.io import ResultFolder, write_json, write_text
from eval.progress import Progress
from eval.report import figures
from eval.report.page import render
from eval.report.pointing_page import pointing_figures
from eval.report.tables import claims_markdown, table1_markdown
from nao_kin.bodies import get_body
from nao_kin.files import package_version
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

    def __post_init__(self) -> None:
        object.__setattr__(self, "seeds", parse_seeds(self.seeds))
        if not isinstance(self.preset, str):
            raise EvalInputError(f"preset must be a preset's name, got {self.preset!r}")
        get_preset(self.preset)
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


def run_seeds(cfg: ReproduceConfig, *, jobs: int | None = None, on_seed=None) -> list:
    """Every seed of ``cfg`` run (:func:`run_seed`), in seed order, over ``jobs`` processes.

    joblib's loky processes, each resolving the body by its name; with one
    job everything runs in this process. Each seed's results depend on its
    seed only, so any ``jobs`` gives the same results. The first seed keeps
    its models and training positions (for the figures). ``on_seed`` is
    called with each seed as its results arrive (progress).
    """
    from joblib import Parallel, delayed

    n_jobs = resolve_jobs(jobs, len(cfg.seeds))
    first = cfg.seeds[0]
    tasks = (delayed(run_seed)(cfg, seed, seed == first) for seed in cfg.seeds)
    out = []
    for result in Parallel(n_jobs=n_jobs, backend="loky", return_as="generator")(tasks):
        out.append(result)
        if on_seed is not None:
            on_seed(result.seed)
    return out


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


def _figures(cfg: ReproduceConfig, body, results: list, cells: list, out: Path
             ) -> dict[str, str]:
    """Draw the figures: the first seed's lattices and trajectory; Table 1 over seeds."""
    first = results[0]
    full = max(cfg.fractions)
    figs = {**{f"lattice_{m.label}": f"fig_lattice_{m.label}.png" for m in cfg.maps},
            "trajectory": "fig_pointing_trajectory.png", "errors": "fig_errors.png",
            "table1": "fig_table1_seeds.png"}
    for m in cfg.maps:
        figures.lattice_figure(first.models[(m, full)], first.train_X,
                               out / figs[f"lattice_{m.label}"],
                               f"{m.label} input map over {body.name}'s training marker "
                               f"positions (seed {first.seed})")
    figures.trajectory_figure(first.pointing, out / figs["trajectory"])
    figs.update(pointing_figures(first.pointing, out))
    pooled = {row_label(c): np.concatenate([r.rows[k].errors.reach_mm for r in results])
              for k, c in enumerate(cells)}
    figures.errors_figure(pooled, out / figs["errors"], len(results))
    figures.table1_figure(cells, out / figs["table1"])
    return figs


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
    bar = Progress(len(cfg.seeds) + 1, f"reproduce, {len(cfg.seeds)} seed(s)", enabled=progress)
    with bar:
        results = run_seeds(cfg, jobs=n_jobs, on_seed=lambda _: bar.update())
        per_seed = [r.rows for r in results]
        cells = aggregate(per_seed)
        claims = claims_of(cfg, cells, results)
        with folder as out:
            figs, summary = _write(cfg, body, results, cells, claims, out)
        bar.update()
    return ReproduceResult(cells, results, claims, summary, Path(out_dir))


def _write(cfg: ReproduceConfig, body, results: list, cells: list, claims: list, out: Path
           ) -> tuple[dict, dict]:
    """Write the report's files into ``out``; the figures' names and summary.json's content."""
    first = results[0]
    per_seed = [r.rows for r in results]
    figs = _figures(cfg, body, results, cells, out)
    point_summary = {"seed": first.seed, **first.pointing.summary()}
    meta = {
        "seeds": list(cfg.seeds),
        "child_seeds": {str(r.seed): r.child_seeds for r in results},
        "config": cfg.to_dict(),
        "versions": versions(),
        "sessions": {str(r.seed): r.sessions for r in results},
        "body": body_summary(body, cfg),
        "unstated": paper.unstated(body, cfg.training, cfg.person,
                                   get_preset(cfg.preset)),
        "rules": asdict(RULES),
        "preset": get_preset(cfg.preset).to_dict(),
    }
    summary = {
        **meta,
        "claims": [c.to_dict() for c in claims],
        "claim_counts": counts(claims),
        "table1": [c.to_json() for c in cells],
        "table1_seeds": [{"seed": r.seed, **row.to_record()}
                         for r in results for row in r.rows],
        "pointing": point_summary,
        "pointing_seeds": [_pointing_brief(r) for r in results],
        "figures": figs,
    }
    write_text(out / "table1.csv", cells_csv(cells))
    write_text(out / "table1_seeds.csv", seeds_csv(list(cfg.seeds), per_seed))
    write_text(out / "table1.md", table1_markdown(cells))
    first.pointing.write_csv(out / "pointing.csv")
    write_json(out / "summary.json", summary)
    write_text(out / "README.md", render(cells, claims, point_summary, figs,
                                         {**meta, "presets": presets_compared()},
                                         cfg.command()))
    return figs, summary


def presets_compared() -> dict:
    """``default`` and ``paper-fit`` as :meth:`Preset.to_dict` (the page's "Two presets").

    An unusable fit file gives ``{"error": message}`` for ``paper-fit``.
    """
    try:
        fit = get_preset("paper-fit").to_dict()
    except EvalInputError as exc:
        fit = {"error": str(exc)}
    return {"default": get_preset("default").to_dict(), "paper-fit": fit}


def _pointing_brief(result) -> dict:
    """A seed's pointing experiment in brief: frames, detections, its t-test, its means."""
    s = result.pointing.summary()
    return {"seed": result.seed, "n_frames": s["n_frames"], "n_detected": s["n_detected"],
            "n_within_reach": s["n_within_reach"], "ttest": s["ttest"],
            "means": result.pointing_means}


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
