"""The Nao's hand forward kinematics: batched closed form against a per-sample Pinocchio loop."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from eval.bench._core import BenchRow, best_time_s
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.model import NaoModel

NAME = "fk"
GOAL_RATE = 10_000_000
GOAL_RATIO = 30.0


def pinocchio_loop(nao: NaoModel, q_full: np.ndarray) -> np.ndarray:
    """The obvious alternative: ``forwardKinematics`` + ``updateFramePlacement`` per sample."""
    model = nao.model
    data = model.createData()
    fid = model.getFrameId(nao.hand_frame)
    out = np.empty((len(q_full), 3))
    for i, q in enumerate(q_full):
        pin.forwardKinematics(model, data, q)
        out[i] = pin.updateFramePlacement(model, data, fid).translation
    return out


def run(quick: bool = False) -> list[BenchRow]:
    """Time hand FK for 1,000,000 random configurations (batched) and a loop subset."""
    nao = get_body(NAO)
    n, n_loop = (100_000, 2_000) if quick else (1_000_000, 20_000)
    q = np.random.default_rng(0).uniform(nao.arm_lower, nao.arm_upper, (n, nao.n_arm))
    q_full = nao.full_configuration(q[:n_loop])
    nao.hand_position(q[:10])  # compile / load the numba cache outside the timing
    t_ours = best_time_s(lambda: nao.hand_position(q), repeat=5)
    t_loop = best_time_s(lambda: pinocchio_loop(nao, q_full), repeat=2)
    max_diff = float(np.abs(nao.hand_position(q[:n_loop]) - pinocchio_loop(nao, q_full)).max())
    ours, base = n / t_ours, n_loop / t_loop
    return [BenchRow.with_rate_goal(
        name="hand FK", unit="samples", min_rate=GOAL_RATE, min_ratio=GOAL_RATIO,
        ours="batched closed form from the Pinocchio model (numba, 1 core)", ours_per_s=ours,
        baseline="per-sample Pinocchio forwardKinematics loop", baseline_per_s=base,
        extra={"n_batched": n, "n_loop": n_loop, "max_abs_diff_m": max_diff},
    )]
