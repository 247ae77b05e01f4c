"""The exploration comparison: strategies x seeds x bodies, one unit each, resumable.

A **unit** is one exploration run (:func:`babbling.explore.run.explore`) of
one body, one interest model (the strategy) and one seed, every other setting
shared (:class:`Comparison`). Units run on the sweep engine
(:func:`eval.sweep.engine.make_engine`: joblib here, Dask on a cluster); the
parent writes each one's arrays to ``DIR/units/<body>-<strategy>-seed<k>.npz``
as it comes back (atomically, :func:`eval.io.atomic_write`), so an interrupted
comparison resumes by skipping the files present. A unit's numbers come from
its body, its settings and its seed alone: the same whatever the engine or
the order. ``DIR/comparison.json`` holds the settings; another comparison
into the same folder is refused (:func:`check_folder`).
"""

from __future__ import annotations

import io
import json
import re
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from eval.errors import EvalFileError, EvalInputError
from eval.experiments.explore_defaults import (
    BUDGET,
    CHECKPOINTS,
    DEFAULT_STRATEGIES,
    N_EVAL_TARGETS,
    QUICK_BUDGET,
    QUICK_CHECKPOINTS,
    QUICK_N_EVAL_TARGETS,
    SENSORIMOTOR,
    STRATEGIES,
)
from eval.io import atomic_write, write_json

#: The settings file of a comparison folder, and its units' sub-folder.
SETTINGS_FILE, UNITS_DIR = "comparison.json", "units"
SETTINGS_FORMAT = "nao-pointing explore comparison"
_UNIT_FILE = re.compile(r"^(?P<body>[a-z0-9_]+)-(?P<strategy>[a-z_]+)-seed(?P<seed>\d+)\.npz$")


@dataclass(frozen=True)
class Comparison:
    """What a comparison runs: every (body, strategy, seed), with the same settings.

    Attributes
    ----------
    bodies, strategies : tuple of str
    seeds : tuple of int
    budget : int
        Motor executions per run.
    sensorimotor : str
    n_eval_targets, checkpoints : int
    """

    bodies: tuple[str, ...]
    strategies: tuple[str, ...]
    seeds: tuple[int, ...]
    budget: int = BUDGET
    sensorimotor: str = "nearest"
    n_eval_targets: int = N_EVAL_TARGETS
    checkpoints: int = CHECKPOINTS

    def units(self) -> list[Unit]:
        """Every unit, bodies then strategies then seeds."""
        return [Unit(b, s, k, self.config_fields(s)) for b in self.bodies
                for s in self.strategies for k in self.seeds]

    def config_fields(self, strategy: str) -> tuple:
        """The :class:`~babbling.explore.run.ExploreConfig` fields of ``strategy``'s runs."""
        return (("budget", self.budget), ("interest", strategy),
                ("sensorimotor", self.sensorimotor), ("checkpoints", self.checkpoints),
                ("n_eval_targets", self.n_eval_targets))

    def to_dict(self) -> dict:
        """Plain dict (for ``comparison.json``)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}


@dataclass(frozen=True)
class Unit:
    """One exploration run to do: a body, a strategy, a seed and the config's fields."""

    body: str
    strategy: str
    seed: int
    config: tuple

    @property
    def name(self) -> str:
        """The unit's file name in ``DIR/units``."""
        return f"{self.body}-{self.strategy}-seed{self.seed}.npz"


#: Copies of a run's per-attempt arrays alive at once: the loop's, the sensorimotor
#: model's samples, and the unit's file bytes while they are written.
RUN_COPIES = 3


def run_bytes(budget: int, n_arm: int, n_eval_targets: int, checkpoints: int) -> int:
    """Memory of one run's arrays, bytes (an estimate, for :func:`eval.bounds.check_memory`).

    Per attempt: the posture (``n_arm``), goal, camera and FK outcomes (3 each),
    error and detection, float64, :data:`RUN_COPIES` times; plus the reach
    errors, ``checkpoints x n_eval_targets``.
    """
    per_attempt = 8 * (int(n_arm) + 3 * 3 + 2)
    return RUN_COPIES * int(budget) * per_attempt + 8 * int(checkpoints) * int(n_eval_targets)


def _run_one(body_name: str, config_fields: dict, seed: int):
    """One exploration run (the only place that calls :func:`babbling.explore.run.explore`)."""
    from babbling.explore.run import ExploreConfig, explore
    from eval.experiments import explore_som  # noqa: F401  (registers som_hebbian)
    from nao_kin.bodies import get_body

    return explore(get_body(body_name), ExploreConfig(**config_fields), seed=seed)


def run_unit(unit: Unit) -> tuple[Unit, bytes]:
    """Run ``unit`` (in a worker); returns it with its file's bytes (:func:`unit_bytes`)."""
    return unit, unit_bytes(_run_one(unit.body, dict(unit.config), unit.seed))


def unit_bytes(run) -> bytes:
    """An exploration run as the bytes of an ``.npz`` file (its fields; regions flattened).

    The regions of every checkpoint become ``region_checkpoint`` (m,),
    ``region_low_m``, ``region_high_m`` (m, 3), ``region_interest`` (m,) and
    ``region_n_attempts`` (m,); the config goes in as JSON.
    """
    regions = [(k, r) for k, rs in enumerate(run.regions) for r in rs]
    arrays = {
        "executions": np.asarray(run.executions, dtype=np.int64),
        "reach_error_m": np.asarray(run.reach_error_m, dtype=np.float64),
        "coverage_voxels": np.asarray(run.coverage_voxels, dtype=np.int64),
        "eval_targets_m": np.asarray(run.eval_targets_m, dtype=np.float64),
        "q_rad": np.asarray(run.q_rad, dtype=np.float64),
        "goal_m": np.asarray(run.goal_m, dtype=np.float64),
        "detected": np.asarray(run.detected, dtype=bool),
        "outcome_m": np.asarray(run.outcome_m, dtype=np.float64),
        "outcome_fk_m": np.asarray(run.outcome_fk_m, dtype=np.float64),
        "error_m": np.asarray(run.error_m, dtype=np.float64),
        "region_checkpoint": np.array([k for k, _ in regions], dtype=np.int64),
        "region_low_m": np.array([r.low_m for _, r in regions], dtype=np.float64).reshape(-1, 3),
        "region_high_m": np.array([r.high_m for _, r in regions],
                                  dtype=np.float64).reshape(-1, 3),
        "region_interest": np.array([r.interest for _, r in regions], dtype=np.float64),
        "region_n_attempts": np.array([r.n_attempts for _, r in regions], dtype=np.int64),
        "meta_json": np.array(json.dumps({"body_name": run.body_name, "seed": int(run.seed),
                                          "config": run.config.to_dict()}, default=str)),
    }
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def load_unit(path: str | Path) -> dict:
    """The arrays of a unit file (:func:`unit_bytes`), ``meta`` decoded.

    Raises
    ------
    EvalFileError
        If the file cannot be read as a unit.
    """
    try:
        return _decode(path)
    except (OSError, ValueError, KeyError) as exc:
        raise EvalFileError(f"cannot read the exploration run {str(path)!r}: {exc}; delete it "
                            "to run it again") from exc


def _decode(source) -> dict:
    with np.load(source, allow_pickle=False) as f:
        out = {k: f[k] for k in f.files}
    out["meta"] = json.loads(str(out.pop("meta_json")))
    return out


def run_arrays(run) -> dict:
    """An exploration run as the arrays :func:`load_unit` would give for its file."""
    return _decode(io.BytesIO(unit_bytes(run)))


def check_folder(out: Path, comparison: Comparison, flag: str = "--out",
                 force: bool = False) -> None:
    """Refuse a folder holding another comparison (settings differ) or files not its own.

    Writes nothing. With ``force``, files not its own are accepted (and left
    as they are); another comparison never is.

    Raises
    ------
    EvalInputError
        Naming ``flag``, the settings that differ and what to do.
    """
    shown = f"{flag} {str(out)!r}"
    if not out.exists():
        return
    settings = out / SETTINGS_FILE
    if not settings.is_file():
        theirs = [p.name for p in out.iterdir() if not p.name.startswith((".", "_"))]
        if theirs and not force:
            raise EvalInputError(f"{shown} holds files of something else ({', '.join(theirs[:3])}"
                                 f"); choose another {flag}, or pass --force to use it anyway")
        return
    try:
        stored = json.loads(settings.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise EvalInputError(f"{shown}: cannot read its {SETTINGS_FILE} ({exc}); choose "
                             f"another {flag}") from exc
    if not isinstance(stored, dict) or stored.get("format") != SETTINGS_FORMAT:
        raise EvalInputError(f"{shown}: its {SETTINGS_FILE} is not an exploration "
                             f"comparison's; choose another {flag}")
    mine = comparison.to_dict()
    differ = [f"{k} {stored.get('comparison', {}).get(k)!r} there, {v!r} now"
              for k, v in mine.items() if stored.get("comparison", {}).get(k) != v]
    if differ:
        raise EvalInputError(f"{shown} holds a comparison run with other arguments "
                             f"({'; '.join(differ)}); rerun with its arguments to resume it, "
                             f"or choose another {flag}")


def done_units(out: Path) -> set[str]:
    """The unit files present in ``out/units`` (by name)."""
    folder = out / UNITS_DIR
    if not folder.is_dir():
        return set()
    return {p.name for p in folder.iterdir() if _UNIT_FILE.match(p.name) and p.is_file()}


def run_comparison(comparison: Comparison, out: str | Path, *, engine=None,
                   progress: bool = True, force: bool = False,
                   on_unit: Callable[[Unit], None] | None = None) -> tuple[int, int]:
    """Run the units of ``comparison`` not yet in ``out``, writing each as it finishes.

    Parameters
    ----------
    comparison : Comparison
    out : str or Path
        The folder (created if missing); checked by :func:`check_folder` first.
    engine : JoblibEngine or DaskEngine, optional
        Where the units run (default: this process).
    progress : bool
        A progress bar on stderr.
    force : bool
        Accept a folder holding files not its own (:func:`check_folder`).
    on_unit : callable, optional
        Called with each unit after its file is written.

    Returns
    -------
    (int, int)
        Units skipped (already there) and units run.
    """
    from eval.progress import Progress, status
    from eval.sweep.engine import JoblibEngine

    out = Path(out)
    check_folder(out, comparison, force=force)
    engine = JoblibEngine(1) if engine is None else engine
    try:
        (out / UNITS_DIR).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise EvalFileError(f"cannot create {str(out / UNITS_DIR)!r}: "
                            f"{exc.strerror or exc}") from exc
    write_json(out / SETTINGS_FILE, {"format": SETTINGS_FORMAT,
                                     "comparison": comparison.to_dict()})
    units = comparison.units()
    done = done_units(out)
    todo = [u for u in units if u.name not in done]
    status(f"explore: {len(units)} runs, {len(units) - len(todo)} already in {out}, "
           f"{len(todo)} to run ({engine.describe()})", enabled=progress)
    n_run = 0
    if todo:
        with engine, Progress(len(todo), "explore", enabled=progress) as bar:
            for unit, data in engine.map_unordered(run_unit, todo):
                atomic_write(out / UNITS_DIR / unit.name, lambda f, d=data: f.write(d))
                n_run += 1
                bar.update()
                if on_unit is not None:
                    on_unit(unit)
    return len(units) - len(todo), n_run


def load_comparison(comparison: Comparison, out: str | Path) -> dict:
    """Every unit's arrays: ``{(body, strategy, seed): load_unit(...)}``.

    Raises
    ------
    EvalInputError
        If a unit is missing (the comparison did not finish).
    """
    folder = Path(out) / UNITS_DIR
    missing = [u.name for u in comparison.units() if not (folder / u.name).is_file()]
    if missing:
        raise EvalInputError(f"{len(missing)} run(s) of the comparison are missing in "
                             f"{str(folder)!r} (e.g. {missing[0]}); run the command again")
    return {(u.body, u.strategy, u.seed): load_unit(folder / u.name)
            for u in comparison.units()}


__all__ = ["BUDGET", "CHECKPOINTS", "DEFAULT_STRATEGIES", "N_EVAL_TARGETS", "QUICK_BUDGET",
           "QUICK_CHECKPOINTS", "QUICK_N_EVAL_TARGETS", "SENSORIMOTOR", "STRATEGIES",
           "Comparison", "RUN_COPIES", "Unit", "check_folder", "done_units", "load_comparison",
           "load_unit", "run_arrays", "run_bytes", "run_comparison", "run_unit", "unit_bytes"]
