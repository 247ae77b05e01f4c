"""The realism run's page: what each switch did to each measure, and whether towards the paper.

Takes the summary rows of :func:`eval.experiments.realism.summarize` and the
switches' descriptions; every sentence it writes restates one row's test: a
change from ``none`` is reported as a change only when its paired t-test over
the seeds gives p < 0.05, and "towards"/"away from the paper" only when the
paired change of the distance to the paper's figure does.
"""

from __future__ import annotations

import math

#: The measures' names on the page, in the order shown (others follow in their own order).
NAMES = {
    "detection_rate": "detection rate (training session)",
    "occluded_share": "share of frames occluded",
    "coverage_voxels": "workspace coverage (1 cm voxels)",
    "collision_targets": "targets changed by the collision protection",
    "ik reach_mm": "IK reach error (mm)",
    "pointing ik reach_mm": "pointing: IK error (mm)",
}


def measure_name(measure: str) -> str:
    """How the page names ``measure``."""
    if measure in NAMES:
        return NAMES[measure]
    return measure.replace("_mm", " (mm)").replace("_deg", " (deg)")


def _num(v: float) -> str:
    if not math.isfinite(v):
        return "n/a"
    return f"{v:.3g}" if abs(v) < 10 else f"{v:.1f}"


def _ci(mean: float, low: float, high: float) -> str:
    return f"{_num(mean)} [{_num(low)}, {_num(high)}]"


def _significant(row: dict, alpha: float) -> bool:
    return math.isfinite(row["change_p"]) and row["change_p"] < alpha


def findings(rows: list[dict], alpha: float) -> list[str]:
    """One sentence per condition: the measures it changed (p < alpha) and how, vs the paper."""
    out = []
    conditions = [c for c in dict.fromkeys(r["condition"] for r in rows) if c != "none"]
    for condition in conditions:
        changed = [r for r in rows if r["condition"] == condition and _significant(r, alpha)]
        if not changed:
            out.append(f"- **{condition}** changed no measure significantly (paired t-test "
                       f"over the seeds, p >= {alpha:g} for every one).")
            continue
        parts = []
        for r in changed:
            text = (f"{measure_name(r['measure'])} by {r['change']:+.3g} "
                    f"[{_num(r['change_ci_low'])}, {_num(r['change_ci_high'])}]")
            if r["vs_paper"] == "towards":
                text += f", towards the paper's {r['paper']:g}"
            elif r["vs_paper"] == "away":
                text += f", away from the paper's {r['paper']:g}"
            parts.append(text)
        out.append(f"- **{condition}** changed (p < {alpha:g}): " + "; ".join(parts) + ".")
    return out


def table(rows: list[dict]) -> list[str]:
    """A Markdown table: a row per measure, a column per condition (mean [95% CI], change)."""
    conditions = list(dict.fromkeys(r["condition"] for r in rows))
    measures = list(dict.fromkeys(r["measure"] for r in rows))
    by = {(r["condition"], r["measure"]): r for r in rows}
    lines = ["| measure | paper | " + " | ".join(conditions) + " |",
             "| --- | ---: | " + " | ".join("---:" for _ in conditions) + " |"]
    for m in measures:
        cells = []
        for c in conditions:
            r = by[(c, m)]
            text = _ci(r["mean"], r["ci_low"], r["ci_high"])
            if c != "none" and math.isfinite(r["change"]):
                p = r["change_p"]
                text += f" ({r['change']:+.3g}" + (f", p {p:.2g})" if math.isfinite(p) else ")")
            cells.append(text)
        paper = by[(conditions[0], m)]["paper"]
        lines.append(f"| {measure_name(m)} | {_num(paper) if math.isfinite(paper) else ''} | "
                     + " | ".join(cells) + " |")
    return lines


def render(rows: list[dict], switches: list[dict], meta: dict, alpha: float) -> str:
    """The page (Markdown): what was run, the findings, the table."""
    seeds = meta["seeds"]
    lines = [
        "# Realism switches: what each does to the results",
        "",
        f"Command: `{meta['command']}` ({meta['wall_s']:.0f} s, {meta['n_jobs']} processes).",
        f"Seeds: {', '.join(str(s) for s in seeds)} ({len(seeds)}); sessions "
        f"{meta['protocol']['train_minutes']:g} min (training) and "
        f"{meta['protocol']['test_minutes']:g} min (test), "
        f"{meta['protocol']['n_iterations']} iterations per model; preset `{meta['preset']}`.",
        "",
        "Each condition runs every seed as `reproduce` seeds it, with the switches it names "
        "on and the others off (`none`: all off; `all`: all on):",
        "",
    ]
    lines += [f"- `{s['name']}` ({s['field']} = {s['on']!r}): {s['what']}." for s in switches]
    lines += [
        "",
        "Every value is the mean over the seeds with its 95% confidence interval (Student's "
        "t). In brackets after it: the paired change from `none` (same seeds) and its "
        "two-sided paired t-test's p. A change counts only at p < "
        f"{alpha:g}; \"towards\"/\"away from\" the paper's figure only when the paired change "
        f"of the distance to it is significant at the same level.",
        "",
        "## Findings",
        "",
        *findings(rows, alpha),
        "",
        "## Every measure",
        "",
        *table(rows),
        "",
    ]
    return "\n".join(lines)


__all__ = ["NAMES", "findings", "measure_name", "render", "table"]
