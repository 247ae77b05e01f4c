"""``nao-pointing study``: readouts, growth, goal babbling, other bodies: measured, written up."""

from __future__ import annotations

import argparse

import eval.experiments.paper as paper
from eval.cli import _types
from eval.cli._options import (
    add_map_option,
    add_result_folder_options,
    add_robot_option,
    default_help,
)
from eval.experiments.defaults import GROWTH_FROM, STUDY_SEED
from som.defaults import PAPER_ITERATIONS


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``study`` sub-command."""
    p = sub.add_parser(
        "study",
        help="compare readouts, map growth, goal vs random babbling, and other bodies",
        description="Runs the comparisons beyond the paper (docs/beyond.md) for each map "
        f"size, on the body of --robot: every readout of one trained pair, a "
        f"{GROWTH_FROM.label} pair grown to the size against one trained from scratch, goal "
        "vs random babbling at equal numbers of samples; and on each body of --bodies, the "
        "readouts against that body's own IK. Writes tables, figures, results.json and "
        "README.md.",
    )
    add_result_folder_options(p, "study")
    p.add_argument("--seed", type=_types.seed, default=STUDY_SEED,
                   help=default_help(f"the one seed, 0..{_types.MAX_SEED}", STUDY_SEED))
    add_robot_option(p)
    from nao_kin.bodies import available_bodies

    p.add_argument("--bodies", default=None, metavar="NAME[,NAME...]",
                   type=_types.names(available_bodies(), "body", none_ok=True),
                   help="the other bodies compared with their own IK (default: every "
                   "registered body but --robot; '' for none)")
    p.add_argument("--minutes", type=_types.minutes, default=paper.TRAIN_MINUTES,
                   help=default_help("training session length, every body",
                                     paper.TRAIN_MINUTES, "the paper's"))
    add_map_option(p, paper.MAP_SIZES[-1:], many=True, aliases=("--size",),
                   what=f", each at least {GROWTH_FROM.label}", parse=True)
    p.add_argument("--iterations", type=_types.count(2, what="the number of online iterations"),
                   default=PAPER_ITERATIONS,
                   help=default_help("online iterations per model", PAPER_ITERATIONS,
                                     "the paper's"))
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the study and print its findings."""
    from eval.cli._memory import check_memory_of_study
    from eval.errors import EvalInputError
    from eval.experiments.study import StudyConfig, run_study, stdout_text

    small = [m.label for m in args.map if m.rows < GROWTH_FROM.rows or m.cols < GROWTH_FROM.cols]
    if small:
        raise EvalInputError(f"--map: each size is at least {GROWTH_FROM.label} (growth starts "
                             f"there), got {', '.join(small)}")
    cfg = StudyConfig(seed=args.seed, robot=args.robot, bodies=args.bodies,
                      train_minutes=args.minutes, maps=args.map, n_iterations=args.iterations)
    check_memory_of_study(cfg, force=args.force)
    print(stdout_text(run_study(cfg, args.out, progress=not args.quiet, force=args.force)),
          end="")
    return 0
