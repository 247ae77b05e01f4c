"""``nao-pointing view``: the Nao, a babbling dataset, a trained model and a pointing run in 3-D.

Live (the default) it prints the viewer's URL on stdout and serves until
interrupted; SIGINT, SIGTERM and SIGHUP close the viewer, which stops its
meshcat server, and exit with 128 + the signal number. With ``--static`` it
writes one self-contained HTML file, prints its path and exits.

What is drawn:

``--dataset F``
    ``X`` (the detected marker positions) coloured by time, the missed frames'
    true marker positions in grey, and the first seconds of the session
    (arm and head) as an animation.
``--model F``
    The input map as a blue lattice in hand space, and the output map's
    postures, run through forward kinematics, as a purple lattice.
``--pointing DIR``
    ``DIR/pointing.csv`` of ``nao-pointing reproduce``: the ``som15`` postures
    animated with the moving target and the shoulder-to-target ray, and the
    target path (green where reachable, grey where not). It takes the
    animation over from ``--dataset``.
"""

from __future__ import annotations

import argparse
import csv
import signal
import time
from pathlib import Path

import numpy as np

from eval.errors import EvalInputError
from eval.progress import status

#: The model whose postures ``--pointing`` animates, and the columns it reads.
POINTING_TAG = "som15"
POINTING_COLUMNS = (
    ("t_s", "target_x_m", "target_y_m", "target_z_m", "reachable")
    + tuple(f"{POINTING_TAG}_q{k}" for k in range(4))
)
#: How much of a dataset ``--dataset`` animates, s.
DATASET_ANIMATION_S = 10.0
MISSED_COLOR = (0.55, 0.55, 0.55)
REACHABLE_COLOR = (0.10, 0.60, 0.20)
OUTPUT_LATTICE_COLOR = (0.55, 0.15, 0.75)
_STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                      if hasattr(signal, name))


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``view`` sub-command."""
    p = sub.add_parser(
        "view",
        help="show the Nao, a dataset, a model and a pointing run in 3-D (meshcat)",
        description="Draws the Nao model and, on request, a babbling dataset, a trained "
        "model's maps and a pointing run in a meshcat scene. Live, prints the URL and "
        "serves until interrupted; with --static, writes a self-contained HTML file.",
    )
    p.add_argument("--dataset", type=Path, default=None, metavar="F",
                   help="a babbling dataset (Parquet) to draw")
    p.add_argument("--model", type=Path, default=None, metavar="F",
                   help="a trained model (HebbianAssociation .npz) whose maps to draw")
    p.add_argument("--pointing", type=Path, default=None, metavar="DIR",
                   help="a folder with the pointing.csv of `nao-pointing reproduce`")
    p.add_argument("--static", type=Path, default=None, metavar="OUT.html",
                   help="write the scene as one self-contained HTML file and exit")
    p.add_argument("--open", action="store_true", help="open the live viewer in a web browser")
    p.set_defaults(func=run)


class _Stopped(Exception):
    """Raised by the signal handler: unwinds to the viewer's close."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _on_signal(signum: int, frame: object) -> None:
    for s in _STOP_SIGNALS:  # a second signal must not interrupt the clean-up
        signal.signal(s, signal.SIG_IGN)
    raise _Stopped(signum)


def run(args: argparse.Namespace) -> int:
    """Build the scene; write it (``--static``) or serve it until a signal comes."""
    previous = {s: signal.signal(s, _on_signal) for s in _STOP_SIGNALS}
    viewer = None
    try:
        from nao_kin.viewer import ArmViewer

        status("nao-pointing view: starting the meshcat server ...")
        viewer = ArmViewer(open=args.open and args.static is None)
        build_scene(viewer, args.dataset, args.model, args.pointing)
        if args.static is not None:
            print(viewer.save_static(args.static), flush=True)
            return 0
        print(viewer.url, flush=True)
        status("nao-pointing view: serving; press Ctrl-C to stop")
        while True:
            time.sleep(1.0)
    except _Stopped as stop:
        status(f"nao-pointing view: stopped by {signal.Signals(stop.signum).name}")
        return 128 + stop.signum
    finally:
        if viewer is not None:
            viewer.close()
        for s, handler in previous.items():
            signal.signal(s, handler)


def build_scene(viewer, dataset: Path | None, model: Path | None, pointing: Path | None) -> None:
    """Draw the requested files into ``viewer`` (an :class:`nao_kin.ArmViewer`)."""
    if dataset is not None:
        draw_dataset(viewer, _load_dataset(dataset), animate=pointing is None)
    if model is not None:
        draw_model(viewer, _load_model(model))
    if pointing is not None:
        draw_pointing(viewer, read_pointing(pointing))


# ------------------------------------------------------------------ dataset
def _load_dataset(path: Path):
    try:
        from babbling import BabblingDataset
    except ImportError as exc:
        raise EvalInputError(f"--dataset needs the babbling package ({exc})") from None
    return BabblingDataset.load(path)


def draw_dataset(viewer, ds, animate: bool = True) -> None:
    """``X`` by time, missed frames in grey, and the session's first seconds animated."""
    from nao_kin.viewer import time_colors

    X = np.asarray(ds.X, dtype=float)
    if len(X):
        viewer.points(X, time_colors(len(X)), name="babbling")
    frames = getattr(ds, "frames", None)
    if frames is None:
        if len(X):
            viewer.show(np.asarray(ds.Y, dtype=float)[0], clip=True)
        return
    missed = np.asarray(frames.marker_true_m)[~np.asarray(frames.detected)]
    missed = missed[np.isfinite(missed).all(axis=1)]
    if len(missed):
        viewer.points(missed, MISSED_COLOR, name="missed", size=0.003)
    t = np.asarray(frames.t_s, dtype=float)
    if animate and len(t):
        keep = t <= t[0] + DATASET_ANIMATION_S
        arm = np.asarray(frames.arm_meas_rad, dtype=float)[keep]
        head = np.asarray(frames.head_meas_rad, dtype=float)[keep]
        ok = np.isfinite(arm).all(axis=1) & np.isfinite(head).all(axis=1)
        if ok.any():
            viewer.animate(arm[ok], head[ok], fps=_fps(t[keep][ok]), clip=True)


# -------------------------------------------------------------------- model
def _load_model(path: Path):
    try:
        from som import HebbianAssociation
    except ImportError as exc:
        raise EvalInputError(f"--model needs the som package ({exc})") from None
    return HebbianAssociation.load(path)


def draw_model(viewer, model) -> None:
    """The input map (hand space) and the output map's postures through FK, as lattices."""
    w_in = getattr(model, "input_weights_", None)
    w_in = model.input_map.weights_ if w_in is None else w_in
    w_out = getattr(model, "output_weights_", None)
    w_out = model.output_map.weights_ if w_out is None else w_out
    viewer.lattice(w_in, model.input_map.rows, model.input_map.cols, name="input_map")
    hands = viewer.body.hand_position(np.asarray(w_out, dtype=float), clip=True)
    viewer.lattice(hands, model.output_map.rows, model.output_map.cols, name="output_map",
                   color=OUTPUT_LATTICE_COLOR)


# ----------------------------------------------------------------- pointing
def read_pointing(directory: Path) -> dict[str, np.ndarray]:
    """The columns of ``directory/pointing.csv`` that the view needs, as float arrays.

    Rows whose target or ``som15`` posture is not finite are dropped.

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
        missing = [c for c in POINTING_COLUMNS if c not in (reader.fieldnames or ())]
        if missing:
            raise EvalInputError(f"{str(path)!r} lacks the column(s) {missing}")
        rows = list(reader)
    try:
        cols = {c: np.array([float(r[c]) for r in rows]) for c in POINTING_COLUMNS}
    except (TypeError, ValueError) as exc:
        raise EvalInputError(f"{str(path)!r} holds a value that is not a number: {exc}") from None
    target = np.stack([cols["target_x_m"], cols["target_y_m"], cols["target_z_m"]], axis=1)
    q = np.stack([cols[f"{POINTING_TAG}_q{k}"] for k in range(4)], axis=1)
    ok = np.isfinite(target).all(axis=1) & np.isfinite(q).all(axis=1) & np.isfinite(cols["t_s"])
    if not ok.any():
        raise EvalInputError(f"{str(path)!r} has no row with a finite target and posture")
    return {"t_s": cols["t_s"][ok], "target_m": target[ok], "q_arm": q[ok],
            "reachable": cols["reachable"][ok] > 0.5}


def draw_pointing(viewer, run: dict[str, np.ndarray]) -> None:
    """The som15 postures animated with the target and the ray; the target path by reachability."""
    colors = np.where(run["reachable"][:, None], REACHABLE_COLOR, MISSED_COLOR)
    viewer.points(run["target_m"], colors, name="target_path", size=0.006)
    viewer.animate(run["q_arm"], fps=_fps(run["t_s"]), target_seq=run["target_m"], clip=True)


def _fps(t_s: np.ndarray) -> float:
    """Frames per second from frame times (30 for a single frame), within [1, 120]."""
    dt = np.diff(np.asarray(t_s, dtype=float))
    dt = dt[np.isfinite(dt) & (dt > 0)]
    return 30.0 if len(dt) == 0 else float(np.clip(1.0 / np.median(dt), 1.0, 120.0))
