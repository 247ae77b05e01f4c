"""The calibration's sample: stratified marker poses and speeds, each rendered and read by ArUco.

Each frame is one marker pose in the camera's optical frame and the pose one
frame period before (its image velocity). The four factors are stratified
jointly (a Latin hypercube: each factor's range cut into ``n`` equal strata,
one frame per stratum, the strata of the factors paired by independent
permutations):

- distance from the camera to the marker's centre, :data:`DISTANCE_M`;
- viewing angle between the marker's normal and the line of sight to the
  camera, :data:`ANGLE_DEG` (about a random axis across the line of sight,
  with a random roll about the normal);
- image position of the marker's centre: uniform over the whole image;
- image speed of the centre, :data:`SPEED_PX_S`, in a random direction: the
  previous pose is the current one moved, at the same depth, to where the
  centre was one frame period (:attr:`RenderConfig.frame_rate_hz`) before.

Every frame is rendered (:func:`babbling.render.render_marker`, region of
interest) and detected (:func:`babbling.render.detect`) with its own
generator, ``default_rng((seed, FRAME_STREAM, index))``: the result depends on
the seed and the frame's index only, not on how frames are shared among
worker processes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: The ranges sampled: distance (m), viewing angle (deg), image speed (px/s).
DISTANCE_M = (0.12, 0.60)
ANGLE_DEG = (0.0, 85.0)
SPEED_PX_S = (0.0, 600.0)
#: The generator streams: poses, then one per frame.
POSE_STREAM, FRAME_STREAM = 0, 1
#: Frames per task of the parallel run.
CHUNK = 250


@dataclass(frozen=True)
class Camera:
    """The Nao's bottom camera: intrinsics (px) and size, continuous pixel convention."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @property
    def K(self) -> np.ndarray:  # noqa: N802 (the camera matrix's usual name)
        """The camera matrix, shape (3, 3)."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def f(self) -> float:
        """Mean focal length, px (the fast model's ``f``)."""
        return 0.5 * (self.fx + self.fy)


def nao_camera() -> Camera:
    """The Nao's bottom camera at 640x480 (the body's camera)."""
    from nao_kin.bodies import get_body
    from nao_kin.bodies.registry import NAO

    cam = get_body(NAO).camera
    return Camera(float(cam.fx), float(cam.fy), float(cam.cx), float(cam.cy),
                  int(cam.width), int(cam.height))


#: Float64 values kept per frame: poses (2 x 16), factors (5), outcomes (3 + 2 x 8 + 2),
#: derived (4 + 3 + 3 + 2 + 8), masks; twice over for the halves and tables.
_FLOATS_PER_FRAME = 2 * (32 + 5 + 21 + 20 + 4)


def sample_bytes(n: int) -> int:
    """Memory of a sample of ``n`` frames and its fit, bytes (an estimate, for check_memory)."""
    return int(n) * _FLOATS_PER_FRAME * 8


def _strata(n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` values in [0, 1), one per stratum ``[k/n, (k+1)/n)``, in random order."""
    return rng.permutation((np.arange(n) + rng.random(n)) / n)


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation by ``angle`` (rad) about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * k @ k


def _ray(cam: Camera, u: float, v: float) -> np.ndarray:
    """The unit line of sight through pixel ``(u, v)`` (continuous convention)."""
    r = np.array([(u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0])
    return r / np.linalg.norm(r)


def sample_poses(n: int, seed: int, cam: Camera, frame_rate_hz: float) -> dict:
    """The stratified poses (module docstring).

    Parameters
    ----------
    n : int
        Frames.
    seed : int
    cam : Camera
    frame_rate_hz : float
        Frames per second (the previous pose is one period before).

    Returns
    -------
    dict
        ``T`` and ``T_prev`` (n, 4, 4): the marker frame in the optical frame
        now and one frame before; ``distance_m``, ``angle_rad``,
        ``speed_px_s`` (n,): the factors as sampled; ``uv_px`` (n, 2): the
        centre's image position.
    """
    rng = np.random.default_rng((seed, POSE_STREAM))
    dist = DISTANCE_M[0] + (DISTANCE_M[1] - DISTANCE_M[0]) * _strata(n, rng)
    angle = np.radians(ANGLE_DEG[0] + (ANGLE_DEG[1] - ANGLE_DEG[0]) * _strata(n, rng))
    uv = np.column_stack([cam.width * _strata(n, rng), cam.height * _strata(n, rng)])
    speed = SPEED_PX_S[0] + (SPEED_PX_S[1] - SPEED_PX_S[0]) * _strata(n, rng)
    tilt_dir, roll, move_dir = (rng.uniform(0.0, 2 * math.pi, n) for _ in range(3))
    T = np.tile(np.eye(4), (n, 1, 1))
    T_prev = T.copy()
    for i in range(n):
        ray = _ray(cam, *uv[i])
        p = dist[i] * ray
        # an axis across the line of sight: tilting the facing normal about it by the angle
        a = np.cross(ray, [1.0, 0.0, 0.0] if abs(ray[0]) < 0.9 else [0.0, 1.0, 0.0])
        a /= np.linalg.norm(a)
        across = _rotation(ray, tilt_dir[i]) @ a
        normal = _rotation(across, angle[i]) @ (-ray)
        x = np.cross([0.0, 1.0, 0.0], normal)
        x = x / np.linalg.norm(x) if np.linalg.norm(x) > 1e-9 else np.array([1.0, 0.0, 0.0])
        x = _rotation(normal, roll[i]) @ x
        T[i, :3, :3] = np.column_stack([x, np.cross(normal, x), normal])
        T[i, :3, 3] = p
        step = speed[i] / frame_rate_hz
        u0 = uv[i, 0] - step * math.cos(move_dir[i])
        v0 = uv[i, 1] - step * math.sin(move_dir[i])
        z = p[2]
        T_prev[i, :3, :3] = T[i, :3, :3]
        T_prev[i, :3, 3] = (z * (u0 - cam.cx) / cam.fx, z * (v0 - cam.cy) / cam.fy, z)
    return {"T": T, "T_prev": T_prev, "distance_m": dist, "angle_rad": angle,
            "speed_px_s": speed, "uv_px": uv}


def _detect_chunk(task: tuple) -> dict:
    """Render and detect frames ``first..first + len(T)`` (a worker's task)."""
    from babbling.render import DetectorConfig, MarkerSpec, detect, render_marker
    from babbling.render._cv import cv2

    cv2().setNumThreads(1)
    seed, first, T, T_prev, cam, render_cfg = task
    spec, dcfg, K = MarkerSpec(), DetectorConfig(), cam.K
    n = T.shape[0]
    out = {"found": np.zeros(n, bool), "p_cam_m": np.full((n, 3), np.nan),
           "corners_px": np.full((n, 4, 2), np.nan), "true_corners_px": np.full((n, 4, 2), np.nan),
           "reprojection_px": np.full(n, np.nan)}
    for k in range(n):
        rng = np.random.default_rng((seed, FRAME_STREAM, first + k))
        img = render_marker(K, cam.width, cam.height, T[k], T_prev[k], spec, render_cfg, rng)
        det = detect(img, K, spec, dcfg, (cam.width, cam.height))
        out["true_corners_px"][k] = img.corners_px
        if det.found:
            out["found"][k] = True
            out["p_cam_m"][k] = det.p_cam_m
            out["corners_px"][k] = det.corners_px
            out["reprojection_px"][k] = det.reprojection_px
    return out


def run_sample(n: int, seed: int, n_jobs: int = 1, progress=None) -> dict:
    """Sample ``n`` frames, render and detect each, and record factors and outcomes.

    Parameters
    ----------
    n : int
        Frames (>= 1).
    seed : int
    n_jobs : int
        Processes (:func:`eval.workers.share_tasks`); -1: every core. The
        result does not depend on it.
    progress : callable, optional
        ``progress(frames_done)`` after each chunk of frames.

    Returns
    -------
    dict of ndarray
        The poses (:func:`sample_poses`), the outcomes (``found`` (n,),
        ``p_cam_m`` (n, 3) NaN when missed, ``corners_px`` and
        ``true_corners_px`` (n, 4, 2), ``reprojection_px`` (n,)) and derived
        factors and errors (:func:`derived`).
    """
    import os

    from babbling.render import RenderConfig
    from eval.workers import share_tasks

    cam, render_cfg = nao_camera(), RenderConfig()
    poses = sample_poses(n, seed, cam, render_cfg.frame_rate_hz)
    tasks = [(seed, s, poses["T"][s:s + CHUNK], poses["T_prev"][s:s + CHUNK], cam, render_cfg)
             for s in range(0, n, CHUNK)]
    jobs = (os.cpu_count() or 1) if n_jobs == -1 else max(1, int(n_jobs))
    done = [0]

    def on_result(task: tuple, _result: dict) -> None:
        done[0] += task[2].shape[0]
        if progress is not None:
            progress(task[2].shape[0])

    parts = share_tasks(_detect_chunk, tasks, min(jobs, len(tasks)), on_result=on_result)
    data = dict(poses)
    for key in parts[0]:
        data[key] = np.concatenate([p[key] for p in parts])
    data.update(derived(data, cam))
    return data


def derived(data: dict, cam: Camera) -> dict:
    """Factors and errors of each frame, from the poses and outcomes.

    Returns
    -------
    dict of ndarray
        ``depth_m`` (n,): optical z; ``radius_px`` (n,): the centre's distance
        from the image centre; ``cos_view`` (n,); ``error_m`` (n, 3): estimate
        minus truth in the optical frame (NaN when missed); ``error_norm_m``,
        ``depth_error_m`` (the z component), ``lateral_error_m`` (n, 2): the
        x, y components less what the depth error moves them along the line
        of sight (``e_x - x e_z / z``: the fast model's lateral noise);
        ``corner_residual_px`` (n, 4, 2): detected minus true corners.
    """
    p = data["T"][:, :3, 3]
    z = p[:, 2]
    err = data["p_cam_m"] - p
    lateral = err[:, :2] - p[:, :2] * (err[:, 2] / z)[:, None]
    to_cam = -p / np.linalg.norm(p, axis=1)[:, None]
    cos_view = np.einsum("ij,ij->i", data["T"][:, :3, 2], to_cam)
    return {"depth_m": z,
            "radius_px": np.hypot(data["uv_px"][:, 0] - cam.cx, data["uv_px"][:, 1] - cam.cy),
            "cos_view": cos_view, "error_m": err, "error_norm_m": np.linalg.norm(err, axis=1),
            "depth_error_m": err[:, 2], "lateral_error_m": lateral,
            "corner_residual_px": data["corners_px"] - data["true_corners_px"]}


__all__ = ["ANGLE_DEG", "CHUNK", "DISTANCE_M", "SPEED_PX_S", "Camera", "derived", "nao_camera",
           "run_sample", "sample_bytes", "sample_poses"]
