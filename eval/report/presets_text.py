"""The report's "Two presets" section: this run's Table 1 beside the paper-fit's judgement.

Two presets name the settings the paper leaves unstated
(:mod:`eval.experiments.presets`): ``default``, the configs' defaults, and
``paper-fit``, fitted to Table 1's quantization error. The section puts the
run's quantization cells beside the fit's judged cells as
:data:`~eval.experiments.presets.PAPER_FIT_FILE` stores them (its means over
the judge seeds, their CIs, their deviations from the paper), and says what
the fitted values imply about the original experiment, computed from the
fitted values against the default's, as implications of the fit, not facts.
Nothing is typed in: every number comes from the run's cells or the file.
"""

from __future__ import annotations

from eval.report.names import is_paper_robot

#: How the implications name a field: (the original's, ours, its unit).
_NAMES = {
    "max_speed_rad_s": ("the original robot babbled at a joint speed limit of",
                        "our default babbles at", "rad/s"),
    "max_accel_rad_s2": ("the original robot accelerated its joints at up to",
                         "our default at", "rad/s²"),
    "learning_rate_end": ("its maps annealed their learning rate to", "ours anneal to", ""),
    "sigma_end": ("its maps annealed their neighbourhood spread to", "ours anneal to", "units"),
    "corner_noise_px": ("its marker corners were as noisy as", "ours", "px"),
    "outlier_rate": ("its share of gross detection outliers was", "ours", ""),
}


def _seeds(seeds: list) -> str:
    """``"0-9"`` for a run of consecutive seeds, else ``"0, 3, 5"``."""
    if not seeds:
        return "seeds not stored"
    s = sorted(seeds)
    if s == list(range(s[0], s[-1] + 1)) and len(s) > 2:
        return f"{s[0]}-{s[-1]}"
    return ", ".join(str(x) for x in s)


def _value(value: object, unit: str = "") -> str:
    text = f"{value:g}" if isinstance(value, float) else str(value)
    return f"{text} {unit}".strip()


def _ci(low: float | None, high: float | None) -> str:
    return "" if low is None or high is None else f" [{low:.1f}, {high:.1f}]"


def _deviation(mean: float, paper: float) -> str:
    return f"{100 * (mean / paper - 1):+.1f}%"


def implications(fit: dict, default: dict, rationale: dict) -> list[str]:
    """What the fitted values imply, one clause per field that differs from the default.

    Parameters
    ----------
    fit, default : dict
        Field name -> value (``Preset.values()``) of ``paper-fit`` and ``default``,
        the same fields in the same order.
    rationale : dict
        Field name -> why the default's value is what it is.
    """
    out = []
    for name in default:
        f, d = fit[name], default[name]
        if f == d:
            continue
        if name == "workspace_scale":
            out.append(f"its babbling joint ranges were {f:g} times ours about their centres "
                       f"(clipped to the joint limits; ours: the body's ranges): a "
                       f"{'wider' if f > d else 'narrower'} workspace than ours")
        elif name in _NAMES:
            theirs, ours, unit = _NAMES[name]
            text = f"{theirs} {_value(f, unit)} where {ours} {_value(d, unit)}"
            if name in ("max_speed_rad_s", "max_accel_rad_s2"):
                ratio = d / f
                text += (f" ({rationale[name]}): "
                         + (f"{ratio:.3g} times slower" if ratio > 1 else
                            f"{1 / ratio:.3g} times faster") + " than ours")
            elif d:
                text += f" ({f / d:.3g} times ours)"
            out.append(text)
        else:
            out.append(f"its {name} was {_value(f)} where ours is {_value(d)}")
    return out


def _judged_cells(judged: dict) -> dict:
    return {(c["map"], round(float(c["fraction"]), 9)): c for c in judged.get("cells", [])}


def _rows(cells: list, judged: dict, run_name: str) -> list[str]:
    """The run's quantization cells beside the fit's judged ones, the paper's figure first."""
    stored = _judged_cells(judged)
    n = max((c.seed_means["quantization_mm"].n for c in cells
             if c.seed_means.get("quantization_mm")), default=0)
    lines = [f"| map | share | paper (mm) | {run_name}: this run, {n} seed(s) (mm) | deviation "
             "| paper-fit: judged, paper_fit.json (mm) | deviation |",
             "|---|---|---|---|---|---|---|"]
    for c in cells:
        if c.sample != "first" or c.paper is None or not c.seed_means.get("quantization_mm"):
            continue
        s = c.seed_means["quantization_mm"]
        j = stored.get((c.map, round(float(c.fraction), 9)))
        ours = f"{s.mean:.1f}{_ci(s.ci_low, s.ci_high)}"
        theirs, dev = ("not stored", "") if j is None else (
            f"{j['mean']:.1f}{_ci(j.get('ci_low'), j.get('ci_high'))}",
            _deviation(j["mean"], j["paper"]))
        lines.append(f"| {c.map} | {100 * c.fraction:g}% | {c.paper[0]:.2f} | {ours} | "
                     f"{_deviation(s.mean, c.paper[0])} | {theirs} | {dev} |")
    return lines


def presets_section(cells: list, meta: dict) -> str:
    """The "Two presets" section as Markdown.

    Parameters
    ----------
    cells : list of eval.experiments.over_seeds.Table1Cell
        This run's Table 1 over seeds.
    meta : dict
        ``preset`` (this run's, ``Preset.to_dict()``), ``body`` (``robot``) and
        ``presets``: ``default`` and ``paper-fit`` as ``Preset.to_dict()``
        (paper-fit's ``provenance`` holds the fit's ``judged`` cells, its
        ``judge_seeds``, ``fit_seeds`` and ``grid``), or for an unusable fit
        file ``{"error": message}``.
    """
    run_name = meta["preset"]["name"]
    lines = ["## Two presets", "",
             "Two presets name the settings the paper leaves unstated "
             "([docs/sensitivity.md](../docs/sensitivity.md)): `default`, the configs' "
             "defaults, and `paper-fit`, fitted so that Table 1's quantization error matches "
             f"the paper's. This run used `{run_name}`."]
    default, fit = meta["presets"]["default"], meta["presets"]["paper-fit"]
    if "error" in fit:
        return "\n".join(lines + ["", f"The paper-fit values are not available "
                                  f"({fit['error']}), so there is nothing to set beside "
                                  "this run.", ""])
    prov = fit.get("provenance") or {}
    judged = prov.get("judged") or {}
    seeds = _seeds(prov.get("judge_seeds") or [])
    if not is_paper_robot(meta["body"]["robot"]):
        lines += ["", "The paper-fit preset was fitted against the paper's figures, the "
                  "Nao's; on this body there are none to set beside this run."]
    elif judged.get("cells"):
        rows = _rows(cells, judged, run_name)
        table = rows if len(rows) > 2 else [
            "This run has none of the paper's map sizes, so none of its cells to set beside "
            "the fit's."]
        lines += ["", f"Table 1's quantization cells, mean over seeds [95% CI], against the "
                  f"paper: this run beside the paper-fit preset's judgement as "
                  f"paper_fit.json stores it (seeds {seeds}, seeds the fit did not see), "
                  "deviation = mean / paper - 1.", "", *table]
        if run_name != "default":
            lines += ["", "The default preset's Table 1 over seeds is stored nowhere this page "
                      "can read, so it is not shown: `nao-pointing reproduce` (the default "
                      "preset) gives it."]
        verdict = "passes" if judged.get("passes") else "fails"
        lines += ["", f"The fit's judgement {verdict}: its largest deviation from the paper "
                  f"over the six cells is {100 * judged['max_abs_relative_error']:.1f}% on "
                  f"seeds {seeds}, against a tolerance of {100 * judged['tolerance']:.0f}%."]
    else:
        lines += ["", "paper_fit.json stores no judgement of the fit, so there is nothing "
                  "to set beside this run."]
    said = implications(fit["values"], default["values"], default["rationale"])
    if said:
        grid = ", ".join(f"`{k}`" for k in prov.get("grid", {}))
        lines += ["", "**What the fit implies.** If the fit's settings were the original "
                  "experiment's, " + "; ".join(said) + ". This is what the fit implies, not "
                  "what the original experiment was: the fit matched only Table 1's "
                  f"quantization means (on seeds {_seeds(prov.get('fit_seeds') or [])}"
                  f"), searching {grid or 'its grid'} with the other settings at ours, and "
                  "other settings might match as well."]
    return "\n".join(lines + [""])


__all__ = ["implications", "presets_section"]
