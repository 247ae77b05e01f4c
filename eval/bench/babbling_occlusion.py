"""Babbling with occlusion and self-collision on beside self-collision alone: the gate's cost.

The issue's goal (>= 0.5 M frames/s for the Nao with occlusion and
self-collision on) is a session rate; this entry times :func:`babbling.babble`
with ``ObservationConfig.occlusion`` and ``SelfCollisionConfig.enabled`` on,
beside self-collision alone, alternately in the same run: the arm's
trajectory is the same in both (occlusion changes what is seen, not where
the arm goes), so the difference is the occlusion gate. Self-collision on
keeps the marker tracked (0.94 of the frames detected in the paper's
seed-0 session): without it the head loses the marker after an early
occlusion and holds still (``on_lost="hold"``), the marker leaves the image
and few frames reach the gate, which made the per-frame cost look tiny. The
headline is therefore the cost per frame that reaches the gate (passed the
depth, image and angle gates), beside the share of such frames. Coal's
per-frame query (:func:`nao_kin.occlusion.reference.segment_distances`) on
the session's own gated frames is the obvious alternative to the compiled gate.
"""

from __future__ import annotations

import numpy as np

import eval.experiments.paper as paper
from babbling import BabblingConfig, ObservationConfig, SelfCollisionConfig, babble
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

    ``ours`` is the session with occlusion and self-collision on, ``baseline``
    the same session with self-collision alone (ratio below 1: the share of
    the speed occlusion leaves); ``extra`` holds the gate's cost per gated
    frame, the share of frames gated, the session rate with both off, and
    coal's per-frame query rate on the gated frames.
    """
    minutes, n_coal, repeat = (1.0, 200, 3) if quick else (paper.TRAIN_MINUTES, 3_000, 5)
    nao = get_body(NAO)
    sc = BabblingConfig(self_collision=SelfCollisionConfig(enabled=True))
    on = sc.replace(observation=ObservationConfig(occlusion=True))
    configs = {"on": on, "sc": sc, "off": BabblingConfig()}
    for config in configs.values():  # load the numba caches outside the timing
        babble(0.05, seed=0, body=nao, config=config)
    t = dict.fromkeys(configs, float("inf"))
    for _ in range(repeat):  # alternate: the machine's load falls on all alike
        for key, config in configs.items():
            t[key] = min(t[key], best_time_s(
                lambda c=config: babble(minutes, seed=0, body=nao, config=c), 1))
    data = babble(minutes, seed=0, body=nao, config=on)
    f = data.frames
    n = f.status.shape[0]
    gated = np.isin(f.status, _TESTED)
    n_gated = max(int(gated.sum()), 1)
    lag = data.config.arm_lag_frames
    q_true = f.arm_cmd_rad[np.maximum(np.arange(n) - lag, 0)]
    tested = np.flatnonzero(gated)[:n_coal]
    t_coal = best_time_s(lambda: segment_distances(nao, q_true[tested], f.head_true_rad[tested]),
                         1 if quick else 2)
    on_per_s, sc_per_s, coal_per_s = n / t["on"], n / t["sc"], len(tested) / t_coal
    cost_us = (t["on"] - t["sc"]) / n_gated * 1e6
    share = float(gated.mean())
    return [BenchRow(
        name="babbling with occlusion", unit="frames",
        ours="babble() with occlusion and self-collision on (compiled gate in the loop)",
        ours_per_s=on_per_s,
        baseline="babble() with self-collision alone (same arm trajectory)",
        baseline_per_s=sc_per_s,
        goal=f">= {GOAL_RATE:.0e}/s with occlusion on (and self-collision)",
        goal_met=bool(on_per_s >= GOAL_RATE),
        extra={"body": nao.name, "n_frames": n, "both_off_per_s": n / t["off"],
               "occlusion_cost_us_per_gated_frame": cost_us, "tested_share": share,
               "detected_share": float((f.status == FrameStatus.DETECTED).mean()),
               "occluded_share": float((f.status == FrameStatus.OCCLUDED).mean()),
               "coal_per_frame_per_s": coal_per_s, "n_coal": int(len(tested)),
               "session_over_coal": on_per_s / coal_per_s},
        notes=(f"occlusion costs {cost_us:.2f} us per frame reaching the gate ({share:.0%} of "
               f"the frames do: self-collision on keeps the marker tracked); both off: "
               f"{n / t['off']:,.0f} frames/s; coal's per-frame query: {coal_per_s:,.0f} "
               f"frames/s, the whole session runs {on_per_s / coal_per_s:,.0f}x faster than "
               f"coal's query alone"),
    )]
