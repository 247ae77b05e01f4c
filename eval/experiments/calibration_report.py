"""``calibrate-observer``'s outputs: results.json, the preset file, figures and README.md."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from eval.experiments import calibration as cal
from eval.experiments import calibration_fit as cf

#: The preset file's name in the result folder (as the shipped one).
PRESET_NAME = "detector_calibrated.json"
_LABELS = {"distance_m": "distance (m)", "angle_deg": "viewing angle (deg)",
           "radius_px": "image radius from centre (px)", "speed_px_s": "image speed (px/s)"}


def _figures(result: dict, out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table = result["check"]["table"]
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.6), sharey=True)
    for ax, (name, rows) in zip(axes, table.items(), strict=True):
        mid = [0.5 * (r["low"] + r["high"]) for r in rows if r["n"]]
        ax.plot(mid, [r["detector"] for r in rows if r["n"]], "o-", color="C0",
                label="ArUco (rendered)")
        ax.plot(mid, [r["model"] for r in rows if r["n"]], "s--", color="C1",
                label="fitted fast model")
        ax.set_xlabel(_LABELS[name])
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("detection rate (held-out half)")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "detection.png", dpi=100)
    plt.close(fig)

    data, cam, obs = result["data"], result["camera"], result["observation"]
    test = cal.subset(data, np.arange(1, result["n_frames"], 2))
    found = test["found"]
    err_det = 1e3 * test["error_norm_m"][found]
    err_mod = 1e3 * cal.model_errors_m(test, obs, cam, result["seed"])
    dist = test["distance_m"][found]
    edges = cal.FACTORS["distance_m"]
    fig, ax = plt.subplots(figsize=(6, 4))
    for err, style, colour, label in ((err_det, "o-", "C0", "ArUco"),
                                      (err_mod, "s--", "C1", "fitted model")):
        for q, alpha in ((50, 1.0), (95, 0.45)):
            mids, vals = [], []
            for lo, hi in zip(edges[:-1], edges[1:], strict=True):
                m = (dist >= lo) & (dist <= hi)
                if m.sum() >= 5:
                    mids.append(0.5 * (lo + hi))
                    vals.append(np.percentile(err[m], q))
            ax.plot(mids, vals, style, color=colour, alpha=alpha,
                    label=f"{label}, {q}th percentile")
    ax.set_xlabel("distance (m)")
    ax.set_ylabel("position error (mm)")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "error.png", dpi=100)
    plt.close(fig)
    return ["detection.png", "error.png"]


def _fmt(x: object, digits: int = 3) -> str:
    return "-" if x is None else f"{x:.{digits}g}" if isinstance(x, float) else str(x)


def readme(result: dict, meta: dict) -> str:
    """The generated page: the sample, the fitted values, the check, the tables, the figures."""
    fit, chk, noise = result["fitted"], result["check"], result["noise_fit"]
    dfit = result["detection_fit"]
    lines = [
        "# Calibration of the fast observation model on ArUco", "",
        f"Command: `{meta['command']}` ({meta['wall_s']:.1f} s, {meta['n_jobs']} processes). "
        f"{result['n_frames']} stratified frames (docs/calibration.md), rendered and read by "
        f"ArUco; fitted on the {result['n_frames'] // 2 + result['n_frames'] % 2} even frames, "
        f"checked on the {result['n_frames'] // 2} odd ones.", "",
        "## Fitted ObservationConfig fields (preset `detector-calibrated`)", "",
        "| field | value |", "|---|---|"]
    for k, v in fit.items():
        shown = f"{v:.4g} ({math.degrees(v):.1f} deg)" if k == "max_view_angle_rad" else f"{v:.4g}"
        lines.append(f"| {k} | {shown} |")
    sm = dfit["smooth"]
    lines += [
        "", f"Smooth detection form (logistic fall-offs): angle 50 % at {sm['a0_deg']:.1f} deg "
        f"(width {sm['wa_deg']:.2f} deg), depth 50 % at {sm['d0_m']:.3f} m (width "
        f"{sm['wd_m']:.3f} m; depth fall-off inside the sample: {dfit['depth_falls_off']}); "
        f"blur scale at its bound (no speed effect): {dfit['blur_scale_at_bound']}; blur form "
        f"kept: {dfit['blur_form']} (log-likelihood in pixels "
        f"{dfit['blur_forms']['pixels']['log_likelihood']:.1f}, in marker sides "
        f"{dfit['blur_forms']['sides']['log_likelihood']:.1f}).", "",
        f"Noise: sigma from the depth errors {noise['sigma_depth_px']:.3f} px (the preset's "
        f"corner_noise_px), the corners' own residual sd {noise['sigma_corner_px']:.3f} px, "
        f"lateral factor {noise['lateral_noise_factor']:.3f}, median depth error (bias) "
        f"{noise['depth_bias_mm']:.2f} mm; outliers ({noise['outlier_rule']}): "
        f"{noise['n_outliers']} of {noise['n_detections']} detections.", "",
        "## Held-out check", "",
        f"Detection rate: ArUco {chk['observed_rate']:.4f}, fitted model "
        f"{chk['predicted_rate']:.4f} (tolerance {chk['overall_tol']:.3f}: "
        f"{'met' if chk['overall_ok'] else 'NOT met'}); bins of >= {chk['min_bin']} frames "
        f"within {chk['bin_tol']}: {'all' if chk['bins_ok'] else 'not all'} "
        f"({len(chk['bins_outside'])} outside).", "",
        "| error quantile | ArUco (mm) | fitted model (mm) |", "|---|---|---|"]
    for q, v in chk["error_mm_quantiles"].items():
        lines.append(f"| {q} | {_fmt(v['detector'])} | {_fmt(v['model'])} |")
    lines += ["", "![detection](detection.png)", "", "![error](error.png)", ""]
    for name, rows in chk["table"].items():
        lines += [f"### Detection vs {_LABELS[name]} (held-out)", "",
                  "| bin | n | ArUco | model |", "|---|---|---|---|"]
        lines += [f"| {r['low']:.3g}-{r['high']:.3g} | {r['n']} | {_fmt(r['detector'])} | "
                  f"{_fmt(r['model'])} |" for r in rows]
        lines.append("")
    for name, rows in result["noise_table"].items():
        lines += [f"### Noise vs {_LABELS[name]} (fit half, detections)", "",
                  "| bin | n | corner sd (px) | sigma from depth (px) | median error (mm) |",
                  "|---|---|---|---|---|"]
        lines += [f"| {r['low']:.3g}-{r['high']:.3g} | {r['n']} | {_fmt(r['sigma_corner_px'])} "
                  f"| {_fmt(r['sigma_depth_px'])} | {_fmt(r['median_error_mm'])} |"
                  for r in rows]
        lines.append("")
    lines += ["## Use", "", f"Copy `{PRESET_NAME}` over the package's "
              "`eval/experiments/detector_calibrated.json` (or keep the shipped one) and run "
              "e.g. `nao-pointing reproduce --preset detector-calibrated`.", ""]
    return "\n".join(lines)


def write_outputs(result: dict, out: Path, meta: dict) -> dict:
    """Write results.json, the preset file, the figures and README.md into ``out``.

    Returns
    -------
    dict
        ``results``, ``preset``, ``readme`` -> the paths written.
    """
    out = Path(out)
    body = cal.results_json(result) | {"meta": meta,
                                        "tolerances": {"overall": cal.OVERALL_TOL,
                                                       "bin": cal.BIN_TOL,
                                                       "min_bin": cal.MIN_BIN},
                                        "outlier_rule": {"min_m": cf.OUTLIER_MIN_M,
                                                         "sds": cf.OUTLIER_SDS}}
    (out / "results.json").write_text(json.dumps(body, indent=1), encoding="utf-8")
    preset = cal.preset_file(result, meta["command"])
    (out / PRESET_NAME).write_text(json.dumps(preset, indent=1), encoding="utf-8")
    _figures(result, out)
    (out / "README.md").write_text(readme(result, meta), encoding="utf-8")
    return {"results": out / "results.json", "preset": out / PRESET_NAME,
            "readme": out / "README.md"}


__all__ = ["PRESET_NAME", "readme", "write_outputs"]
