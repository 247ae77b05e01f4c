"""The sensitivity run's figures and page: which unstated setting moves which Table 1 cell.

Takes plain values (the summary rows of
:func:`eval.experiments.sensitivity.run_sensitivity` and a description of
each axis) and computes every statement it makes: for each axis, cell and
measure, the largest change of the cell's mean over the axis' range
(:func:`effects`) and whether the 95% confidence intervals at the range's two
ends overlap. It says nothing else.
"""

from __future__ import annotations

import math
from pathlib import Path

from eval.report.canvas import new_figure, save_figure
from eval.report.figures import MAP_COLORS

#: How the page names the measures.
MEASURE_NAMES = {"quantization_mm": "quantization (mm)", "reach_mm": "reach (mm)"}


def _cell(row: dict) -> str:
    return f"{row['map']} {row['fraction']:.0%}"


def _show(value: object) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    return f"{value:g}" if isinstance(value, (int, float)) else str(value)


def _categorical(values: list) -> bool:
    return any(isinstance(v, (bool, str)) for v in values)


def effects(rows: list[dict], measures: tuple[str, ...]) -> list[dict]:
    """Per axis, cell and measure: the range of the cell's means and the ends' CIs.

    Parameters
    ----------
    rows : list of dict
        One per axis value and cell (``axis``, ``value``, ``map``,
        ``fraction`` and ``<measure>_mean``, ``_ci_low``, ``_ci_high``), values
        in increasing order within an axis.
    measures : tuple of str

    Returns
    -------
    list of dict
        ``axis``, ``cell``, ``measure``, ``change`` (largest minus smallest
        mean over the values, mm), ``at_min`` and ``at_max`` (the values
        where the smallest and largest means are), ``first``/``last``
        (the means at the range's ends) and ``ends_overlap`` (whether their
        CIs overlap; None when a CI is undefined).
    """
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["axis"], _cell(r)), []).append(r)
    out = []
    for (axis, cell), group in groups.items():
        for m in measures:
            means = [g[f"{m}_mean"] for g in group]
            lo, hi = min(range(len(means)), key=means.__getitem__), max(
                range(len(means)), key=means.__getitem__)
            a, b = group[0], group[-1]
            ci = [a[f"{m}_ci_low"], a[f"{m}_ci_high"], b[f"{m}_ci_low"], b[f"{m}_ci_high"]]
            overlap = None if any(math.isnan(v) for v in ci) else (
                ci[0] <= ci[3] and ci[2] <= ci[1])
            out.append({"axis": axis, "cell": cell, "measure": m,
                        "change": means[hi] - means[lo], "at_min": group[lo]["value"],
                        "at_max": group[hi]["value"], "first": means[0], "last": means[-1],
                        "ends_overlap": overlap})
    return out


def axis_figure(rows: list[dict], axis: dict, measures: tuple[str, ...], path: Path) -> Path:
    """One axis: each cell's mean over seeds with its 95% CI, a panel per measure."""
    fig = new_figure((5.2 * len(measures), 4.0))
    panels = fig.subplots(1, len(measures), squeeze=False)
    mine = [r for r in rows if r["axis"] == axis["name"]]
    values = list(dict.fromkeys(r["value"] for r in mine))
    switch = _categorical(values)
    maps = list(dict.fromkeys(r["map"] for r in mine))
    fractions = list(dict.fromkeys(r["fraction"] for r in mine))
    styles = ("-", "--", ":", "-.")
    for ax, m in zip(panels[0], measures, strict=True):
        for i, size in enumerate(maps):
            for j, fraction in enumerate(fractions):
                cell = [r for r in mine if r["map"] == size and r["fraction"] == fraction]
                x = [values.index(r["value"]) if switch else r["value"] for r in cell]
                y = [r[f"{m}_mean"] for r in cell]
                err = [[r[f"{m}_mean"] - r[f"{m}_ci_low"] for r in cell],
                       [r[f"{m}_ci_high"] - r[f"{m}_mean"] for r in cell]]
                ax.errorbar(x, y, yerr=err, color=MAP_COLORS[i % len(MAP_COLORS)],
                            linestyle=styles[j % len(styles)], marker="o", capsize=3,
                            label=f"{size} {fraction:.0%}")
        if switch:
            ax.set_xticks(range(len(values)), [_show(v) for v in values])
        elif axis.get("log"):
            ax.set_xscale("log")
        ax.axvline(values.index(axis["base"]) if switch else axis["base"],
                   color="grey", linewidth=0.8, linestyle=":")
        ax.set_xlabel(f"{axis['name']} ({axis['unit']})" if axis["unit"] else axis["name"])
        ax.set_ylabel(f"{MEASURE_NAMES.get(m, m)}, mean over seeds, 95% CI")
        ax.grid(alpha=0.3)
    panels[0][0].legend(fontsize=8)
    fig.suptitle(f"Table 1 cells as {axis['name']} varies (dotted: the base preset's value)")
    return save_figure(fig, path)


def render(rows: list[dict], axes: list[dict], measures: tuple[str, ...], meta: dict,
           figures: dict[str, str]) -> str:
    """The page (Markdown).

    Parameters
    ----------
    rows : list of dict
        As :func:`effects` takes them.
    axes : list of dict
        ``name``, ``field``, ``values``, ``base`` (the base preset's value), ``unit``,
        ``why`` of each axis run.
    measures : tuple of str
    meta : dict
        ``seeds``, ``protocol`` (dict), ``preset`` (the base's name), ``command``,
        ``wall_s``, ``n_jobs``.
    figures : dict
        Axis name -> figure file name.
    """
    seeds = meta["seeds"]
    lines = ["# Table 1's sensitivity to the settings the paper leaves unstated", "",
             f"Each setting varied alone, the others at the `{meta['preset']}` preset; "
             f"Table 1's cells "
             f"on seeds {', '.join(map(str, seeds))} ({len(seeds)} seeds); every figure is the "
             "mean over seeds of the per-seed mean over the test session's targets, with its "
             "95% confidence interval (Student's t over seeds).", "",
             f"Command: `{meta['command']}`; protocol: {meta['protocol']}; "
             f"{meta['wall_s']:.0f} s wall time with {meta['n_jobs']} worker process(es).",
             "", "## The axes", "", f"| axis | field | values | {meta['preset']} | why |",
             "| --- | --- | --- | --- | --- |"]
    for a in axes:
        values = ", ".join(_show(v) for v in a["values"])
        unit = f" {a['unit']}" if a["unit"] else ""
        lines.append(f"| {a['name']} | `{a['field']}` | {values}{unit} | {_show(a['base'])} "
                     f"| {a['why']} |")
    lines += ["", "## Which setting moves which cell", "",
              "Change: the largest minus the smallest of the cell's means over the axis' "
              "values (mm). Ends: whether the 95% CIs at the range's first and last value "
              "overlap (\"no\": they are apart).", ""]
    found = effects(rows, measures)
    for m in measures:
        lines += [f"### {MEASURE_NAMES.get(m, m)}", ""]
        cells = list(dict.fromkeys(e["cell"] for e in found))
        lines.append("| axis | " + " | ".join(cells) + " |")
        lines.append("| --- |" + " --- |" * len(cells))
        for a in axes:
            entries = {e["cell"]: e for e in found if e["axis"] == a["name"] and e["measure"] == m}
            lines.append(f"| {a['name']} | " + " | ".join(_effect(entries[c]) for c in cells)
                         + " |")
        lines.append("")
    lines += ["Each cell: change (value of the smallest mean -> value of the largest); ends "
              "overlap yes/no.", "", "## Figures", ""]
    for a in axes:
        lines += [f"![{a['name']}]({figures[a['name']]})", ""]
    lines += ["## Files", "", "- `sensitivity.csv`: one row per axis value and cell (means "
              "and CIs over seeds);", "- `sensitivity_seeds.csv`: one row per axis value, "
              "cell and seed;", "- `sensitivity.json`: the run's settings and the changes "
              "above;", "- `fig_sensitivity_<axis>.png`: one figure per axis.", ""]
    return "\n".join(lines)


def _effect(e: dict) -> str:
    overlap = {True: "yes", False: "**no**", None: "n/a"}[e["ends_overlap"]]
    if e["change"] == 0:
        return f"0 (all equal); {overlap}"
    return f"{e['change']:.1f} ({_show(e['at_min'])} -> {_show(e['at_max'])}); {overlap}"


def fit_markdown(result: dict) -> str:
    """The paper-fit page (Markdown) of :func:`eval.experiments.paper_fit.fit_paper`'s result."""
    prov = result["provenance"]
    judged = prov["judged"]
    values = ", ".join(f"`{k}` = {_show(v)}" for k, v in result["values"].items())
    seeds = prov["judge_seeds"]
    lines = ["# The paper-fit preset", "",
             f"Fitted values: {values}. Procedure: {prov['procedure']}; "
             f"objective: {prov['objective']}; "
             f"fit seeds {prov['fit_seeds'][0]}-{prov['fit_seeds'][-1]}, "
             f"{len(prov['points'])} grid points; best objective "
             f"{prov['best']['max_abs_relative_error']:.1%}.", "",
             f"Judged on seeds {seeds[0]}-{seeds[-1]} ({len(seeds)} seeds): the largest "
             f"deviation from the paper is {judged['max_abs_relative_error']:.1%}; every cell "
             f"within {judged['tolerance']:.0%}: {'yes' if judged['passes'] else 'no'}.", "",
             "| cell | paper (mm) | mean over seeds (mm) | 95% CI | relative error | within |",
             "| --- | --- | --- | --- | --- | --- |"]
    for c in judged["cells"]:
        lines.append(f"| {c['map']} {c['fraction']:.0%} | {c['paper']:.2f} | {c['mean']:.2f} | "
                     f"[{c['ci_low']:.2f}, {c['ci_high']:.2f}] | {c['relative_error']:+.1%} | "
                     f"{'yes' if c['within'] else 'no'} |")
    return "\n".join(lines) + "\n"


#: How the page names the pointing measures.
POINTING_NAMES = {
    "winner_5x5_mm": "winner reading, 5x5 (mm)", "winner_15x15_mm": "winner reading, 15x15 (mm)",
    "posture_5x5_mm": "posture reading, 5x5 (mm)",
    "posture_15x15_mm": "posture reading, 15x15 (mm)",
    "within_reach_share": "share of detected frames within reach (IK)",
    "within_arm_reach_share": "share of logged frames within the arm's length",
    "t_winner": "paired t, winner reading", "t_posture": "paired t, posture reading"}


def _overlap(a: dict, b: dict) -> bool | None:
    ci = [a["ci_low"], a["ci_high"], b["ci_low"], b["ci_high"]]
    return None if any(math.isnan(v) for v in ci) else (ci[0] <= ci[3] and ci[2] <= ci[1])


def pointing_effects(rows: list[dict], axis: str) -> list[dict]:
    """Per pointing measure of ``axis``: its means at the range's ends, the change, the CIs.

    ``rows`` as :func:`eval.experiments.sensitivity_pointing.summarize_pointing`
    gives them (values increasing). Returns ``measure``, ``first``, ``last``
    (the means at the first and last value), ``change`` (last minus first),
    ``spread`` (largest minus smallest mean over the values) and
    ``ends_overlap`` (None when a CI is undefined).
    """
    out = []
    for m in POINTING_NAMES:
        group = [r for r in rows if r["axis"] == axis and r["measure"] == m]
        if not group:
            continue
        means = [g["mean"] for g in group]
        out.append({"measure": m, "first": means[0], "last": means[-1],
                    "change": means[-1] - means[0], "spread": max(means) - min(means),
                    "ends_overlap": _overlap(group[0], group[-1])})
    return out


def pointing_figure(rows: list[dict], axis: str, unit: str, path: Path) -> Path:
    """One pointing axis: the errors (both readings, both maps) and the shares, 95% CIs."""
    fig = new_figure((10.4, 4.0))
    left, right = fig.subplots(1, 2)
    mine = [r for r in rows if r["axis"] == axis]
    for panel, measures in ((left, [m for m in POINTING_NAMES if m.endswith("_mm")]),
                            (right, [m for m in POINTING_NAMES if m.endswith("_share")])):
        for k, m in enumerate(measures):
            group = [r for r in mine if r["measure"] == m]
            err = [[r["mean"] - r["ci_low"] for r in group], [r["ci_high"] - r["mean"]
                                                             for r in group]]
            panel.errorbar([r["value"] for r in group], [r["mean"] for r in group], yerr=err,
                           color=MAP_COLORS[k % len(MAP_COLORS)], marker="o", capsize=3,
                           linestyle="-" if "posture" in m or "within_reach" in m else "--",
                           label=POINTING_NAMES[m])
        panel.axvline(1.0, color="grey", linewidth=0.8, linestyle=":")
        panel.set_xlabel(f"{axis} ({unit})")
        panel.grid(alpha=0.3)
        panel.legend(fontsize=7)
    left.set_ylabel("mean error over detected frames, mean over seeds, 95% CI")
    right.set_ylabel("share, mean over seeds, 95% CI")
    fig.suptitle(f"The pointing experiment as {axis} varies (dotted: the default range)")
    return save_figure(fig, path)


def pointing_section(rows: list[dict], axis: dict, figure: str, n_detected: int) -> str:
    """The page's section on one pointing axis (Markdown), every number from ``rows``."""
    found = pointing_effects(rows, axis["name"])
    seeds = {r["n_seeds"] for r in rows if r["axis"] == axis["name"]}
    ranges = dict.fromkeys((r["value"], r["radius_low_m"], r["radius_high_m"]) for r in rows
                           if r["axis"] == axis["name"])
    spans = ", ".join(f"{_show(v)}: {lo:.3f}-{hi:.3f} m" for v, lo, hi in ranges)
    lines = [f"## The pointing experiment: `{axis['name']}`", "",
             f"The person's `{axis['field']}` scaled by {spans} ({axis['why']}); the default "
             f"preset's 100% models of each seed, trained once; {n_detected} detected frames "
             f"per run; {min(seeds)} seeds; means over seeds with 95% CIs.", "",
             f"Over the range ({_show(axis['values'][0])} -> {_show(axis['values'][-1])}):", ""]
    for e in found:
        overlap = {True: "overlap", False: "do **not** overlap", None: "are undefined"}[
            e["ends_overlap"]]
        fmt = ".3f" if e["measure"].endswith("_share") else ".1f"
        lines.append(f"- {POINTING_NAMES[e['measure']]}: {e['first']:{fmt}} -> "
                     f"{e['last']:{fmt}} (change {e['change']:+{fmt}}; spread over the "
                     f"values {e['spread']:{fmt}}); the ends' CIs {overlap}.")
    lines += ["", f"![{axis['name']}]({figure})", "",
              "Files: `sensitivity_pointing.csv` (one row per value and measure: mean and "
              "CI over seeds), `sensitivity_pointing_seeds.csv` (one row per value and seed, "
              "with each task's training and run times).", ""]
    return "\n".join(lines)


__all__ = ["MEASURE_NAMES", "POINTING_NAMES", "axis_figure", "effects", "fit_markdown",
           "pointing_effects", "pointing_figure", "pointing_section", "render"]
