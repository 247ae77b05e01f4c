"""``nao-pointing babble``: simulate a babbling session and save it as a dataset."""

from __future__ import annotations

import argparse
import time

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
    p.add_argument("--minutes", type=float, default=40.0,
                   help="session length in minutes (default 40; the paper's test set: 30)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--strategy", default="random_targets", choices=strategy_names(),
                   help="babbling strategy (default random_targets, the paper's)")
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
        from eval.bodies import run_babble

        return run_babble(args)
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
        for axis, lo, hi in zip("xyz", s.bbox_min_m, s.bbox_max_m, strict=True):
            label = "workspace (mm)    " if axis == "x" else " " * 18
            lines.append(f"{label}{axis} {1000 * lo:7.1f} .. {1000 * hi:7.1f}")
    lines.append(f"occupied voxels   {s.n_voxels_1cm:,} of 1 cm")
    lines.append(f"generated in      {elapsed_s:.2f} s")
    if args.out:
        lines.append(f"written to        {args.out}")
    return "\n".join(lines)
