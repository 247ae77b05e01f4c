"""The exploration comparison's figures: learning and coverage curves, regions over time.

Each is a figure of :func:`eval.report.canvas.new_figure`, written by
:func:`eval.report.canvas.save_figure` (PNG, atomically).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from eval.report.canvas import new_figure, save_figure
from eval.report.figures import MAP_COLORS

#: The measures drawn, key -> axis label.
CURVE_LABELS = {"reach_error_mm": "reach error on the evaluation targets (mm)",
                "coverage_voxels": "workspace coverage (occupied 1 cm voxels)"}
#: The colour ramp of interest (matplotlib colormap name; low to high).
INTEREST_CMAP = "viridis"


def strategy_colors(strategies) -> dict[str, str]:
    """A colour per strategy, in the order given (the same in every figure)."""
    return {s: MAP_COLORS[k % len(MAP_COLORS)] for k, s in enumerate(strategies)}


def curves_figure(rows: list[dict], body: str, strategies, path: Path) -> Path:
    """Reach error and coverage against executions: mean over seeds, 95% CI band, per strategy.

    ``rows`` are :func:`eval.experiments.explore_summary.curves`'s.
    """
    fig = new_figure((11, 4.2))
    axes = fig.subplots(1, 2)
    colors = strategy_colors(strategies)
    n_seeds = rows[0]["n_seeds"] if rows else 0
    for ax, (measure, label) in zip(axes, CURVE_LABELS.items(), strict=True):
        for strategy in strategies:
            mine = [r for r in rows if r["body"] == body and r["strategy"] == strategy
                    and r["measure"] == measure]
            x = np.array([r["executions"] for r in mine], dtype=float)
            y = np.array([r["mean"] for r in mine], dtype=float)
            low = np.array([r["ci_low"] for r in mine], dtype=float)
            high = np.array([r["ci_high"] for r in mine], dtype=float)
            ax.plot(x, y, "o-", ms=3, color=colors[strategy], label=strategy)
            band = np.isfinite(low) & np.isfinite(high)
            if band.any():
                ax.fill_between(x[band], low[band], high[band], color=colors[strategy],
                                alpha=0.2, lw=0)
        ax.set_xlabel("motor executions")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    ci = "band: 95% CI (t over seeds)" if n_seeds > 1 else "1 seed: no CI"
    fig.suptitle(f"Exploration on {body}: mean over {n_seeds} seed(s); {ci}")
    return save_figure(fig, path)


def regions_figure(series: list[dict], final: tuple, body: str, path: Path,
                   seeds=None, strategy: str = "learning_progress") -> Path:
    """An interest model's regions: their count, each one's interest, and the final ones in x-y.

    Parameters
    ----------
    series : list of dict
        Per seed, :func:`eval.experiments.explore_summary.region_series`.
    final : (low_m (m, 3), high_m (m, 3), interest (m,))
        The first seed's final regions (:func:`~eval.experiments.explore_summary.final_regions`).
    seeds : sequence of int, optional
        The seeds of ``series``, for the legend (default 0, 1, ...).
    strategy : str
        The interest model, for the title.
    """
    from matplotlib import colormaps
    from matplotlib.collections import PatchCollection
    from matplotlib.colors import Normalize
    from matplotlib.patches import Rectangle

    fig = new_figure((15, 4.4))
    axes = fig.subplots(1, 3)
    seeds = range(len(series)) if seeds is None else seeds
    for k, (s, seed) in enumerate(zip(series, seeds, strict=True)):
        axes[0].plot(s["executions"], s["n_regions"], "o-", ms=3,
                     color=MAP_COLORS[k % len(MAP_COLORS)], label=f"seed {seed}")
    axes[0].set_xlabel("motor executions")
    axes[0].set_ylabel("number of regions")
    axes[0].legend(fontsize=7)
    axes[0].set_title("regions, each seed")
    first = series[0]
    axes[1].scatter(first["region_executions"], first["region_interest"], s=6, c="tab:blue",
                    alpha=0.5)
    axes[1].set_xlabel("motor executions")
    axes[1].set_ylabel("interest of each region" + (" (learning progress)" if strategy
                                                     == "learning_progress" else ""))
    axes[1].set_title(f"each region's interest, seed {seeds[0]}")
    low, high, interest = final
    cmap = colormaps[INTEREST_CMAP]
    top = float(np.max(interest)) if len(interest) and math.isfinite(np.max(interest)) else 1.0
    norm = Normalize(0.0, top if top > 0 else 1.0)
    boxes = [Rectangle((1000 * lo[0], 1000 * lo[1]), 1000 * (hi[0] - lo[0]),
                       1000 * (hi[1] - lo[1])) for lo, hi in zip(low, high, strict=True)]
    patches = PatchCollection(boxes, cmap=cmap, norm=norm, alpha=0.6, edgecolor="0.3", lw=0.5)
    patches.set_array(np.asarray(interest, dtype=float))
    axes[2].add_collection(patches)
    if len(low):
        axes[2].set_xlim(1000 * low[:, 0].min(), 1000 * high[:, 0].max())
        axes[2].set_ylim(1000 * low[:, 1].min(), 1000 * high[:, 1].max())
    axes[2].set_aspect("equal", adjustable="box")
    axes[2].set_xlabel("x forward (mm)")
    axes[2].set_ylabel("y left (mm)")
    axes[2].set_title(f"final regions from above, seed {seeds[0]}")
    fig.colorbar(patches, ax=axes[2], label="interest")
    for ax in axes[:2]:
        ax.grid(alpha=0.3)
    fig.suptitle(f"{strategy} regions on {body}", y=1.02)
    return save_figure(fig, path)


__all__ = ["CURVE_LABELS", "INTEREST_CMAP", "curves_figure", "regions_figure",
           "strategy_colors"]
