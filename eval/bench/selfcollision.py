"""Self-collision: the fused guard against coal per posture, and what it costs babbling.

Three rows, each timed beside its alternative in the same run:

- the per-posture check (:meth:`babbling._selfcollision.PathGuard.postures_free`:
  FK of the shapes' points and the conservative distance bounds, numba)
  against coal's per-posture query on the same GeometryModel and pairs
  (``pin.computeDistances``, :mod:`nao_kin.selfcollision.reference`), with
  their agreement;
- :func:`babbling.babble` of the Nao with the arm-collision protection on,
  beside the same session with it off (the goal: >= 0.5 M frames/s);
- the same with occlusion on as well (:attr:`babbling.config.ObservationConfig.occlusion`),
  beside both off, where the configuration has it.

The sessions are timed alternately (on, off, on, ...), the best of each kept:
the machine's load changes both alike.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

import eval.experiments.paper as paper
from babbling._selfcollision import PathGuard
from babbling.config import BabblingConfig, ObservationConfig, SelfCollisionConfig
from babbling.session import babble, n_frames_for
from babbling.strategies import get_strategy
from eval.bench._core import BenchRow, best_time_s
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.selfcollision.reference import min_distance as coal_min_distance

NAME = "selfcollision"
#: Babbling with the protection (and occlusion) on, frames per second (issue 16).
GOAL_RATE = 500_000
#: The per-posture check against coal's.
GOAL_RATIO = 50.0


def _alternated(configs: dict[str, BabblingConfig], minutes: float, repeat: int,
                strategy: str) -> tuple[dict[str, float], dict[str, object]]:
    """Best wall-clock seconds of each config's session, timed in turn; and the datasets."""
    best = dict.fromkeys(configs, np.inf)
    datasets = {}
    for config in configs.values():  # load the numba caches outside the timing
        babble(0.1, seed=0, strategy=strategy, config=config)
    for _ in range(repeat):
        for name, config in configs.items():
            t0 = time.perf_counter()
            datasets[name] = babble(minutes, seed=0, strategy=strategy, config=config)
            best[name] = min(best[name], time.perf_counter() - t0)
    return best, datasets


def _posture_row(quick: bool) -> BenchRow:
    nao = get_body(NAO)
    sc = SelfCollisionConfig()
    guard = PathGuard(nao, sc.margin_m, sc.tolerance_m)
    n, n_coal = (10_000, 100) if quick else (1_000_000, 3_000)
    q = np.random.default_rng(0).uniform(nao.arm_lower, nao.arm_upper, (n, nao.n_arm))
    guard.postures_free(q[:10])  # compile / load the cache outside the timing
    t_ours = best_time_s(lambda: guard.postures_free(q), repeat=5)
    t_coal = best_time_s(lambda: coal_min_distance(nao, q[:n_coal], include_head=False),
                         repeat=1 if quick else 2)
    coal_free = coal_min_distance(nao, q[:n_coal], include_head=False) > sc.margin_m
    ours_free = guard.postures_free(q[:n_coal])
    return BenchRow.with_rate_goal(
        name="self-collision per posture", unit="postures", min_rate=GOAL_RATE,
        min_ratio=GOAL_RATIO,
        ours="fused FK + conservative primitive bounds (numba), arm vs body",
        ours_per_s=n / t_ours,
        baseline="per-posture pin.computeDistances (coal), same pairs",
        baseline_per_s=n_coal / t_coal,
        extra={"n": n, "n_coal": n_coal, "n_pairs": len(guard.pairs.pairs),
               "margin_m": sc.margin_m, "agreement": float(np.mean(ours_free == coal_free)),
               "missed_by_ours": int(np.sum(ours_free & ~coal_free)),
               "free_fraction": float(ours_free.mean())},
    )


def _session_row(name: str, ours: str, baseline: str, t_on: float, t_off: float, n: int,
                 extra: dict) -> BenchRow:
    on, off = n / t_on, n / t_off
    return BenchRow(
        name=name, unit="frames", ours=ours, ours_per_s=on, baseline=baseline,
        baseline_per_s=off, goal=f">= {GOAL_RATE:.0e}/s", goal_met=bool(on >= GOAL_RATE),
        extra={"n_frames": n, "cost_us_per_frame": 1e6 * (t_on - t_off) / n, **extra})


def run(quick: bool = False) -> list[BenchRow]:
    """The per-posture row, then the sessions' rows (see the module docstring)."""
    minutes, repeat = (0.5, 1) if quick else (paper.TRAIN_MINUTES, 5)
    strategy = paper.STRATEGY
    on_sc = SelfCollisionConfig(enabled=True)
    configs = {"off": BabblingConfig(), "self_collision": BabblingConfig(self_collision=on_sc)}
    occlusion = "occlusion" in {f.name for f in dataclasses.fields(ObservationConfig)}
    if occlusion:
        configs["both"] = BabblingConfig(observation=ObservationConfig(occlusion=True),
                                         self_collision=on_sc)
    nao = get_body(NAO)
    guard = PathGuard(nao, on_sc.margin_m, on_sc.tolerance_m)
    best, datasets = _alternated(configs, minutes, repeat, strategy)
    n = n_frames_for(minutes, BabblingConfig().frame_rate_hz)
    # the guard's own work on the session's path (the session's strategy draws)
    rng = np.random.default_rng(np.random.SeedSequence(0).spawn(3)[0])
    get_strategy(strategy).trajectory_free(n, BabblingConfig().frame_rate_hz, rng, nao, guard)
    sc_extra = {"minutes": minutes, "skipped_targets": datasets["self_collision"]
                .self_collision_skipped, "samples_per_frame": guard.n_samples / n,
                "samples_per_segment": guard.n_samples / max(guard.n_segments, 1)}
    rows = [_posture_row(quick), _session_row(
        "babbling, self-collision on", "babble() with the arm-collision protection",
        "babble(), protection off", best["self_collision"], best["off"], n, sc_extra)]
    if occlusion:
        rows.append(_session_row(
            "babbling, occlusion + self-collision", "babble() with both on",
            "babble(), both off", best["both"], best["off"], n,
            {"minutes": minutes, "detection_rate": datasets["both"].detection_rate,
             "detection_rate_off": datasets["off"].detection_rate}))
    rows[1] = dataclasses.replace(rows[1], notes=(
        f"the guard checks {sc_extra['samples_per_segment']:.1f} postures per straight "
        f"segment between targets (conservative advancement), {sc_extra['samples_per_frame']:.3f}"
        f" per frame over the drawn targets (whole blocks of them: more on short sessions); "
        f"the ratio < 1 is the protection's cost, {rows[1].extra['cost_us_per_frame']:.2f} "
        f"us/frame"))
    return rows
