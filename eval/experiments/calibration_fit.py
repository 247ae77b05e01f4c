"""The calibration's fit: the fast observation model's parameters from the detector's frames.

The fast model (:class:`babbling.ObservationConfig`, ``babbling/_tracking.py``)
detects a marker with probability

``p = [depth_min <= z <= depth_max] [in image] [facing >= cos max_view]
(1 - dropout_base) exp(-(speed exposure / blur_scale)^2)``

and places a detection with depth noise of sd ``z^2 sigma / (f s)`` and lateral
noise of sd ``c z sigma / f`` (``sigma`` = ``corner_noise_px``, ``c`` =
``lateral_noise_factor``, ``s`` the marker side), a share ``outlier_rate`` of
them anywhere in a ball of radius ``outlier_scale_m``. Fitted here:

- detection: ``max_view_angle_rad`` and ``depth_max_m`` at the 50 % points
  of a smooth (logistic) fall-off, then ``dropout_base`` and the blur scale
  under the fast model's own formula, the blur in pixels
  (``blur_scale_px``) or in marker sides (``blur_scale_sides``), whichever
  is the likelier, by maximum likelihood of the found / missed outcomes
  (:func:`fit_detection`), each
  probability clipped to ``[EPS, 1 - EPS]`` so that a hard gate's mistakes
  cost a finite amount;
- gross outliers: a detection whose error exceeds both
  :data:`OUTLIER_MIN_M` and :data:`OUTLIER_SDS` times the model's sd at its
  depth; ``outlier_rate`` their share of the detections, ``outlier_scale_m``
  4/3 of their mean error (a uniform ball's mean distance is 3/4 of its radius);
- noise: ``sigma`` from the depth errors, ``1.4826 MAD(e_z f s / z^2)`` over
  the detections that are not outliers (the depth error dominates the
  position error), ``c`` likewise from the lateral errors; the corners' own
  pixel residuals are reported beside (their sd), and both per distance and
  angle bin (:func:`noise_table`).
"""

from __future__ import annotations

import math

import numpy as np

#: Probability clip of the likelihood.
EPS = 1e-3
#: A gross outlier: error above this (m) and above OUTLIER_SDS model sds.
OUTLIER_MIN_M = 0.010
OUTLIER_SDS = 5.0
#: MAD to sd of a normal distribution.
MAD_SD = 1.4826


def robust_sd(x: np.ndarray) -> float:
    """``1.4826 * median |x - median x|`` of the finite values (NaN when none)."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return float("nan")
    return float(MAD_SD * np.median(np.abs(x - np.median(x))))


def gates(data: dict, obs, cam) -> dict:
    """The fast model's gates per frame: ``depth`` (in range), ``image``, ``facing`` (n,) bool."""
    z = data["depth_m"]
    u, v = data["uv_px"][:, 0], data["uv_px"][:, 1]
    m = obs.marker_side_m * math.sqrt(0.5) * cam.f / z + obs.margin_px
    image = (u >= m) & (u < cam.width - m) & (v >= m) & (v < cam.height - m)
    return {"depth": (z >= obs.depth_min_m) & (z <= obs.depth_max_m), "image": image,
            "facing": data["cos_view"] >= math.cos(obs.max_view_angle_rad)}


def detect_probability(data: dict, obs, cam) -> np.ndarray:
    """The fast model's detection probability of each frame, shape (n,)."""
    g = gates(data, obs, cam)
    blur = obs.blur_ratio(data["speed_px_s"] * obs.exposure_s, data["depth_m"], cam.f)
    p = (1.0 - obs.dropout_base) * np.exp(-blur * blur)
    return np.where(g["depth"] & g["image"] & g["facing"], p, 0.0)


def _loglik(found: np.ndarray, p: np.ndarray) -> float:
    p = np.clip(p, EPS, 1.0 - EPS)
    return float(np.sum(np.where(found, np.log(p), np.log1p(-p))))


def _sigmoid(x: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.tanh(0.5 * x))


def fit_detection(data: dict, obs, cam) -> tuple[object, dict]:
    """Fit the detection parameters on ``data`` (module docstring).

    Two steps, for each of the two blur forms (in pixels, ``blur_scale_px``;
    in marker sides, ``blur_scale_sides``); the likelier form is kept. First
    the smooth form: ``p = [image] (1 - b) exp(-(blur / s)^2) L((a0 - angle) /
    wa) L((d0 - z) / wd)``, ``L`` the logistic function, all six parameters by
    maximum likelihood; the fast model's hard gates go at its 50 % points,
    ``max_view_angle_rad = a0`` and ``depth_max_m = d0`` (kept at the default
    when ``d0`` lies beyond the sample's largest depth: no fall-off seen).
    Then ``dropout_base`` and the blur scale again, by maximum likelihood
    under the fast model's own formula with those gates.

    Returns
    -------
    ObservationConfig
        ``obs`` with the fitted ``max_view_angle_rad``, ``depth_max_m``,
        ``dropout_base``, and ``blur_scale_px`` or ``blur_scale_sides``
        (the likelier of the two blur forms, the other at its default).
    dict
        The kept form's smooth parameters (``a0_deg``, ``wa_deg``, ``d0_m``,
        ``wd_m``, its ``dropout_base`` and blur scale), the fast model's
        log-likelihood, both forms' log-likelihoods, whether depth fell off
        in the sample, and whether the blur scale reached its bound (no
        measurable speed effect).
    """
    forms = {form: _fit_form(data, obs, cam, form) for form in ("pixels", "sides")}
    kept = max(forms, key=lambda f: forms[f][1]["log_likelihood"])
    fitted, info = forms[kept]
    info["blur_form"] = kept
    info["blur_forms"] = {f: {"log_likelihood": forms[f][1]["log_likelihood"],
                              "blur_scale": forms[f][1]["blur_scale"]} for f in forms}
    return fitted, info


def _fit_form(data: dict, obs, cam, form: str) -> tuple[object, dict]:
    """:func:`fit_detection` with one blur form (``"pixels"`` or ``"sides"``)."""
    from scipy.optimize import minimize

    found = data["found"]
    z, angle = data["depth_m"], np.degrees(data["angle_rad"])
    image = gates(data, obs, cam)["image"] & (z >= obs.depth_min_m)
    blur0 = data["speed_px_s"] * obs.exposure_s
    if form == "sides":  # the blur in marker sides (the marker's side in the image, f s / z)
        blur0 = blur0 * z / (cam.f * obs.marker_side_m)
        lo_s, hi_s, s0 = 1e-3, 100.0, 0.1
    else:
        lo_s, hi_s, s0 = 0.3, 1000.0, obs.blur_scale_px

    def rest(b: float, s: float) -> np.ndarray:
        return np.where(image, (1.0 - b) * np.exp(-(blur0 / s) ** 2), 0.0)

    def smooth_nll(x: np.ndarray) -> float:
        b, s = float(_sigmoid(x[0])), math.exp(x[1])
        p = rest(b, s) * _sigmoid((x[2] - angle) / math.exp(x[3])) \
            * _sigmoid((x[4] - z) / math.exp(x[5]))
        return -_loglik(found, p)

    x0 = [math.log(obs.dropout_base / (1 - obs.dropout_base)), math.log(s0),
          math.degrees(obs.max_view_angle_rad), math.log(5.0), 0.8, math.log(0.05)]
    bounds = [(-9.0, 3.0), (math.log(lo_s), math.log(hi_s)), (20.0, 89.9),
              (math.log(0.2), math.log(30.0)), (0.12, 3.0), (math.log(0.005), math.log(1.0))]
    r = minimize(smooth_nll, x0, method="L-BFGS-B", bounds=bounds)
    a0, d0 = float(r.x[2]), float(r.x[4])
    falls_off = bool(d0 < float(z.max()))
    gated = obs.replace(max_view_angle_rad=math.radians(a0),
                        depth_max_m=d0 if falls_off else obs.depth_max_m)
    inside = image & gates(data, gated, cam)["depth"] & gates(data, gated, cam)["facing"]

    def nll(x: np.ndarray) -> float:
        return -_loglik(found, np.where(inside, rest(float(_sigmoid(x[0])), math.exp(x[1])),
                                        0.0))

    r2 = minimize(nll, r.x[:2], method="L-BFGS-B", bounds=bounds[:2])
    base, scale = float(_sigmoid(r2.x[0])), math.exp(r2.x[1])
    fitted = gated.replace(dropout_base=base, **(
        {"blur_scale_sides": scale} if form == "sides" else {"blur_scale_px": scale}))
    info = {"smooth": {"a0_deg": a0, "wa_deg": math.exp(r.x[3]), "d0_m": d0,
                       "wd_m": math.exp(r.x[5]), "dropout_base": float(_sigmoid(r.x[0])),
                       "blur_scale": math.exp(r.x[1]), "log_likelihood": -float(r.fun)},
            "log_likelihood": _loglik(found, detect_probability(data, fitted, cam)),
            "blur_scale": scale,
            "depth_falls_off": falls_off, "blur_scale_at_bound": bool(scale >= 0.99 * hi_s)}
    return fitted, info


def model_sd_m(data: dict, sigma_px: float, lateral_factor: float, cam, side_m: float) \
        -> tuple[np.ndarray, np.ndarray]:
    """The fast model's depth and lateral sd per frame, m, shapes (n,), (n,)."""
    z = data["depth_m"]
    return z * z * sigma_px / (cam.f * side_m), lateral_factor * z * sigma_px / cam.f


def fit_noise(data: dict, obs, cam) -> tuple[object, dict]:
    """Fit ``corner_noise_px``, ``lateral_noise_factor`` and the outliers on the detections.

    Returns
    -------
    ObservationConfig
        ``obs`` with the fitted noise and outlier fields.
    dict
        ``sigma_corner_px`` (the corners' residual sd), ``sigma_depth_px``,
        ``sigma_lateral_px``, ``depth_bias_mm`` (median depth error),
        ``n_detections``, ``n_outliers``, the outlier rule.
    """
    f, s = cam.f, obs.marker_side_m
    det = data["found"]
    z = data["depth_m"]

    def sigmas(keep: np.ndarray) -> tuple[float, float]:
        sd = robust_sd(data["depth_error_m"][keep] * f * s / z[keep] ** 2)
        lat = data["lateral_error_m"][keep] * (f / z[keep])[:, None]
        return sd, robust_sd(lat.ravel()) / sd

    sigma, c = sigmas(det)
    s_dep, s_lat = model_sd_m(data, sigma, c, cam, s)
    limit = np.maximum(OUTLIER_MIN_M, OUTLIER_SDS * np.sqrt(s_dep ** 2 + 2 * s_lat ** 2))
    outlier = det & (data["error_norm_m"] > limit)
    sigma, c = sigmas(det & ~outlier)
    n_det, n_out = int(det.sum()), int(outlier.sum())
    rate = n_out / n_det if n_det else 0.0
    scale = (4.0 / 3.0) * float(np.mean(data["error_norm_m"][outlier])) if n_out else None
    fitted = obs.replace(corner_noise_px=float(sigma), lateral_noise_factor=float(c),
                         outlier_rate=float(rate),
                         outlier_scale_m=float(scale) if scale else obs.outlier_scale_m)
    info = {"sigma_corner_px": robust_sd(data["corner_residual_px"][det & ~outlier].ravel()),
            "sigma_depth_px": float(sigma), "lateral_noise_factor": float(c),
            "depth_bias_mm": float(1e3 * np.median(data["depth_error_m"][det & ~outlier])),
            "n_detections": n_det, "n_outliers": n_out,
            "outlier_rule": f"error > max({1e3 * OUTLIER_MIN_M:g} mm, {OUTLIER_SDS:g} model sd)"}
    return fitted, info


__all__ = ["EPS", "MAD_SD", "OUTLIER_MIN_M", "OUTLIER_SDS",
           "detect_probability", "fit_detection", "fit_noise", "gates", "model_sd_m",
           "robust_sd"]
