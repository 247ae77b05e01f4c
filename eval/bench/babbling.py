"""Synthetic babbling: the vectorized + numba session against a per-frame Pinocchio pipeline."""

from __future__ import annotations

import numpy as np

import eval.experiments.paper as paper
from babbling.config import BabblingConfig
from babbling.observation import Observer
from babbling.reference import babble_frames_per_frame
from babbling.session import babble, draw_session, n_frames_for
from babbling.strategies import get_strategy
from eval.bench._core import BenchRow, best_time_s
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.body import Body

NAME = "babbling"
GOAL_RATE = 1_000_000
GOAL_RATIO = 10.0


def run(quick: bool = False, body: Body | None = None) -> list[BenchRow]:
    """Time a training session of the paper's length and the per-frame pipeline on its start.

    ``body`` is the babbling body (default the Nao, ``get_body("nao")``: the
    paper's robot; any body of :mod:`nao_kin.bodies` runs the same pipeline).

    Ours is everything :func:`babbling.babble` does: strategy, all random
    draws, arm kinematics, head tracking, camera gating and noise, and the
    dataset. The baseline gets the same commands and draws (made outside its
    timing) and runs kinematics, camera and head frame by frame with
    ``pinocchio.forwardKinematics`` + ``updateFramePlacement``; its output is
    checked against ours.
    """
    minutes, n_loop = (2.0, 300) if quick else (paper.TRAIN_MINUTES, 3_000)
    body = get_body(NAO) if body is None else body
    config = BabblingConfig().bind(body)
    strategy = get_strategy(paper.STRATEGY).bind(body)
    babble(0.1, seed=0, body=body)  # load the numba cache outside the timing
    t_ours = best_time_s(lambda: babble(minutes, seed=0, body=body), repeat=3 if quick else 7)
    dataset = babble(minutes, seed=0, body=body)
    n = n_frames_for(minutes, config.frame_rate_hz)
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, body)
    draws = draw_session(n, 0, strategy, config, observer, body).head(n_loop)
    frames_loop = None

    def loop() -> None:
        nonlocal frames_loop
        frames_loop = babble_frames_per_frame(draws, config, strategy.continuous, body)

    t_loop = best_time_s(loop, repeat=1 if quick else 2)
    ref = dataset.frames.take(slice(0, n_loop))
    same_status = bool(np.array_equal(ref.status, frames_loop.status))
    det = ref.detected
    max_diff = float(np.abs(ref.marker_est_m[det] - frames_loop.marker_est_m[det]).max())
    ours, base = n / t_ours, n_loop / t_loop
    return [BenchRow.with_rate_goal(
        name="babbling session", unit="frames", min_rate=GOAL_RATE, min_ratio=GOAL_RATIO,
        ours="vectorized FK + numba head-tracking loop", ours_per_s=ours,
        baseline="per-frame Pinocchio pipeline", baseline_per_s=base,
        extra={"body": body.name, "n_frames": n, "session_s": t_ours,
               "n_detections": dataset.n_detections,
               "detection_rate": dataset.detection_rate, "n_frames_baseline": n_loop,
               "same_status": same_status, "max_abs_diff_m": max_diff},
    )]
