"""``nao-pointing study``: readouts, growth, goal babbling and Romeo, measured and written up."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``study`` sub-command."""
    p = sub.add_parser(
        "study",
        help="compare readouts, map growth, goal vs random babbling, and Romeo's arm",
        description="Runs the comparisons beyond the paper (docs/beyond.md): every readout of "
        "one trained pair, a 5x5 pair grown to the large size against one trained from "
        "scratch, goal vs random babbling at equal numbers of samples, and Romeo's left arm "
        "against a numerical IK. Writes tables, figures, results.json and README.md.",
    )
    p.add_argument("--out", default="study", help="output folder (default: study/)")
    p.add_argument("--seed", type=int, default=0, help="the one seed (default 0)")
    p.add_argument("--minutes", type=float, default=40.0,
                   help="training session length, Nao and Romeo (default 40)")
    p.add_argument("--size", type=int, default=15, help="large map size (default 15: 15x15)")
    p.add_argument("--iterations", type=int, default=20000,
                   help="online iterations per model (default 20000)")
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the study and print its findings."""
    from eval.experiments.study import StudyConfig, run_study, stdout_text

    cfg = StudyConfig(seed=args.seed, train_minutes=args.minutes,
                      size=args.size, n_iterations=args.iterations)
    print(stdout_text(run_study(cfg, args.out, progress=not args.quiet)), end="")
    return 0
