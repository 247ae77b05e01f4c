"""Table 1 as the Markdown table of the report (``table1.md``, the page, stdout)."""

from __future__ import annotations


def _cell(summary, digits: int = 2) -> str:
    if summary is None:
        return "n/a"
    return f"{summary.mean:.{digits}f} ± {summary.sd:.{digits}f}"


def table1_markdown(rows: list) -> str:
    """Table 1 as a Markdown table, the paper's figures in their own column.

    Parameters
    ----------
    rows : list of eval.experiments.table1.Table1Row
        Models by size then fraction, then the IK row (named by its
        ``baseline``, e.g. ``"analytic IK"``).
    """
    lines = [
        "| map | data | n train | paper (mm) | quantization (mm) | reach (mm) | pointing (deg) |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for r in rows:
        paper = "-" if r.paper is None else f"{r.paper[0]:.2f} ± {r.paper[1]:.2f}"
        data = "none" if r.is_ik else f"first {r.fraction:.0%}"
        quant = "n/a (no map)" if r.metrics["quantization_mm"] is None else _cell(
            r.metrics["quantization_mm"])
        lines.append(
            f"| {r.name} | {data} | {r.n_train:,} | {paper} | {quant} | "
            f"{_cell(r.metrics['reach_mm'])} | {_cell(r.metrics['pointing_deg'])} |"
        )
    return "\n".join(lines) + "\n"


__all__ = ["table1_markdown"]
