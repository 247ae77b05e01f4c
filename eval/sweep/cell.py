"""Running one cell of a sweep, in whatever process the engine chose: babble, train, evaluate.

The worker builds what it needs itself (the body, the sessions) and
keeps it between cells: nothing but the :class:`~eval.sweep.grid.Cell` (plain values) goes
in and nothing but a dict of plain values comes out. The sessions are cached
per process (a few training sessions, every test session seen); the cache
changes the timings, never the numbers.

Seeds: the cell's seed gives three child seeds (numpy's SeedSequence), for
the training session, the test session and the models. The test session thus
depends on the seed, its strategy, the noise level and its length only: every
cell of the same seed is measured on the same targets, which the training
session (another stream) never saw.
"""

from __future__ import annotations

import functools
import os
import socket
import time
from datetime import datetime, timezone

import eval.experiments.paper as paper
from babbling import BabblingConfig, BabblingDataset, ObservationConfig, babble
from eval.errors import EvalError
from eval.experiments.metrics import METRICS, model_errors
from eval.experiments.training import child_seeds, train_pair
from eval.sweep.grid import Cell
from nao_kin.bodies import get_body
from nao_kin.body import Body
from nao_kin.files import package_version
from som import TrainingConfig
from som.readouts import MODEL_READOUTS


class CellError(EvalError):
    """A cell failed; the message names the cell and the original error."""


def worker_body(name: str) -> Body:
    """The body of a cell (built once per worker process by the registry, then shared)."""
    return get_body(name)


def _babble(robot: str, minutes: float, seed: int, strategy: str,
            noise_px: float) -> BabblingDataset:
    config = BabblingConfig(observation=ObservationConfig(corner_noise_px=noise_px))
    return babble(minutes, seed=seed, strategy=strategy, body=worker_body(robot),
                  config=config)


#: Training sessions: neighbouring cells (other maps, readouts, fractions) share one.
_train_session = functools.lru_cache(maxsize=2)(_babble)
#: Test sessions: one per (length, seed, strategy, noise), reused by every cell of the seed.
_test_session = functools.lru_cache(maxsize=16)(_babble)


def clear_caches() -> None:
    """Forget this process's cached sessions (e.g. between timed runs)."""
    _train_session.cache_clear()
    _test_session.cache_clear()


def cell_seeds(seed: int) -> tuple[int, int, int]:
    """``(training session, test session, models)`` seeds of a cell's seed."""
    s_train, s_test, s_model = child_seeds(seed, 3)
    return s_train, s_test, s_model


def run_cell(cell: Cell) -> dict:
    """Babble, train and evaluate one cell; the store's row.

    Parameters
    ----------
    cell : Cell

    Returns
    -------
    dict
        The cell's config (its fields and ``key``, ``sweep_version``,
        ``rows``, ``cols``, ``config_json``), the sizes (``n_train``,
        ``n_test``), each metric's ``_mean``, ``_sd`` and ``_n`` on the test
        session, the timings (``babble_s``, ``train_s``, ``eval_s``,
        ``cell_s``) and where and when it ran (``worker``,
        ``finished_utc``, ``package_version``); see ``docs/sweep.md``.

    Raises
    ------
    CellError
        If any step fails; the message names the cell.
    """
    try:
        return _run(cell)
    except Exception as exc:
        raise CellError(f"cell {cell.key[:12]} ({cell.label()}) failed: "
                        f"{type(exc).__name__}: {exc}") from exc


def _run(cell: Cell) -> dict:
    t0 = time.perf_counter()
    s_train, s_test, s_model = cell_seeds(cell.seed)
    body = worker_body(cell.robot)
    session = _train_session(cell.robot, cell.minutes, s_train, cell.strategy, cell.noise_px)
    train = session if cell.fraction == 1.0 else session.first_fraction(cell.fraction)
    test = _test_session(cell.robot, cell.test_minutes, s_test, cell.test_strategy,
                         cell.noise_px)
    X, Y, X_test = train.X, train.Y, test.X
    t1 = time.perf_counter()
    size = cell.size
    model = train_pair(X, Y, size, seed=s_model,
                       training=TrainingConfig(n_iterations=cell.iterations),
                       association_options={"readout": cell.readout})
    t2 = time.perf_counter()
    summaries = model_errors(body, model, X_test, frame=body.marker_frame).summaries()
    t3 = time.perf_counter()
    row = {"key": cell.key, **cell.to_dict(), "rows": size.rows, "cols": size.cols,
           "n_train": int(X.shape[0]), "n_test": int(X_test.shape[0])}
    for name in METRICS:
        s = summaries[name]
        row.update({f"{name}_mean": s.mean, f"{name}_sd": s.sd, f"{name}_n": s.n})
    row.update({
        "babble_s": t1 - t0, "train_s": t2 - t1, "eval_s": t3 - t2, "cell_s": t3 - t0,
        "worker": f"{socket.gethostname()}:{os.getpid()}",
        "finished_utc": datetime.now(timezone.utc),
        "package_version": package_version(),
        "config_json": cell.canonical_json(),
    })
    return row


def run_cells(cells: list[Cell]) -> list[dict]:
    """:func:`run_cell` of each cell, in order: one task for cells that share a session."""
    return [run_cell(cell) for cell in cells]


def session_key(cell: Cell) -> tuple:
    """What a cell's training session depends on: cells with equal keys share it."""
    return cell.robot, cell.seed, cell.strategy, cell.noise_px, cell.minutes


def warm_up() -> dict:
    """Build the model and load the compiled kernels in this process (before timing).

    Runs a tiny cell per readout (3x3 maps, a few seconds of babbling, 200 iterations),
    so that numba loads its on-disk cache (or compiles) now rather than in
    the first real cell.

    Returns
    -------
    dict
        ``{"pid": ..., "version": ...}`` of this process.
    """
    noise_px = ObservationConfig().corner_noise_px
    for readout in MODEL_READOUTS:
        run_cell(Cell(map="3x3", minutes=0.1, fraction=1.0, strategy=paper.STRATEGY,
                      readout=readout, noise_px=noise_px, seed=0, iterations=200,
                      test_minutes=0.1, test_strategy=paper.STRATEGY))
    return {"pid": os.getpid(), "version": package_version()}
