"""Babbling with occlusion on beside off: what the line-of-sight gate costs a session.

The issue's goal (>= 0.5 M frames/s for the Nao with occlusion and
self-collision on) is a session rate; this entry times :func:`babbling.babble`
with ``ObservationConfig.occlusion`` on and off, alternately in the same run,
and coal's per-frame query (:func:`nao_kin.occlusion.reference.segment_distances`)
on the session's own frames, the obvious alternative to the compiled gate.
"""

from __future__ import annotations

import numpy as np

import eval.experiments.paper as paper
from babbling import BabblingConfig, ObservationConfig, babble
from babbling.observation import FrameStatus
from eval.bench._core import BenchRow, best_time_s
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO
from nao_kin.occlusion.reference import segment_distances

NAME = "babbling-occlusion"
GOAL_RATE = 500_000
#: Frames that reach the occlusion gate (they passed the depth, image and angle gates).
_TESTED = (FrameStatus.DETECTED, FrameStatus.DROPOUT, FrameStatus.OCCLUDED, FrameStatus.OUTLIER)


def run(quick: bool = False) -> list[BenchRow]:
    """Time a Nao session of the paper's length with occlusion on and off, and coal per frame.

    ``ours`` is the session with occlusion on, ``baseline`` the same session
    with it off (ratio below 1: the share of the speed occlusion leaves);
    ``extra`` holds the gate's cost per frame and coal's per-frame query rate
    on the frames the gate tests, and the session's rate over coal's.
    """
    minutes, n_coal, repeat = (1.0, 200, 3) if quick else (paper.TRAIN_MINUTES, 3_000, 5)
    nao = get_body(NAO)
    on = BabblingConfig(observation=ObservationConfig(occlusion=True))
    babble(0.05, seed=0, body=nao, config=on)  # load the numba caches outside the timing
    babble(0.05, seed=0, body=nao)
    t_on, t_off = float("inf"), float("inf")
    for _ in range(repeat):  # alternate: the machine's load falls on both alike
        t_on = min(t_on, best_time_s(lambda: babble(minutes, seed=0, body=nao, config=on), 1))
        t_off = min(t_off, best_time_s(lambda: babble(minutes, seed=0, body=nao), 1))
    data = babble(minutes, seed=0, body=nao, config=on)
    f = data.frames
    n = f.status.shape[0]
    lag = data.config.arm_lag_frames
    q_true = f.arm_cmd_rad[np.maximum(np.arange(n) - lag, 0)]
    tested = np.flatnonzero(np.isin(f.status, _TESTED))[:n_coal]
    t_coal = best_time_s(lambda: segment_distances(nao, q_true[tested], f.head_true_rad[tested]),
                         1 if quick else 2)
    on_per_s, off_per_s, coal_per_s = n / t_on, n / t_off, len(tested) / t_coal
    cost_us = (t_on - t_off) / n * 1e6
    share = float(np.isin(f.status, _TESTED).mean())
    return [BenchRow(
        name="babbling with occlusion", unit="frames",
        ours="babble() with ObservationConfig.occlusion on (compiled gate in the loop)",
        ours_per_s=on_per_s,
        baseline="babble() with occlusion off", baseline_per_s=off_per_s,
        goal=f">= {GOAL_RATE:.0e}/s with occlusion on", goal_met=bool(on_per_s >= GOAL_RATE),
        extra={"body": nao.name, "n_frames": n, "off_per_s": off_per_s,
               "occlusion_cost_us_per_frame": cost_us, "tested_share": share,
               "occluded_share": float((f.status == FrameStatus.OCCLUDED).mean()),
               "coal_per_frame_per_s": coal_per_s, "n_coal": int(len(tested)),
               "session_over_coal": on_per_s / coal_per_s},
        notes=(f"occlusion costs {cost_us:.3f} us/frame ({share:.0%} of the frames reach the "
               f"gate); coal's per-frame query: {coal_per_s:,.0f} frames/s, the whole session "
               f"with occlusion on runs {on_per_s / coal_per_s:,.0f}x faster than coal's "
               f"query alone"),
    )]
