"""Table 1 over seeds and the claims' verdicts as Markdown tables (``table1.md``, the page, stdout).

The page's tables take results as plain values: Table 1's cells
(:class:`eval.experiments.over_seeds.Table1Cell`: ``seed_means`` with a CI,
``pooled`` mean and SD, the paper's figure) and the claims
(:class:`eval.experiments.claims.Claim`).
"""

from __future__ import annotations

#: What a metric's columns are called.
METRIC_TITLES = {"quantization_mm": "quantization (mm)", "reach_mm": "reach (mm)",
                 "pointing_deg": "pointing (deg)"}


def _seed_cell(s, digits: int = 2) -> str:
    """``26.21 ± 2.30`` (mean over seeds ± the 95% CI's half-width) or the mean alone."""
    if s is None:
        return "n/a"
    if not s.has_ci:
        return f"{s.mean:.{digits}f} (1 seed: no CI)"
    return f"{s.mean:.{digits}f} ± {(s.ci_high - s.ci_low) / 2:.{digits}f}"


def _pooled_cell(p, digits: int = 2) -> str:
    if p is None:
        return "n/a"
    return f"{p.mean:.{digits}f} ± {p.sd:.{digits}f}"


def data_label(cell) -> str:
    """How a row's training data are named: ``first 1%``, ``random 1%`` or ``none``."""
    if cell.is_ik:
        return "none"
    return f"{cell.sample} {100 * cell.fraction:g}%"


def table1_markdown(cells: list) -> str:
    """Table 1 over seeds: per metric the mean over seeds ± CI and the pooled mean ± SD.

    Parameters
    ----------
    cells : list of eval.experiments.over_seeds.Table1Cell
        Models by size then fraction (each map's random control after its
        first share), then the IK row (named by its ``baseline``).
    """
    n = cells[0].n_seeds if cells else 0
    head = ["map", "data", "n train (per seed)", "paper (mm, mean ± SD)"]
    for title in METRIC_TITLES.values():
        head += [f"{title}: over {n} seed(s), mean ± 95% CI", f"{title}: pooled, mean ± SD"]
    lines = ["| " + " | ".join(head) + " |",
             "| --- | --- | " + " | ".join("---:" for _ in head[2:]) + " |"]
    for c in cells:
        paper = "-" if c.paper is None else f"{c.paper[0]:.2f} ± {c.paper[1]:.2f}"
        row = [c.name, data_label(c), f"{c.n_train_per_seed_mean:,.0f}", paper]
        for m in METRIC_TITLES:
            if c.seed_means[m] is None:
                row += ["n/a (no map)", "n/a (no map)"]
            else:
                row += [_seed_cell(c.seed_means[m]), _pooled_cell(c.pooled[m])]
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def _number(value, digits: str = ".2f") -> str:
    return "-" if value is None else format(value, digits)


def claims_markdown(claims: list) -> str:
    """The claims as a table: claim, measure, effect, test (t, df, p), verdict.

    The effect is the mean over seeds of (the paper's worse case - its
    better case), positive in the paper's direction, with its 95% CI.
    """
    lines = ["| claim | effect (worse - better), mean [95% CI] | t (df) | p | verdict |",
             "| --- | ---: | ---: | ---: | --- |"]
    for c in claims:
        r = c.result
        ci = "" if r.effect_ci95 is None else (f" [{r.effect_ci95[0]:.2f}, "
                                               f"{r.effect_ci95[1]:.2f}]")
        t = "-" if r.df is None else (f"{_number(r.t)} ({r.df})" if r.t is not None else
                                      f"no spread ({r.df})")
        lines.append(f"| {c.claim} | {r.effect:.2f} {c.unit}{ci} | {t} | "
                     f"{_number(r.p, '.3g')} | **{r.verdict}** |")
    return "\n".join(lines) + "\n"


__all__ = ["METRIC_TITLES", "claims_markdown", "data_label", "table1_markdown"]
