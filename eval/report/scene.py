"""3-D scenes of the experiments' files: a babbling dataset, a trained model, a pointing run.

The drawing goes into a :class:`nao_kin.viewer.ArmViewer` (meshcat) of the
body the files are about; the ``nao-pointing view`` command loads the files,
builds the viewer of their body, calls :func:`build_scene` and serves or
saves it. Sizes are the viewer's defaults, which follow the body's
workspace; every overlay carries a legend label.

``dataset``
    ``X`` (the detected marker positions) coloured by time (optionally
    joined in time order by lines, ``trajectories``), the missed frames' true
    marker positions in grey, and the first seconds of the session (arm and
    head) as an animation.
``model``
    The input map as a lattice in marker space, and the output map's
    postures, run through forward kinematics to the marker, as a purple
    lattice: the two maps in the same space.
``pointing``
    ``DIR/pointing.csv`` of ``nao-pointing reproduce``: the postures of the
    model that drives the arm (the first model of the file, the largest map)
    animated with the moving target and the shoulder-to-target ray, and the
    target path (green where reachable, grey where not). It takes the
    animation over from the dataset.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from eval.errors import EvalInputError

#: The columns of pointing.csv the scene reads besides the driving model's postures.
POINTING_COLUMNS = ("t_s", "target_x_m", "target_y_m", "target_z_m", "reachable")
#: How much of a dataset is animated, s.
DATASET_ANIMATION_S = 10.0
MISSED_COLOR = (0.55, 0.55, 0.55)
REACHABLE_COLOR = (0.10, 0.60, 0.20)
OUTPUT_LATTICE_COLOR = (0.55, 0.15, 0.75)
#: The legend's text of each overlay, by overlay name.
LABELS = {
    "babbling": "babbling samples (marker seen, by time)",
    "missed": "missed frames (true marker)",
    "input_map": "input map (marker space)",
    "output_map": "output map (postures, marker by FK)",
    "target_path": "target path (green: reachable)",
}


def build_scene(viewer, dataset=None, model=None, pointing: Path | None = None, *,
                trajectories: bool = False) -> None:
    """Draw what is given into ``viewer`` (an :class:`nao_kin.ArmViewer` of their body).

    Parameters
    ----------
    viewer : nao_kin.ArmViewer
        The viewer of the body the inputs are about.
    dataset : babbling.BabblingDataset, optional
    model : som.HebbianAssociation, optional
        Trained on a dataset of the viewer's body.
    pointing : Path, optional
        A folder holding the ``pointing.csv`` of ``nao-pointing reproduce``
        (postures of the viewer's body).
    trajectories : bool
        Join the babbling samples by lines in time order.
    """
    if dataset is not None:
        draw_dataset(viewer, dataset, animate=pointing is None, trajectories=trajectories)
    if model is not None:
        draw_model(viewer, model)
    if pointing is not None:
        draw_pointing(viewer, read_pointing(pointing, viewer.body.n_arm))


def draw_dataset(viewer, ds, animate: bool = True, trajectories: bool = False) -> None:
    """``X`` by time (joined by lines with ``trajectories``), missed frames in grey, and the
    session's first seconds animated."""
    from nao_kin.viewer import time_colors

    X = np.asarray(ds.X, dtype=float)
    if len(X):
        viewer.points(X, time_colors(len(X)), name="babbling", lines=trajectories,
                      label=LABELS["babbling"])
    frames = ds.frames
    missed = np.asarray(frames.marker_true_m)[~np.asarray(frames.detected)]
    missed = missed[np.isfinite(missed).all(axis=1)]
    if len(missed):
        viewer.points(missed, MISSED_COLOR, name="missed", label=LABELS["missed"])
    t = np.asarray(frames.t_s, dtype=float)
    if animate and len(t):
        keep = t <= t[0] + DATASET_ANIMATION_S
        arm = np.asarray(frames.arm_meas_rad, dtype=float)[keep]
        head = np.asarray(frames.head_meas_rad, dtype=float)[keep]
        ok = np.isfinite(arm).all(axis=1) & np.isfinite(head).all(axis=1)
        if ok.any():
            viewer.animate(arm[ok], head[ok], fps=_fps(t[keep][ok]), clip=True)


def draw_model(viewer, model) -> None:
    """The input map and the output map's postures through FK to the marker, as lattices."""
    viewer.lattice(model.input_weights_, model.input_map.rows, model.input_map.cols,
                   name="input_map", label=LABELS["input_map"])
    postures = np.asarray(model.output_weights_, dtype=float)
    markers = viewer.body.marker_position(postures, clip=True)
    viewer.lattice(markers, model.output_map.rows, model.output_map.cols, name="output_map",
                   color=OUTPUT_LATTICE_COLOR, label=LABELS["output_map"])


def pointing_tags(columns) -> tuple[str, ...]:
    """The model tags of a pointing.csv header, in column order (the arm's driver first)."""
    return tuple(c[: -len("_q0")] for c in columns if c.endswith("_q0"))


def read_pointing(directory: Path, n_arm: int) -> dict[str, np.ndarray]:
    """The columns of ``directory/pointing.csv`` that the scene needs, as float arrays.

    The postures are those of the first model of the file (the one that
    drives the arm), ``n_arm`` joint angles each (columns ``TAG_q0`` ..).
    Rows whose target or posture is not finite are dropped.

    Returns
    -------
    dict
        ``t_s`` (n,), ``target_m`` (n, 3), ``q_arm`` (n, n_arm) rad,
        ``reachable`` (n,) bool, and ``tag``, the model whose postures these are.

    Raises
    ------
    EvalInputError
        If the file is missing, lacks a column, holds a non-number or no usable row.
    """
    path = Path(directory) / "pointing.csv"
    if not path.is_file():
        raise EvalInputError(
            f"{str(path)!r} does not exist; pass the folder `nao-pointing reproduce` wrote"
        )
    with path.open(newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        header = tuple(reader.fieldnames or ())
        tags = pointing_tags(header)
        q_columns = tuple(f"{tags[0]}_q{k}" for k in range(n_arm)) if tags else ("<model>_q0",)
        missing = [c for c in POINTING_COLUMNS + q_columns if c not in header]
        if missing:
            raise EvalInputError(f"{str(path)!r} lacks the column(s) {missing}")
        rows = list(reader)
    try:
        cols = {c: np.array([float(r[c]) for r in rows]) for c in POINTING_COLUMNS + q_columns}
    except (TypeError, ValueError) as exc:
        raise EvalInputError(f"{str(path)!r} holds a value that is not a number: {exc}") from None
    target = np.stack([cols["target_x_m"], cols["target_y_m"], cols["target_z_m"]], axis=1)
    q = np.stack([cols[c] for c in q_columns], axis=1)
    ok = np.isfinite(target).all(axis=1) & np.isfinite(q).all(axis=1) & np.isfinite(cols["t_s"])
    if not ok.any():
        raise EvalInputError(f"{str(path)!r} has no row with a finite target and posture")
    return {"t_s": cols["t_s"][ok], "target_m": target[ok], "q_arm": q[ok],
            "reachable": cols["reachable"][ok] > 0.5, "tag": tags[0]}


def draw_pointing(viewer, run: dict) -> None:
    """The driving model's postures animated with the target and the ray; the target path."""
    colors = np.where(run["reachable"][:, None], REACHABLE_COLOR, MISSED_COLOR)
    viewer.points(run["target_m"], colors, name="target_path", label=LABELS["target_path"])
    viewer.animate(run["q_arm"], fps=_fps(run["t_s"]), target_seq=run["target_m"], clip=True)


def _fps(t_s: np.ndarray) -> float:
    """Frames per second from frame times (30 for a single frame), within [1, 120]."""
    dt = np.diff(np.asarray(t_s, dtype=float))
    dt = dt[np.isfinite(dt) & (dt > 0)]
    return 30.0 if len(dt) == 0 else float(np.clip(1.0 / np.median(dt), 1.0, 120.0))


__all__ = [
    "DATASET_ANIMATION_S",
    "LABELS",
    "POINTING_COLUMNS",
    "build_scene",
    "draw_dataset",
    "draw_model",
    "draw_pointing",
    "pointing_tags",
    "read_pointing",
]
