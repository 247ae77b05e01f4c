"""``nao-pointing reproduce``: rebuild the paper's results from nothing."""

from __future__ import annotations

import argparse
import gc

import eval.experiments.paper as paper
from babbling.defaults import PERSON_DURATION_S
from eval.cli import _types
from eval.cli._options import (
    DeprecatedAlias,
    add_arm_motion_option,
    add_map_option,
    add_result_folder_options,
    add_robot_option,
    default_help,
)
from eval.experiments.defaults import DEFAULT_PRESET, PRESETS
from eval.experiments.seeds import DEFAULT_SEEDS, seeds_text
from som.defaults import PAPER_ITERATIONS


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``reproduce`` sub-command."""
    p = sub.add_parser(
        "reproduce",
        help="rebuild the paper's Table 1 and pointing experiment, with the IK beside them",
        description=f"For each seed (default {seeds_text(DEFAULT_SEEDS)}, in parallel over "
        f"the cores), babbles a {paper.TRAIN_MINUTES:g}-minute training and a "
        f"{paper.TEST_MINUTES:g}-minute test session, trains a model per map size on "
        + ", ".join(f"{f:.0%}" for f in paper.FRACTIONS)
        + " of the data (and on a random subsample as large as the first share, a control), "
        "writes Table 1 over seeds, runs the pointing experiment (the largest map "
        "drives the arm, the smallest is logged beside it), tests the paper's claims over "
        "the seeds, draws the figures and writes a report page, on the body of --robot. "
        "The defaults are the paper's; on a body other than the Nao its own IK is the "
        "baseline, the person's distances scale with its arm, and there are no paper "
        "figures to compare with.",
    )
    add_result_folder_options(p, "report")
    p.add_argument("--seeds", default=seeds_text(DEFAULT_SEEDS), metavar="SEEDS",
                   type=_types.seeds,
                   help=default_help("the seeds: a range 0-9, a list 0,3,5 or one seed 7",
                                     seeds_text(DEFAULT_SEEDS)))
    p.add_argument("--seed", dest="seeds", metavar="N", action=DeprecatedAlias, new="--seeds",
                   type=_types.seeds,
                   help="deprecated spelling of --seeds N (one seed)")
    p.add_argument("--jobs", type=_types.jobs(), default=None, metavar="N",
                   help="worker processes over the seeds (default: every core); the results "
                   "do not depend on it")
    add_robot_option(p)
    add_map_option(p, paper.MAP_SIZES, many=True, what=", at least two different ones",
                   parse=True)
    p.add_argument("--train-minutes", type=_types.minutes, default=paper.TRAIN_MINUTES,
                   help=default_help("training session length", paper.TRAIN_MINUTES,
                                     "the paper's"))
    p.add_argument("--test-minutes", type=_types.minutes, default=paper.TEST_MINUTES,
                   help=default_help("test session length", paper.TEST_MINUTES,
                                     "the paper's"))
    p.add_argument("--iterations", type=_types.count(what="the number of online iterations"),
                   default=PAPER_ITERATIONS,
                   help=default_help("online training iterations per model",
                                     PAPER_ITERATIONS, "the paper's"))
    p.add_argument("--pointing-frames", default=None,
                   type=_types.count(2, _types.MAX_POINTING_FRAMES,
                                     "the number of pointing frames"),
                   help=default_help("frames the pointing experiment logs over its "
                                     f"{PERSON_DURATION_S:g} s",
                                     None, "the paper's t(1400)"))
    add_arm_motion_option(p)
    p.add_argument("--preset", default=DEFAULT_PRESET, metavar="NAME", choices=PRESETS,
                   help=f"the settings the paper leaves unstated: one of {', '.join(PRESETS)} "
                   f"(default {DEFAULT_PRESET}; docs/sensitivity.md)")
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=run)


def freeze_imports() -> None:
    """Keep what is imported so far (numba, Pinocchio, ...) out of the garbage collector's scans.

    Those objects live until the process ends; without this each full
    collection walks all of them again (~0.1 s each on the 2-core machine,
    a few per run). Results do not change.
    """
    gc.freeze()


def run(args: argparse.Namespace) -> int:
    """Run the reproduction, print Table 1 and the pointing summary."""
    from eval.cli._memory import check_runs, runs_bytes
    from eval.errors import EvalInputError
    from eval.experiments.reproduce import ReproduceConfig, reproduce, stdout_text
    from nao_kin.bodies import get_body

    freeze_imports()
    if len(args.map) < 2:
        raise EvalInputError(f"--map: reproduce needs at least two different sizes (the small "
                             f"and the large map), got {','.join(m.label for m in args.map)}")
    config = ReproduceConfig(seeds=args.seeds, robot=args.robot, train_minutes=args.train_minutes,
                             test_minutes=args.test_minutes, n_iterations=args.iterations,
                             maps=args.map,
                             person=ReproduceConfig().person.replace(
                                 n_frames=args.pointing_frames),
                             preset=args.preset, arm_motion=args.arm_motion)
    body = get_body(args.robot)
    largest = max(args.map, key=lambda m: m.rows * m.cols)
    per_seed = runs_bytes((*args.map, largest), len(body.arm_joints), args.iterations,
                          (args.train_minutes, args.test_minutes), body)
    check_runs(f"--map {','.join(m.label for m in args.map)} --train-minutes "
               f"{args.train_minutes:g} --test-minutes {args.test_minutes:g}", per_seed,
               len(args.seeds), args.jobs, force=args.force)
    result = reproduce(config, args.out, progress=not args.quiet, jobs=args.jobs,
                       force=args.force)
    print(stdout_text(result), end="")
    return 0
