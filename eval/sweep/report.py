"""Learning curves from a results store: error against babbling minutes, one line per map size.

Each point is the mean over seeds of the cells' test-session means, with a
95% confidence interval from Student's t (``t_{0.975, n-1} * sd / sqrt(n)``,
n = number of seeds; none with a single seed). Cells that differ in anything
but the seed are different points; axes other than the map size and the
minutes that vary in the table get a panel each (see :func:`panel_fields`).

The x axis is the babbling time trained on: ``minutes * fraction``.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np
import pyarrow as pa

from eval.experiments.metrics import METRICS
from eval.experiments.stats import t_quantile
from eval.io import ResultFolder, write_text
from eval.sweep.grid import Cell
from som import MapSize

#: Config fields that make a point (all but the seed).
POINT_FIELDS = tuple(f.name for f in fields(Cell) if f.name != "seed")
#: Fields that may split the curves into panels.
PANEL_CANDIDATES = tuple(f for f in POINT_FIELDS if f not in ("map", "minutes"))
#: Units of the metrics, for headers.
_UNITS = {"quantization_mm": "mm", "reach_mm": "mm", "pointing_deg": "deg"}


@dataclass(frozen=True)
class CurvePoint:
    """One point of a learning curve: a config (all but the seed) and its means over seeds.

    Attributes
    ----------
    config : dict
        The values of :data:`POINT_FIELDS`.
    train_minutes : float
        ``minutes * fraction``: babbling time trained on (the x axis).
    n_seeds : int
    mean, sd, ci95 : dict of str to float
        Per metric (:data:`eval.experiments.metrics.METRICS`): the mean over seeds of the
        cells' means, their SD and the half-width of the 95% CI (NaN with
        fewer than two seeds).
    """

    config: dict
    train_minutes: float
    n_seeds: int
    mean: dict
    sd: dict
    ci95: dict

    def to_record(self) -> dict:
        """Flat dict: config, ``train_minutes``, ``n_seeds``, ``<metric>_mean/_sd/_ci95``."""
        out = {**self.config, "train_minutes": self.train_minutes, "n_seeds": self.n_seeds}
        for m in METRICS:
            out.update({f"{m}_mean": self.mean[m], f"{m}_sd": self.sd[m],
                        f"{m}_ci95": self.ci95[m]})
        return out


def mean_ci95(values: np.ndarray) -> tuple[float, float, float]:
    """Mean, SD (ddof 1) and the t-distribution 95% CI half-width of a sample."""
    v = np.asarray(values, dtype=np.float64)
    n = v.size
    if n < 2:
        return (float(v.mean()) if n else math.nan), math.nan, math.nan
    sd = float(v.std(ddof=1))
    return float(v.mean()), sd, t_quantile(0.975, n - 1) * sd / math.sqrt(n)


def _map_area(label: str) -> tuple[int, str]:
    return MapSize.parse(label).n_units, label


def learning_curves(table: pa.Table) -> list[CurvePoint]:
    """Group a store's rows by everything but the seed; sorted by panel, map size, minutes.

    Parameters
    ----------
    table : pyarrow.Table
        Rows of :data:`eval.sweep.store.SCHEMA` (e.g. ``ResultsStore.read()``).
    """
    groups: dict[tuple, list[dict]] = {}
    for row in table.to_pylist():
        groups.setdefault(tuple(row[f] for f in POINT_FIELDS), []).append(row)
    points = []
    for key, rows in groups.items():
        config = dict(zip(POINT_FIELDS, key, strict=True))
        stats = {m: mean_ci95([r[f"{m}_mean"] for r in rows]) for m in METRICS}
        points.append(CurvePoint(
            config=config, train_minutes=config["minutes"] * config["fraction"],
            n_seeds=len({r["seed"] for r in rows}),
            mean={m: s[0] for m, s in stats.items()}, sd={m: s[1] for m, s in stats.items()},
            ci95={m: s[2] for m, s in stats.items()}))
    panels = panel_fields(points)
    points.sort(key=lambda p: (tuple(str(p.config[f]) for f in panels),
                               _map_area(p.config["map"]), p.train_minutes))
    return points


def panel_fields(points: list[CurvePoint]) -> tuple[str, ...]:
    """The fields besides map and minutes that take several values: one panel per combination.

    ``fraction`` splits panels only when the minutes vary too (otherwise the
    fractions are the x axis, through ``train_minutes``).
    """
    varying = tuple(f for f in PANEL_CANDIDATES if len({p.config[f] for p in points}) > 1)
    if len({p.config["minutes"] for p in points}) <= 1:
        varying = tuple(f for f in varying if f != "fraction")
    return varying


def to_csv(points: list[CurvePoint]) -> str:
    """Every point as a CSV line (header first), all fields and metrics."""
    buf = io.StringIO()
    records = [p.to_record() for p in points]
    names = list(records[0]) if records else list(POINT_FIELDS)
    writer = csv.DictWriter(buf, fieldnames=names, lineterminator="\n")
    writer.writeheader()
    writer.writerows(records)
    return buf.getvalue()


def _pm(mean: float, ci: float, digits: int) -> str:
    if math.isnan(mean):
        return "n/a"
    return f"{mean:.{digits}f}" if math.isnan(ci) else f"{mean:.{digits}f} ± {ci:.{digits}f}"


def to_markdown(points: list[CurvePoint]) -> str:
    """A Markdown table: the varying fields, map, minutes, seeds, each metric as mean ± CI."""
    shown = panel_fields(points)
    head = [*shown, "map", "minutes trained", "seeds",
            *(f"{m.rsplit('_', 1)[0]} ({_UNITS[m]})" for m in METRICS)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p in points:
        cells = [str(p.config[f]) for f in shown]
        cells += [p.config["map"], f"{p.train_minutes:g}", str(p.n_seeds)]
        cells += [_pm(p.mean[m], p.ci95[m], 2) for m in METRICS]
        lines.append("| " + " | ".join(cells) + " |")
    note = "\nMean over seeds ± half-width of the 95% confidence interval (t distribution).\n"
    return "\n".join(lines) + "\n" + note


def plot_curves(points: list[CurvePoint], path: str | Path, metric: str = "reach_mm") -> Path:
    """Draw the learning curves of ``metric``: one panel per combination, one line per map size.

    The band is the 95% CI over seeds; the x axis is logarithmic when the
    minutes span a factor of 8 or more.
    """
    from eval.report.canvas import new_figure, save_figure

    panels = panel_fields(points)
    by_panel: dict[tuple, list[CurvePoint]] = {}
    for p in points:
        by_panel.setdefault(tuple(p.config[f] for f in panels), []).append(p)
    n = max(len(by_panel), 1)
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    fig = new_figure((5.2 * ncols, 4.0 * nrows))
    axes = fig.subplots(nrows, ncols, squeeze=False, sharey=True)
    xs = [p.train_minutes for p in points]
    log_x = bool(xs) and max(xs) >= 8 * min(xs)
    for ax, (values, group) in zip(axes.flat, by_panel.items(), strict=False):
        maps = sorted({p.config["map"] for p in group}, key=_map_area)
        for label in maps:
            line = [p for p in group if p.config["map"] == label]
            x = np.array([p.train_minutes for p in line])
            y = np.array([p.mean[metric] for p in line])
            ci = np.array([p.ci95[metric] for p in line])
            ax.plot(x, y, marker="o", label=label)
            ax.fill_between(x, y - ci, y + ci, alpha=0.2)
        if log_x:
            ax.set_xscale("log")
        ax.set_xlabel("babbling minutes trained on")
        ax.set_title(", ".join(f"{f}={v}" for f, v in zip(panels, values, strict=True))
                     or "all cells", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(title="map", fontsize=8)
    for ax in axes.flat[len(by_panel):]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel(f"{metric.rsplit('_', 1)[0]} error ({_UNITS[metric]})")
    fig.suptitle("Learning curves on the test sessions: mean over seeds, 95% CI (t)", fontsize=10)
    return save_figure(fig, Path(path))


def write_report(table: pa.Table, out_dir: str | Path, *, command: str = "eval.sweep.write_report",
                 force: bool = False) -> dict[str, Path]:
    """Write ``learning_curves.png``, ``.csv`` and ``.md`` into ``out_dir``, all or nothing.

    The files are built in a temporary folder beside ``out_dir`` and moved
    into place with a ``MANIFEST.json`` (:class:`eval.io.ResultFolder`):
    a reader finds the old report or the new one, never a mix.

    Parameters
    ----------
    table : pyarrow.Table
        Rows of :data:`eval.sweep.store.SCHEMA`.
    out_dir : str or Path
        The report folder: new, empty, or an earlier report (with its manifest).
    command : str
        The command line, for the manifest.
    force : bool
        Replace a non-empty folder that holds no manifest.

    Returns
    -------
    dict
        ``{"png": path, "csv": path, "md": path}``, in ``out_dir``.

    Raises
    ------
    EvalFileError
        If ``out_dir`` cannot be written or is another kind of folder (without ``force``).
    """
    folder = ResultFolder(out_dir, command, force)
    points = learning_curves(table)
    names = {"png": "learning_curves.png", "csv": "learning_curves.csv",
             "md": "learning_curves.md"}
    with folder as tmp:
        plot_curves(points, tmp / names["png"])
        write_text(tmp / names["csv"], to_csv(points))
        write_text(tmp / names["md"], "# Learning curves\n\n" + to_markdown(points))
    return {kind: folder.path / name for kind, name in names.items()}
