"""The exploration comparison's report: README.md, CSVs, JSON and figures, in one folder.

:func:`write_report` writes into a folder the caller makes all or nothing
(:class:`eval.io.ResultFolder`); every sentence of the findings restates one
paired test (:func:`eval.experiments.explore_summary.sentence`).
"""

from __future__ import annotations

import math
from pathlib import Path

from eval.experiments import explore_diagnostics as diagnostics
from eval.experiments import explore_summary as summary
from eval.experiments.sensitivity import rows_csv
from eval.io import write_json, write_text
from eval.report import explore_figures as figures


def _interval(value: float, low: float, high: float, digits: int = 1) -> str:
    """``mean [low, high]``; ``mean`` alone without an interval; ``n/a`` without a value."""
    if value is None or not math.isfinite(value):
        return "n/a"
    if low is None or not math.isfinite(low):
        return f"{value:.{digits}f}"
    return f"{value:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def _cell(row: dict) -> str:
    return _interval(row["mean"], row["ci_low"], row["ci_high"])


def final_table(rows: list[dict], bodies, strategies) -> list[str]:
    """Markdown: per body and strategy, the final reach error and coverage (mean [95% CI])."""
    last = {}
    for r in rows:
        key = (r["body"], r["strategy"], r["measure"])
        if key not in last or r["checkpoint"] > last[key]["checkpoint"]:
            last[key] = r
    lines = ["| body | strategy | executions | reach error (mm) | coverage (voxels) |",
             "| --- | --- | ---: | ---: | ---: |"]
    for body in bodies:
        for s in strategies:
            reach, cover = last[(body, s, "reach_error_mm")], last[(body, s, "coverage_voxels")]
            lines.append(f"| {body} | {s} | {reach['executions']} | {_cell(reach)} | "
                         f"{_cell(cover)} |")
    return lines


def _figure(row: dict, key: str) -> str:
    digits = {"target_gap_mm": 1, "coverage_coarse": 0, "window_sd_mm": 1}.get(key, 2)
    return _interval(row[key], row[f"{key}_ci_low"], row[f"{key}_ci_high"], digits)


def diagnostics_section(rows: list[dict], figure_tests: list[dict] = ()) -> list[str]:
    """Markdown: what the runs show beyond the curves (see :mod:`.explore_diagnostics`)."""
    if not rows:
        return []
    heads = list(diagnostics.FIGURES.values())
    g = diagnostics.GOAL_CELLS
    lines = ["## Diagnostics", "",
             "Per body and strategy, the mean over seeds [95% CI] of: the share of attempts the "
             f"camera saw; the coefficient of variation of the goals, and of the detected "
             f"outcomes, over a {g}x{g}x{g} grid of the evaluation targets' box (near 0: "
             "spread evenly); the mean distance from an evaluation target to the nearest "
             "detected outcome, and Spearman's rho over the targets between that distance and "
             "the final reach error; the final 1 cm coverage per detected outcome (near 1: "
             "nearly every outcome has a voxel of its own, so the coverage counts the outcomes "
             f"seen); the coverage in {diagnostics.COARSE_VOXEL_M * 100:g} cm voxels; and, for "
             "the progress models, the regions' progress over the progress of the same "
             f"competences in random order ({diagnostics.N_PERMUTATIONS} orders per region "
             "window, every checkpoint; near 1: the progress is what noise alone gives) and the "
             "mean SD of the competences in those windows (the scale of the progress "
             "measure's noise).", "",
             "| body | strategy | " + " | ".join(heads) + " |",
             "| --- | --- |" + " ---: |" * len(heads)]
    for r in rows:
        cells = " | ".join(_figure(r, key) for key in diagnostics.FIGURES)
        lines.append(f"| {r['body']} | {r['strategy']} | {cells} |")
    said = [f"- {r['sentence']}" for r in rows if r["sentence"]]
    said += [f"- {t['sentence']}" for t in figure_tests]
    head = ["Tests (two-sided t over the seeds, p < "
            f"{summary.ALPHA:g} counted as a difference):", ""] if said else []
    return [*lines, "", *head, *said, *([""] if said else [])]


def render(meta: dict, rows: list[dict], tests: list[dict], figure_names: dict,
           diagnostic_rows: list[dict] | None = None, figure_tests: list[dict] = ()) -> str:
    """The page (Markdown)."""
    c = meta["comparison"]
    lines = [
        "# Exploration: learning progress against motor and random goal babbling",
        "",
        f"Command: `{meta['command']}`.",
        f"Bodies: {', '.join(c['bodies'])}; strategies: {', '.join(c['strategies'])}; seeds: "
        f"{', '.join(map(str, c['seeds']))}; {c['budget']:,} motor executions per run; "
        f"sensorimotor model `{c['sensorimotor']}`; {c['n_eval_targets']} evaluation targets, "
        f"{c['checkpoints']} checkpoints.",
        "",
        "Every strategy has the same budget of motor executions and the same seeds. The "
        "outcome of an attempt is what the camera detected; an undetected attempt is a "
        "failure. The reach error is measured at each checkpoint on a fixed set of targets "
        "spread over the reachable and visible workspace (analytic IK; stored with each "
        "run): the mean over the targets of the distance from the marker at the posture the "
        "sensorimotor model gives to the target. Coverage counts the occupied 1 cm voxels of "
        "the detected outcomes. Values are means over the seeds with their 95% confidence "
        "interval (Student's t over seeds).",
        "",
        "## Findings",
        "",
        f"Paired two-sided t-tests over the seeds at the final checkpoint, p < "
        f"{summary.ALPHA:g} counted as a difference:",
        "",
    ]
    lines += [f"- {t['sentence']}" for t in tests] or [
        f"- No test: the comparison does not run {summary.TESTED} beside a baseline."]
    lines += ["", "## Final checkpoint", "", *final_table(rows, c["bodies"], c["strategies"]),
              "", *diagnostics_section(diagnostic_rows or [], figure_tests), "## Figures", ""]
    for body in c["bodies"]:
        lines.append(f"![learning and coverage curves, {body}]({figure_names['curves'][body]})")
        for strategy, name in figure_names.get("regions", {}).get(body, {}).items():
            lines.append("")
            lines.append(f"![{strategy} regions, {body}]({name})")
        lines.append("")
    lines += ["Files: `curves.csv` (every checkpoint), `tests.csv`, `diagnostics.csv`, "
              "`diagnostic-tests.csv`, `explore.json`; the runs themselves in `../units/` "
              "(one `.npz` per body, strategy and seed).", ""]
    return "\n".join(lines)


def has_regions(units: dict, body: str, strategy: str, seeds) -> bool:
    """Whether ``strategy``'s runs partition goal space: at some checkpoint of some seed more
    than one region, or one with interest > 0 (``random_goal``'s single box of interest 0
    and ``random_motor``'s none do not)."""
    for s in seeds:
        series = summary.region_series(units[(body, strategy, s)])
        if (series["n_regions"] > 1).any() or (series["region_interest"] > 0).any():
            return True
    return False


def regions_name(body: str, strategy: str) -> str:
    """The regions figure's file: ``regions-BODY.png`` for :data:`summary.TESTED`,
    ``regions-BODY-STRATEGY.png`` for any other strategy with regions."""
    return (f"regions-{body}.png" if strategy == summary.TESTED
            else f"regions-{body}-{strategy}.png")


def write_report(units: dict, meta: dict, out: str | Path) -> dict[str, Path]:
    """Write the report of a finished comparison into ``out``; returns name -> path.

    Parameters
    ----------
    units : dict
        ``{(body, strategy, seed): unit arrays}``.
    meta : dict
        ``command`` and ``comparison`` (:meth:`~eval.experiments.explore.Comparison.to_dict`).
    """
    out = Path(out)
    c = meta["comparison"]
    bodies, strategies, seeds = c["bodies"], c["strategies"], c["seeds"]
    rows = summary.curves(units, bodies, strategies, seeds)
    tests = summary.tests(units, bodies, strategies, seeds)
    runs = diagnostics.per_run(units)
    checks = diagnostics.diagnostics(runs, bodies, strategies, seeds)
    checked = diagnostics.figure_tests(runs, bodies, strategies, seeds)
    names: dict = {"curves": {}, "regions": {}}
    written = {}
    for body in bodies:
        names["curves"][body] = f"curves-{body}.png"
        written[f"curves-{body}"] = figures.curves_figure(rows, body, strategies,
                                                          out / names["curves"][body])
        names["regions"][body] = {}
        for strategy in (st for st in strategies if has_regions(units, body, st, seeds)):
            series = [summary.region_series(units[(body, strategy, s)]) for s in seeds]
            final = summary.final_regions(units[(body, strategy, seeds[0])])
            name = regions_name(body, strategy)
            names["regions"][body][strategy] = name
            written[name.removesuffix(".png")] = figures.regions_figure(
                series, final, body, out / name, seeds, strategy)
    written["curves_csv"] = write_text(out / "curves.csv", rows_csv(rows))
    if tests:
        written["tests_csv"] = write_text(out / "tests.csv", rows_csv(tests))
    written["diagnostics_csv"] = write_text(out / "diagnostics.csv", rows_csv(checks))
    if checked:
        written["diagnostic_tests_csv"] = write_text(out / "diagnostic-tests.csv",
                                                     rows_csv(checked))
    written["json"] = write_json(out / "explore.json", {**meta, "alpha": summary.ALPHA,
                                                        "curves": rows, "tests": tests,
                                                        "diagnostics": checks,
                                                        "diagnostic_tests": checked})
    written["readme"] = write_text(out / "README.md",
                                   render(meta, rows, tests, names, checks, checked))
    return written


__all__ = ["diagnostics_section", "final_table", "has_regions", "regions_name", "render",
           "write_report"]
