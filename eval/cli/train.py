"""``nao-pointing train``: train the paper's model on a saved babbling dataset."""

from __future__ import annotations

import argparse

import eval.experiments.paper as paper
from eval.cli import _types
from eval.cli._options import (
    add_dataset_option,
    add_force_option,
    add_map_option,
    add_robot_option,
    default_help,
    resolve_robot,
)
from som.defaults import MODEL_READOUTS, PAPER_ITERATIONS, PAPER_READOUT


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``train`` sub-command."""
    p = sub.add_parser(
        "train",
        help="train a pair of maps with Hebbian links on a body's dataset and save the model",
        description="Trains the paper's model (input map of marker positions, output map of "
        "arm postures, Hebbian links) on a dataset written by `nao-pointing babble` and "
        "saves it as .npz with JSON metadata, which names the dataset's body and its joints.",
    )
    add_dataset_option(p)
    add_robot_option(p, unset=True, unset_default="the body the dataset names")
    p.add_argument("--out", required=True, type=_types.out_name,
                   help="model file to write (.npz), atomically; an existing file that is not "
                   "a model is refused (--force)")
    add_force_option(p, "replace an --out file that is not a model")
    add_map_option(p, paper.MAP_SIZES[-1], many=False, what=" of both maps", parse=True)
    p.add_argument("--fraction", type=_types.fraction, default=1.0,
                   help=default_help("train on the first fraction of the detections, in (0, 1]",
                                     1.0))
    p.add_argument("--iterations", type=_types.count(what="the number of online iterations"),
                   default=PAPER_ITERATIONS,
                   help=default_help("online iterations", PAPER_ITERATIONS,
                                     "the paper's"))
    readouts = sorted(MODEL_READOUTS)
    p.add_argument("--readout", default=PAPER_READOUT, choices=readouts,
                   help=f"readout of the output map: one of {', '.join(readouts)} "
                   f"(default {PAPER_READOUT}, the paper's)")
    p.add_argument("--seed", type=_types.seed, default=0,
                   help=f"random seed, 0..{_types.MAX_SEED} (default 0)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load, train, save, print a one-line summary."""
    from babbling import BabblingDataset
    from babbling.schema import read_metadata
    from eval.cli._memory import check_pair
    from eval.cli._paths import check_out_file, is_model_file, require_detections
    from eval.experiments.training import save_model, train_pair
    from som import TrainingConfig

    size = args.map
    out = check_out_file(args.out, what="a model written by nao-pointing train",
                         ours=is_model_file, force=args.force)
    layout = read_metadata(args.dataset)["layout"]
    check_pair(size, len(layout.arm_joints), args.iterations, force=args.force)
    data = BabblingDataset.load(args.dataset)
    require_detections(data, args.dataset, "to train on")
    data = data.first_fraction(args.fraction)
    body = resolve_robot(args.robot, {f"dataset {args.dataset!r}": data.body_name})
    model = train_pair(data.X, data.Y, size, seed=args.seed,
                       training=TrainingConfig(n_iterations=args.iterations),
                       association_options={"readout": args.readout})
    path = save_model(model, out, data.layout)
    qe_mm = 1000.0 * float(model.input_distance(data.X).mean())
    print(f"trained {size.label} for body {body} on {data.n_detections:,} samples; "
          f"training quantization error {qe_mm:.2f} mm; wrote {path}")
    return 0
