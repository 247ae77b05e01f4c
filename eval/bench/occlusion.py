"""Occlusion of the marker by the body: the compiled segment-primitive kernel against coal."""

from __future__ import annotations

import numpy as np

from eval.bench._core import BenchRow, best_time_s
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.occlusion import first_occluder
from nao_kin.occlusion.reference import segment_distances

NAME = "occlusion"
GOAL_RATE = 500_000
GOAL_RATIO = 50.0


def run(quick: bool = False) -> list[BenchRow]:
    """Time the line-of-sight test on random in-limit frames, ours beside coal's per-frame query."""
    nao = get_body(NAO)
    n, n_coal = (20_000, 500) if quick else (1_000_000, 5_000)
    rng = np.random.default_rng(0)
    q_arm = rng.uniform(nao.arm_lower, nao.arm_upper, (n, nao.n_arm))
    q_head = nao.look_at(nao.marker_position(q_arm))[0]
    first_occluder(nao, q_arm[:10], q_head[:10])  # compile / load the cache outside the timing
    t_ours = best_time_s(lambda: first_occluder(nao, q_arm, q_head), repeat=5)
    t_coal = best_time_s(lambda: segment_distances(nao, q_arm[:n_coal], q_head[:n_coal]),
                         repeat=1 if quick else 2)
    ours = first_occluder(nao, q_arm[:n_coal], q_head[:n_coal]) >= 0
    coal_says = (segment_distances(nao, q_arm[:n_coal], q_head[:n_coal]) <= 0).any(axis=1)
    return [BenchRow.with_rate_goal(
        name="marker occlusion", unit="frames", min_rate=GOAL_RATE, min_ratio=GOAL_RATIO,
        ours="FK of the primitives' points + segment-primitive kernel (numba), from postures",
        ours_per_s=n / t_ours,
        baseline="per-frame updateGeometryPlacements + coal.distance of a segment per object",
        baseline_per_s=n_coal / t_coal,
        extra={"n": n, "n_coal": n_coal, "agreement": float(np.mean(ours == coal_says)),
               "occluded_fraction": float(ours.mean())},
    )]
