"""``nao-pointing reproduce``: rebuild the paper's results from nothing."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``reproduce`` sub-command."""
    p = sub.add_parser(
        "reproduce",
        help="rebuild the paper's Table 1 and pointing experiment, with the IK beside them",
        description="Babbles a 40-minute training and a 30-minute test session, trains 5x5 "
        "and 15x15 models on 1%%, 10%% and 100%% of the data, writes Table 1, runs the "
        "pointing experiment, draws the figures and writes a report page.",
    )
    p.add_argument("--out", default="report", help="output folder (default: report/)")
    p.add_argument("--seed", type=int, default=0, help="the one seed (default 0)")
    p.add_argument("--train-minutes", type=float, default=40.0,
                   help="training session length (default 40, the paper's)")
    p.add_argument("--test-minutes", type=float, default=30.0,
                   help="test session length (default 30, the paper's)")
    p.add_argument("--iterations", type=int, default=20000,
                   help="online training iterations per model (default 20000, the paper's)")
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the reproduction, print Table 1 and the pointing summary."""
    from eval.experiments.reproduce import ReproduceConfig, reproduce, stdout_text

    config = ReproduceConfig(seed=args.seed, train_minutes=args.train_minutes,
                             test_minutes=args.test_minutes, n_iterations=args.iterations)
    result = reproduce(config, args.out, progress=not args.quiet)
    print(stdout_text(result), end="")
    return 0
