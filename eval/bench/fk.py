"""The Nao's hand forward kinematics: batched closed form against a lean Pinocchio loop."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from eval.bench._core import BenchRow, best_time_s
from nao_kin._split import default_threads
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.body import Body

NAME = "fk"
GOAL_RATE = 10_000_000
GOAL_RATIO = 40.0


def arm_model(body: Body) -> pin.Model:
    """The body's model reduced to its arm joints (every other joint locked at 0)."""
    model = body.model
    keep = {model.getJointId(name) for name in body.arm_joints}
    locked = [j for j in range(1, model.njoints) if j not in keep]
    return pin.buildReducedModel(model, locked, pin.neutral(model))


def pinocchio_loop(model: pin.Model, frame: str, q: np.ndarray) -> np.ndarray:
    """The obvious alternative: ``forwardKinematics`` + one ``updateFramePlacement`` per sample.

    Parameters
    ----------
    model : pin.Model
        The reduced arm model (:func:`arm_model`), its ``nq`` the arm's joints in order.
    frame : str
    q : ndarray, shape (n, nq), rad

    Returns
    -------
    ndarray, shape (n, 3), m
    """
    data = model.createData()
    fid = model.getFrameId(frame)
    out = np.empty((len(q), 3))
    for i, qi in enumerate(q):
        pin.forwardKinematics(model, data, qi)
        out[i] = pin.updateFramePlacement(model, data, fid).translation
    return out


def run(quick: bool = False) -> list[BenchRow]:
    """Time hand FK for 1,000,000 random configurations (batched) and a loop subset."""
    nao = get_body(NAO)
    n, n_loop = (100_000, 2_000) if quick else (1_000_000, 20_000)
    q = np.random.default_rng(0).uniform(nao.arm_lower, nao.arm_upper, (n, nao.n_arm))
    model = arm_model(nao)
    arm_q = [model.joints[model.getJointId(name)].idx_q for name in nao.arm_joints]
    q_loop = np.ascontiguousarray(q[:n_loop][:, np.argsort(arm_q)])
    nao.hand_position(q[:10])  # compile / load the numba cache outside the timing
    t_ours = best_time_s(lambda: nao.hand_position(q), repeat=7)
    t_loop = best_time_s(lambda: pinocchio_loop(model, nao.hand_frame, q_loop), repeat=3)
    diff = nao.hand_position(q[:n_loop]) - pinocchio_loop(model, nao.hand_frame, q_loop)
    ours, base = n / t_ours, n_loop / t_loop
    threads = default_threads(n)
    return [BenchRow.with_rate_goal(
        name="hand FK", unit="samples", min_rate=GOAL_RATE, min_ratio=GOAL_RATIO,
        ours=f"batched closed form from the Pinocchio model (numba, {threads} thread(s))",
        ours_per_s=ours,
        baseline="per-sample Pinocchio loop, arm-only reduced model, forwardKinematics + "
                 "updateFramePlacement",
        baseline_per_s=base,
        extra={"n_batched": n, "n_loop": n_loop, "threads": threads,
               "max_abs_diff_m": float(np.abs(diff).max())},
    )]
