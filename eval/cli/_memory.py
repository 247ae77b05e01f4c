"""The memory checks of the commands: each estimate of :mod:`eval.bounds` named by its flags.

Every function raises :class:`eval.errors.EvalInputError` (one line, exit
status 2) through :func:`eval.bounds.check_memory` when the estimate passes
the soft bound without ``--force``, or the machine's memory.
"""

from __future__ import annotations

import zipfile
from collections.abc import Sequence
from pathlib import Path

from eval.bounds import check_memory, map_pair_bytes, session_bytes, workers_bytes


def _iterations_text(n_iterations: int, share: float) -> str:
    return f" with --iterations {n_iterations:,}" if share > 0.5 else ""


def pair_bytes(size, n_arm: int, n_iterations: int) -> int:
    """The :func:`eval.bounds.map_pair_bytes` of a ``som.MapSize`` pair, ``n_arm`` joints."""
    return map_pair_bytes(size.rows, size.cols, 3, n_arm, n_iterations)


def check_pair(size, n_arm: int, n_iterations: int, *, force: bool) -> None:
    """Refuse a ``--map`` (with ``--iterations``) pair past the bounds."""
    total = pair_bytes(size, n_arm, n_iterations)
    share = (total - pair_bytes(size, n_arm, 0)) / total
    check_memory(f"--map {size.label}{_iterations_text(n_iterations, share)}: a {size.label} "
                 "map pair", total, force=force)


def check_session(minutes: float, body, *, force: bool, flag: str = "--minutes") -> None:
    """Refuse a babbling session of ``minutes`` of ``body`` past the bounds."""
    n = session_bytes(minutes, len(body.arm_joints), len(body.head_joints))
    check_memory(f"{flag} {minutes:g}: a {minutes:g}-minute session of body {body.name}", n,
                 force=force)


def check_model_file(path: str, *, force: bool, flag: str = "--model") -> None:
    """Refuse a model file whose arrays (uncompressed) are past the bounds; no array is read."""
    try:
        with zipfile.ZipFile(Path(path)) as archive:
            n = sum(info.file_size for info in archive.infolist())
    except (OSError, zipfile.BadZipFile):
        return  # not an archive: the loader says what it is
    check_memory(f"{flag} {path!r}: loading its arrays", 2 * n, force=force)


def check_runs(what: str, per_seed_bytes: float, n_seeds: int | None, jobs: int | None, *,
               force: bool) -> None:
    """Refuse ``n_seeds`` runs (None: more than workers) on ``jobs`` workers past the bounds."""
    from eval.bounds import WORKER_BASE_BYTES

    total = workers_bytes(per_seed_bytes, n_seeds, jobs)
    at_once = round(total / (WORKER_BASE_BYTES + per_seed_bytes))
    check_memory(f"{what}: {at_once} worker process(es) at once (--jobs)", total, force=force)


def runs_bytes(sizes: Sequence, n_arm: int, n_iterations: int, sessions: Sequence[float],
               body) -> int:
    """One run's estimate: the ``sessions`` (minutes) of ``body`` and one pair of each size."""
    n_head = len(body.head_joints)
    return (sum(session_bytes(m, n_arm, n_head) for m in sessions)
            + sum(pair_bytes(s, n_arm, n_iterations) for s in sizes))


def check_memory_of_study(cfg, *, force: bool) -> None:
    """Refuse a study past the bounds: its four sessions, three pairs of the largest size
    (readouts, growth, from scratch) and the largest other body's session pair and pair."""
    from nao_kin.bodies import get_body

    body = get_body(cfg.robot)
    largest = max(cfg.maps, key=lambda m: m.rows * m.cols)
    n_arm = len(body.arm_joints)
    total = (2 * runs_bytes((), n_arm, 0, (cfg.train_minutes, cfg.test_minutes), body)
             + 3 * pair_bytes(largest, n_arm, cfg.n_iterations))
    others = [get_body(name) for name in cfg.bodies]
    total += max((runs_bytes((largest,), len(b.arm_joints), cfg.n_iterations,
                             (cfg.train_minutes, cfg.test_minutes), b) for b in others),
                 default=0)
    check_memory(f"--map {largest.label} --minutes {cfg.train_minutes:g}: the study", total,
                 force=force)


__all__ = ["check_memory_of_study", "check_model_file", "check_pair", "check_runs",
           "check_session", "pair_bytes",
           "runs_bytes"]
