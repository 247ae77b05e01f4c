"""``nao-pointing babble``: simulate a babbling session and save it as a dataset."""

from __future__ import annotations

import argparse
import time

import numpy as np

import eval.experiments.paper as paper
from eval.cli._options import default_help
from eval.progress import Progress


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``babble`` sub-command."""
    from babbling.strategies import strategy_names

    p = sub.add_parser(
        "babble",
        help="simulate the Nao babbling with its left arm and save the dataset (Parquet)",
        description="Simulates a motor-babbling session: the left arm babbles, the head tracks "
        "the marker on the hand, the bottom camera detects it with noise and dropout. Prints "
        "frames, detections, detection rate and the workspace covered; writes every frame "
        "(and the config and seed) to a Parquet file.",
    )
    p.add_argument("--minutes", type=float, default=paper.TRAIN_MINUTES,
                   help=default_help("session length in minutes", paper.TRAIN_MINUTES,
                                     f"the paper's training set; its test set: "
                                     f"{paper.TEST_MINUTES:g}"))
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--strategy", default=paper.STRATEGY, choices=strategy_names(),
                   help=default_help("babbling strategy", paper.STRATEGY, "the paper's"))
    p.add_argument("--out", default=None, help="Parquet file to write (default: do not save)")
    p.add_argument("--robot", default="nao", choices=["nao", "romeo"],
                   help="body (default nao); romeo: Romeo's left arm from example-robot-data "
                   "under a fixed camera (random-walk babbling; see docs/beyond.md)")
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Generate, save, and print the summary on stdout."""
    from babbling.session import STAGES, babble

    if args.robot != "nao":
        return run_body(args)
    steps = len(STAGES) + (1 if args.out else 0)
    started: list[str] = []
    with Progress(steps, "babbling", enabled=not args.quiet) as bar:

        def stage(name: str) -> None:
            if started:
                bar.update(1)
            started.append(name)
            bar.label = f"babbling: {name:<10}"

        t0 = time.perf_counter()
        dataset = babble(args.minutes, args.seed, args.strategy, progress=stage)
        bar.update(1)
        elapsed = time.perf_counter() - t0
        if args.out:
            bar.label = "babbling: saving    "
            dataset.save(args.out)
            bar.update(1)
    print(format_summary(dataset, args, elapsed))
    return 0


def workspace_lines(lo_m: np.ndarray, hi_m: np.ndarray) -> list[str]:
    """The summary's workspace lines: the detections' bounding box per axis, mm."""
    lines = []
    for axis, lo, hi in zip("xyz", lo_m, hi_m, strict=True):
        label = "workspace (mm)    " if axis == "x" else " " * 18
        lines.append(f"{label}{axis} {1000 * lo:7.1f} .. {1000 * hi:7.1f}")
    return lines


def format_summary(dataset, args: argparse.Namespace, elapsed_s: float) -> str:
    """The one-screen summary of a session."""
    s = dataset.summary()
    lost = {k: v for k, v in s.status_counts.items() if k != "DETECTED"}
    lines = [
        f"babbling session  strategy {args.strategy}, {args.minutes:g} min, seed {args.seed}",
        f"frames            {s.n_frames:,} at {dataset.config.frame_rate_hz:g} Hz "
        f"({s.duration_s:.1f} s)",
        f"detections        {s.n_detections:,}",
        f"detection rate    {100 * s.detection_rate:.1f} %",
        "frames lost       " + (", ".join(f"{k.lower()} {v:,}" for k, v in lost.items()) or "none"),
    ]
    if s.n_detections:
        lines += workspace_lines(s.bbox_min_m, s.bbox_max_m)
    lines.append(f"occupied voxels   {s.n_voxels_1cm:,} of 1 cm")
    lines.append(f"generated in      {elapsed_s:.2f} s")
    if args.out:
        lines.append(f"written to        {args.out}")
    return "\n".join(lines)


def run_body(args: argparse.Namespace) -> int:
    """``--robot NAME`` other than the Nao: babble on a built-in arm body and print a summary.

    Raises
    ------
    EvalInputError
        With ``--out``: the dataset files name the Nao's joints.
    """
    from babbling.bodies import babble_body
    from eval.errors import EvalInputError
    from nao_kin.bodies import load_body

    if args.out:
        raise EvalInputError(f"--out is not supported with --robot {args.robot}: the Parquet "
                             "schema names the Nao's joints")
    t0 = time.perf_counter()
    session = babble_body(load_body(args.robot), args.minutes, args.seed)
    lines = [
        f"babbling session  robot {args.robot}, random walk, {args.minutes:g} min, "
        f"seed {args.seed}",
        f"frames            {session.n_frames:,} at {session.frame_rate_hz:g} Hz",
        f"detections        {session.X.shape[0]:,}",
        f"detection rate    {100 * session.detection_rate:.1f} %",
        *workspace_lines(np.nanmin(session.X, axis=0), np.nanmax(session.X, axis=0)),
        f"occupied voxels   {session.n_voxels():,} of 1 cm",
        f"generated in      {time.perf_counter() - t0:.2f} s",
    ]
    print("\n".join(lines))
    return 0
