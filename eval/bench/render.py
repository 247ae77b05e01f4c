"""The rendered observer's frames: region-of-interest render + ArUco beside the full frame."""

from __future__ import annotations

import os

import numpy as np

from eval.bench._core import BenchRow, best_time_s
from nao_kin.bodies import get_body
from nao_kin.bodies.registry import NAO

NAME = "render"
GOAL_RATE = 1_000


def _poses(n: int, rng: np.random.Generator) -> list[tuple[np.ndarray, np.ndarray]]:
    """Stratified marker poses: depth 0.15-0.5 m, viewing angle 0-70 deg, a little motion."""
    depth = 0.15 + 0.35 * (np.arange(n) + rng.random(n)) / n
    angle = np.radians(rng.permutation(np.linspace(0.0, 70.0, n)))
    out = []
    for d, a, ax in zip(depth, angle, rng.uniform(0, 2 * np.pi, n), strict=True):
        axis = np.array([np.cos(ax), np.sin(ax), 0.0])
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        R_tilt = np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K
        T = np.eye(4)
        T[:3, :3] = np.diag([1.0, -1.0, -1.0]) @ R_tilt
        T[:3, 3] = (rng.uniform(-0.3, 0.3) * d, rng.uniform(-0.2, 0.2) * d, d)
        prev = T.copy()
        prev[:3, 3] += rng.normal(0.0, 0.002, 3)
        out.append((T, prev))
    return out


def run(quick: bool = False) -> list[BenchRow]:
    """Time render + detect per frame, ROI (ours) beside the full frame, on the same frames."""
    from babbling.render import DetectorConfig, MarkerSpec, RenderConfig, detect, render_marker

    cam = get_body(NAO).camera
    K = np.array([[cam.fx, 0, cam.cx], [0, cam.fy, cam.cy], [0, 0, 1.0]])
    spec, cfg, dcfg = MarkerSpec(), RenderConfig(), DetectorConfig()
    n = 20 if quick else 300
    poses = _poses(n, np.random.default_rng(0))

    def frames(roi: bool) -> list:
        return [detect(render_marker(K, cam.width, cam.height, T, prev, spec, cfg,
                                     np.random.default_rng(i), roi=roi), K, spec, dcfg,
                       (cam.width, cam.height)) for i, (T, prev) in enumerate(poses)]

    frames(True)  # warm the tiles and OpenCV outside the timing
    t_roi = best_time_s(lambda: frames(True), repeat=1 if quick else 3)
    t_full = best_time_s(lambda: frames(False), repeat=1 if quick else 2)
    ours, full = frames(True), frames(False)
    err = 1e3 * np.array([np.linalg.norm(d.p_cam_m - T[:3, 3])
                          for d, (T, _) in zip(ours, poses, strict=True) if d.found])
    cores = min(2, os.cpu_count() or 1)
    rate = n / t_roi
    row = BenchRow(
        name="rendered frame + ArUco", unit="frames",
        ours="region of interest (marker box + margin), warp, noise, ArUco + IPPE",
        ours_per_s=rate, baseline="full 640x480 frame, same pipeline",
        baseline_per_s=n / t_full,
        goal=f">= {GOAL_RATE:,} frames/s on 2 cores", goal_met=bool(rate * cores >= GOAL_RATE),
        extra={"n": n, "ms_per_frame_roi": 1e3 * t_roi / n, "ms_per_frame_full": 1e3 * t_full / n,
               "found_roi": int(sum(d.found for d in ours)),
               "found_full": int(sum(d.found for d in full)),
               "agreement": float(np.mean([a.found == b.found
                                           for a, b in zip(ours, full, strict=True)])),
               "median_error_mm": float(np.median(err)) if err.size else float("nan"),
               "p95_error_mm": float(np.percentile(err, 95)) if err.size else float("nan"),
               "cores_counted": cores},
        notes=(f"render: goal evaluated as the single-core ROI rate ({rate:,.0f}/s) times "
               f"min(2, cores) = {cores}: the session loop is sequential, the babble loop "
               "parallelizes across sessions/samples with joblib."),
    )
    return [row]
