"""The report's figures (matplotlib, PNG, readable without the text).

Each is a figure of :func:`eval.report.canvas.new_figure` (no pyplot),
drawn once and written by :func:`eval.report.canvas.save_figure`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from eval.report.canvas import DPI, new_figure, save_figure
from nao_kin.viewer import lattice_edges

#: Colours of the maps' models, largest first, the same in every figure; then the target's
#: and the IK baseline's.
MAP_COLORS = ("tab:blue", "tab:orange", "tab:purple", "tab:brown", "tab:pink", "tab:olive")
TARGET_COLOR = "black"
BASELINE_COLOR = "tab:green"


#: The lattice figure's size (inches) and its 3D axes' place in it (a fixed layout).
LATTICE_SIZE_IN = (6.0, 5.5)
LATTICE_ADJUST = {"left": -0.02, "right": 0.96, "bottom": 0.0, "top": 0.93}


def lattice_figure(model, X_train: np.ndarray, path: Path, title: str, seed: int = 0) -> Path:
    """The input map's lattice over the training marker positions (the paper's Figs. 3-4).

    The PNG is :data:`LATTICE_SIZE_IN` at :data:`DPI` (a fixed layout, drawn
    once). The lattice is one ``Line3DCollection`` (one segment per grid edge,
    :func:`nao_kin.viewer.lattice_edges`), the samples and the units one
    scatter collection each: a handful of artists whatever the map's size.

    Parameters
    ----------
    model : som.HebbianAssociation
    X_train : ndarray, shape (n, 3), m
    path : Path
    title : str
    seed : int
        Seeds the choice of the (at most 4,000) training samples drawn.
    """
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    fig = new_figure(LATTICE_SIZE_IN)
    fig.subplots_adjust(**LATTICE_ADJUST)
    ax = fig.add_subplot(projection="3d")
    rng = np.random.default_rng(seed)
    sample = X_train[rng.choice(len(X_train), min(4000, len(X_train)), replace=False)]
    mm = 1000.0
    ax.scatter(*(sample.T * mm), s=2, c="0.45", alpha=0.35, label="training samples")
    W = model.input_map.weights_ * mm
    ax.add_collection3d(Line3DCollection(lattice_segments_mm(model), colors="tab:red",
                                         linewidths=0.8))
    ax.scatter(*W.T, s=12, c="tab:red", label=f"{len(W)} units")
    ax.set_xlabel("x forward (mm)")
    ax.set_ylabel("y left (mm)")
    ax.set_zlabel("z up (mm)")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    return save_figure(fig, path, tight=False)


def lattice_segments_mm(model) -> np.ndarray:
    """The input map's grid edges as segments, shape (n_edges, 2, 3), mm.

    ``n_edges = rows * (cols - 1) + (rows - 1) * cols``
    (:func:`nao_kin.viewer.lattice_edges`).
    """
    W = np.asarray(model.input_map.weights_, dtype=float) * 1000.0
    return W[lattice_edges(model.input_map.rows, model.input_map.cols)]


def trajectory_figure(result, path: Path) -> Path:
    """Target and reached marker along the horizontal (y) axis over time (the paper's Fig. 6).

    Parameters
    ----------
    result : eval.experiments.pointing.PointingResult
        Its ``maps`` (the maps' tags, largest first) are drawn in
        :data:`MAP_COLORS` and labelled ``"<tag> SOM"``; the remaining track
        is the body's IK, labelled by its ``baseline_label``.
    path : Path
    """
    fig = new_figure((9, 4))
    ax = fig.subplots()
    t = result.t_s
    ax.plot(t, 1000 * result.target_true_m[:, 1], color=TARGET_COLOR, lw=1.6,
            label="object (true)")
    style = {tag: (MAP_COLORS[k % len(MAP_COLORS)], f"{tag} SOM")
             for k, tag in enumerate(result.maps)}
    lines = [*reversed(result.maps), *(tag for tag in result.tracks if tag not in style)]
    for tag in lines:
        color, label = style.get(tag, (BASELINE_COLOR, result.baseline_label))
        ax.plot(t, 1000 * result.tracks[tag].reached_m[:, 1], color=color, lw=1.0, label=label)
    missed = ~result.detected
    if missed.any():
        ax.scatter(t[missed], np.full(missed.sum(), ax.get_ylim()[0]), marker="|", s=20,
                   color="red", label="object not detected")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("y, horizontal left (mm)")
    ax.set_title(f"Pointing experiment on {result.robot}: object and reached hand marker, "
                 "horizontal axis")
    ax.legend(fontsize=8, ncol=3, loc="upper right")
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def errors_figure(errors: dict[str, np.ndarray], path: Path, n_seeds: int = 1) -> Path:
    """Reach-error distributions of every model and training data (box plots, mm).

    ``errors`` maps a row's label to its per-target reach errors, pooled
    over ``n_seeds`` seeds.
    """
    # a fixed layout with room for the slanted names and the long y label (drawn once)
    fig = new_figure((10, 5.0))
    fig.subplots_adjust(bottom=0.17, top=0.9)
    ax = fig.subplots()
    names = list(errors)
    ax.boxplot([errors[n] for n in names], showfliers=False)
    ax.set_xticks(range(1, len(names) + 1), names, rotation=25)
    means = [float(np.mean(errors[n])) for n in names]
    ax.plot(range(1, len(names) + 1), means, "D", color="tab:red", label="mean")
    ax.set_ylabel("reach error (mm), marker at the predicted posture vs target")
    ax.set_title(f"Table 1 test sessions, {n_seeds} seed(s) pooled: reach error per model "
                 "and training data")
    ax.legend()
    ax.grid(axis="y", alpha=0.3)
    return save_figure(fig, path)


def table1_figure(cells: list, path: Path) -> Path:
    """Table 1 over seeds: each map's mean over seeds with its 95% CI against the share of data.

    One panel per metric (quantization, reach, pointing); the first shares
    as lines, the random control as an open marker, the paper's means
    (quantization, the Nao only) as crosses.

    Parameters
    ----------
    cells : list of eval.experiments.over_seeds.Table1Cell
    path : Path
    """
    from matplotlib.ticker import NullLocator

    metrics = (("quantization_mm", "quantization error (mm)"), ("reach_mm", "reach error (mm)"),
               ("pointing_deg", "pointing angle (deg)"))
    fig = new_figure((13, 4.2))
    axes = fig.subplots(1, 3)
    maps = list(dict.fromkeys(c.map for c in cells if not c.is_ik))
    n = cells[0].n_seeds
    for ax, (metric, label) in zip(axes, metrics, strict=True):
        for k, label_map in enumerate(reversed(maps)):
            color = MAP_COLORS[k % len(MAP_COLORS)]
            for sample, style in (("first", "o-"), ("random", "s")):
                mine = [c for c in cells if c.map == label_map and c.sample == sample]
                if not mine:
                    continue
                x = [100 * c.fraction for c in mine]
                y = [c.seed_means[metric].mean for c in mine]
                err = [[0.0, 0.0] if not c.seed_means[metric].has_ci else
                       [c.seed_means[metric].mean - c.seed_means[metric].ci_low,
                        c.seed_means[metric].ci_high - c.seed_means[metric].mean]
                       for c in mine]
                ax.errorbar(x, y, yerr=np.array(err).T, fmt=style, color=color, capsize=3,
                            mfc="none" if sample == "random" else color,
                            label=f"{label_map} {sample}")
            paper = [c for c in cells if c.map == label_map and c.paper is not None]
            if metric == "quantization_mm" and paper:
                ax.plot([100 * c.fraction for c in paper], [c.paper[0] for c in paper], "x",
                        color=color, ms=9, label=f"{label_map} paper")
        ax.set_xscale("log")
        ticks = sorted({100 * c.fraction for c in cells if c.fraction is not None})
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])  # plain labels: no mathtext
        ax.xaxis.set_minor_locator(NullLocator())
        ax.set_xlabel("share of the training session (%)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Table 1 over {n} seed(s): mean over seeds"
                 + (" with its 95% CI (t over seeds)" if n > 1 else " (1 seed: no CI)"))
    return save_figure(fig, path)


__all__ = ["BASELINE_COLOR", "DPI", "LATTICE_ADJUST", "LATTICE_SIZE_IN", "MAP_COLORS",
           "TARGET_COLOR", "errors_figure", "lattice_figure", "lattice_segments_mm",
           "new_figure", "save_figure", "table1_figure", "trajectory_figure"]
