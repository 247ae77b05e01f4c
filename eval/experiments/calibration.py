"""Calibration of the fast observation model on the rendered observer (``calibrate-observer``).

A stratified sample of marker poses and speeds (:mod:`.calibration_sample`)
is rendered and read by ArUco; the fast model's parameters are fitted on the
even-indexed frames (:mod:`.calibration_fit`) and checked on the odd ones:
the detection rate the fitted model predicts against the detector's, overall
(within :func:`overall_tolerance`: :data:`OVERALL_TOL`, or three binomial
standard errors of the held-out half when that is wider, for small samples)
and per bin of each factor (bins of at least :data:`MIN_BIN` frames within
:data:`BIN_TOL`), and the error quantiles of
the detector beside the fitted model's (simulated on the same frames).

The fitted fields form the observation preset ``detector-calibrated``
(:func:`preset_file`, read by :func:`eval.experiments.presets.calibrated_preset`).
"""

from __future__ import annotations

import datetime
import math

import numpy as np

from eval.experiments import calibration_fit as cf
from eval.experiments.calibration_sample import run_sample

#: The held-out check's tolerances: overall detection rate, per bin, and a bin's least frames.
OVERALL_TOL = 0.03
BIN_TOL = 0.10
MIN_BIN = 50
#: Frames of the sample by default (and of the shipped preset file).
DEFAULT_FRAMES = 4000
#: The ObservationConfig fields the preset sets.
FITTED_FIELDS = ("corner_noise_px", "lateral_noise_factor", "max_view_angle_rad", "depth_max_m",
                 "dropout_base", "blur_scale_px", "blur_scale_sides", "outlier_rate",
                 "outlier_scale_m")
#: The preset file's format.
PRESET_VERSION = 1
#: The factors tabulated, with their bin edges and units.
FACTORS = {
    "distance_m": np.linspace(0.12, 0.60, 9),
    "angle_deg": np.linspace(0.0, 85.0, 11),
    "radius_px": np.linspace(0.0, 400.0, 9),
    "speed_px_s": np.linspace(0.0, 600.0, 7),
}
#: Error quantiles reported, %.
QUANTILES = (50, 90, 95, 99)


def factor_values(data: dict, name: str) -> np.ndarray:
    """The frames' value of a factor of :data:`FACTORS`, shape (n,)."""
    if name == "angle_deg":
        return np.degrees(data["angle_rad"])
    return data[name]


def subset(data: dict, idx: np.ndarray) -> dict:
    """The frames ``idx`` of every per-frame array."""
    n = data["found"].shape[0]
    return {k: (v[idx] if isinstance(v, np.ndarray) and v.shape[:1] == (n,) else v)
            for k, v in data.items()}


def detection_table(data: dict, p_model: np.ndarray) -> dict:
    """Detector vs model detection rate per bin of each factor.

    Returns
    -------
    dict
        factor -> list of ``{"low", "high", "n", "detector", "model"}``.
    """
    out = {}
    for name, edges in FACTORS.items():
        x = factor_values(data, name)
        rows = []
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            m = (x >= lo) & ((x < hi) | (hi == edges[-1]) & (x <= hi))
            n = int(m.sum())
            rows.append({"low": float(lo), "high": float(hi), "n": n,
                         "detector": float(data["found"][m].mean()) if n else None,
                         "model": float(p_model[m].mean()) if n else None})
        out[name] = rows
    return out


def noise_table(data: dict, obs, cam) -> dict:
    """Corner and depth-implied noise per bin of distance and of angle, detections only.

    Returns
    -------
    dict
        ``distance_m`` and ``angle_deg`` -> list of ``{"low", "high", "n",
        "sigma_corner_px", "sigma_depth_px", "median_error_mm"}``.
    """
    f, s = cam.f, obs.marker_side_m
    z = data["depth_m"]
    out = {}
    for name in ("distance_m", "angle_deg"):
        x, edges, rows = factor_values(data, name), FACTORS[name], []
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            m = data["found"] & (x >= lo) & (x <= hi)
            n = int(m.sum())
            rows.append({
                "low": float(lo), "high": float(hi), "n": n,
                "sigma_corner_px": cf.robust_sd(data["corner_residual_px"][m].ravel()) if n
                else None,
                "sigma_depth_px": cf.robust_sd(data["depth_error_m"][m] * f * s / z[m] ** 2)
                if n else None,
                "median_error_mm": float(1e3 * np.median(data["error_norm_m"][m])) if n
                else None})
        out[name] = rows
    return out


def model_errors_m(data: dict, obs, cam, seed: int) -> np.ndarray:
    """The fitted fast model's position error on the frames it detects where ArUco did, m, (k,).

    Drawn as the fast model does (depth and lateral normal noise, outliers
    uniform in the ball), from ``default_rng((seed, 2))``, on the frames the
    detector found (so that both are over the same poses).
    """
    rng = np.random.default_rng((seed, 2))
    d = subset(data, np.flatnonzero(data["found"]))
    p = d["T"][:, :3, 3]
    s_dep, s_lat = cf.model_sd_m(d, obs.corner_noise_px, obs.lateral_noise_factor, cam,
                                 obs.marker_side_m)
    k = p.shape[0]
    ez = s_dep * rng.standard_normal(k)
    err = p * (ez / p[:, 2])[:, None]
    err[:, :2] += s_lat[:, None] * rng.standard_normal((k, 2))
    out = rng.random(k) < obs.outlier_rate
    direction = rng.standard_normal((k, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    radius = obs.outlier_scale_m * rng.random(k) ** (1.0 / 3.0)
    err[out] = direction[out] * radius[out, None]
    return np.linalg.norm(err, axis=1)


def overall_tolerance(n: int, rate: float) -> float:
    """The held-out check's overall tolerance: OVERALL_TOL or 3 binomial SEs of ``n`` frames."""
    return max(OVERALL_TOL, 3.0 * math.sqrt(max(rate * (1.0 - rate), 1e-4) / max(n, 1)))


def held_out_check(data: dict, obs, cam, seed: int) -> dict:
    """Predicted vs observed detection on held-out frames, the tolerances, error quantiles."""
    p = cf.detect_probability(data, obs, cam)
    table = detection_table(data, p)
    bad = [{"factor": name, **row} for name, rows in table.items() for row in rows
           if row["n"] >= MIN_BIN and abs(row["detector"] - row["model"]) > BIN_TOL]
    observed, predicted = float(data["found"].mean()), float(p.mean())
    err_det = data["error_norm_m"][data["found"]]
    err_mod = model_errors_m(data, obs, cam, seed)
    q = {f"p{k}": (float(1e3 * np.percentile(err_det, k)) if err_det.size else None,
                   float(1e3 * np.percentile(err_mod, k)) if err_mod.size else None)
         for k in QUANTILES}
    tol = overall_tolerance(data["found"].shape[0], observed)
    return {"n": int(data["found"].shape[0]), "observed_rate": observed,
            "predicted_rate": predicted, "overall_tol": tol,
            "overall_ok": bool(abs(observed - predicted) <= tol),
            "bin_tol": BIN_TOL, "min_bin": MIN_BIN, "bins_outside": bad,
            "bins_ok": not bad, "table": table,
            "error_mm_quantiles": {k: {"detector": v[0], "model": v[1]} for k, v in q.items()},
            "log_likelihood": cf._loglik(data["found"], p)}


def calibrate(n_frames: int = DEFAULT_FRAMES, seed: int = 0, n_jobs: int = 1,
              progress=None) -> dict:
    """Sample, render, detect, fit on the even frames, check on the odd ones.

    Parameters
    ----------
    n_frames : int
        Frames of the sample (>= 2).
    seed : int
    n_jobs : int
        Processes; -1 every core (the result does not depend on it).
    progress : callable, optional
        ``progress(frames)`` as frames are done.

    Returns
    -------
    dict
        ``observation`` (the fitted :class:`babbling.ObservationConfig`),
        ``fitted`` (its :data:`FITTED_FIELDS`), ``detection_fit``,
        ``noise_fit``, ``noise_table``, ``train_table``, ``check`` (the
        held-out check), ``data`` (the per-frame arrays), ``n_frames``,
        ``seed``, ``camera``.
    """
    from babbling import ObservationConfig
    from eval.experiments.calibration_sample import nao_camera

    cam = nao_camera()
    data = run_sample(n_frames, seed, n_jobs, progress)
    train = subset(data, np.arange(0, n_frames, 2))
    test = subset(data, np.arange(1, n_frames, 2))
    obs, det_info = cf.fit_detection(train, ObservationConfig(), cam)
    obs, noise_info = cf.fit_noise(train, obs, cam)
    return {"observation": obs, "fitted": {k: float(getattr(obs, k)) for k in FITTED_FIELDS},
            "detection_fit": det_info, "noise_fit": noise_info,
            "noise_table": noise_table(train, obs, cam),
            "train_table": detection_table(train, cf.detect_probability(train, obs, cam)),
            "check": held_out_check(test, obs, cam, seed), "data": data,
            "n_frames": int(n_frames), "seed": int(seed), "camera": cam}


def preset_file(result: dict, command: str) -> dict:
    """The ``detector-calibrated`` preset file's content (version :data:`PRESET_VERSION`)."""
    from nao_kin.files import package_version

    fit, chk, noise = result["fitted"], result["check"], result["noise_fit"]
    why = (f"fitted by `{command}` on {result['n_frames'] // 2} rendered ArUco frames "
           f"(seed {result['seed']}; docs/calibration.md)")
    rationale = {
        "corner_noise_px": f"the sigma that reproduces ArUco's depth errors, {why}",
        "outlier_rate": f"share of detections with {noise['outlier_rule']}, {why}",
        "lateral_noise_factor": f"reproduces ArUco's lateral errors at that sigma, {why}",
        "max_view_angle_rad": f"50 % point of the detection's logistic fall-off, {why}",
        "depth_max_m": f"50 % point of the detection's fall-off with depth, {why}",
        "dropout_base": f"maximum likelihood of the found/missed frames, {why}",
        "blur_scale_px": f"maximum likelihood of the found/missed frames, {why}",
        "blur_scale_sides": f"maximum likelihood of the found/missed frames with the blur in "
                            f"marker sides, kept when likelier than in pixels (0: not), {why}",
        "outlier_scale_m": f"4/3 of the outliers' mean error (a uniform ball), {why}"}
    return {"version": PRESET_VERSION, "name": "detector-calibrated",
            "values": {"corner_noise_px": fit["corner_noise_px"],
                       "outlier_rate": fit["outlier_rate"]},
            "observation": {k: fit[k] for k in FITTED_FIELDS
                            if k not in ("corner_noise_px", "outlier_rate")},
            "rationale": rationale,
            "provenance": {
                "command": command, "seed": result["seed"], "n_frames": result["n_frames"],
                "split": "fit on even-indexed frames, checked on odd", "version":
                package_version(), "date": datetime.date.today().isoformat(),
                "check": {"observed_rate": chk["observed_rate"],
                          "predicted_rate": chk["predicted_rate"],
                          "overall_tol": chk["overall_tol"], "overall_ok": chk["overall_ok"],
                          "bins_ok": chk["bins_ok"],
                          "error_mm_quantiles": chk["error_mm_quantiles"]}}}


def results_json(result: dict) -> dict:
    """results.json's content: the fit, the check, the tables (no per-frame arrays)."""
    d = result["data"]
    return {"n_frames": result["n_frames"], "seed": result["seed"],
            "frames_found": int(d["found"].sum()), "fitted": result["fitted"],
            "fitted_deg": {"max_view_angle_deg": math.degrees(result["fitted"]
                                                              ["max_view_angle_rad"])},
            "detection_fit": result["detection_fit"], "noise_fit": result["noise_fit"],
            "noise_table": result["noise_table"], "train_table": result["train_table"],
            "check": result["check"]}


__all__ = ["BIN_TOL", "DEFAULT_FRAMES", "FACTORS", "FITTED_FIELDS", "MIN_BIN", "OVERALL_TOL",
           "PRESET_VERSION", "calibrate", "detection_table", "factor_values", "held_out_check",
           "model_errors_m", "noise_table", "overall_tolerance", "preset_file", "results_json",
           "subset"]
