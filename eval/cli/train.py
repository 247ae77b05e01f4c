"""``nao-pointing train``: train the paper's model on a saved babbling dataset."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``train`` sub-command."""
    p = sub.add_parser(
        "train",
        help="train a pair of maps with Hebbian links on a dataset and save the model",
        description="Trains the paper's model (input map of marker positions, output map of "
        "arm postures, Hebbian links) on a dataset written by `nao-pointing babble` and "
        "saves it as .npz with JSON metadata.",
    )
    p.add_argument("--dataset", required=True, help="Parquet dataset (nao-pointing babble)")
    p.add_argument("--out", required=True, help="model file to write (.npz)")
    p.add_argument("--map", default="15x15", help="map size ROWSxCOLS (default 15x15)")
    p.add_argument("--fraction", type=float, default=1.0,
                   help="train on the first fraction of the detections (default 1.0)")
    p.add_argument("--iterations", type=int, default=20000,
                   help="online iterations (default 20000, the paper's)")
    p.add_argument("--readout", default="winner", help="readout: winner (paper) or weighted")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load, train, save, print a one-line summary."""
    from babbling import BabblingDataset
    from eval.experiments.training import parse_map_size, train_pair

    rows, cols = parse_map_size(args.map)
    data = BabblingDataset.load(args.dataset).first_fraction(args.fraction)
    model = train_pair(data.X, data.Y, rows, cols, seed=args.seed,
                       n_iterations=args.iterations,
                       association_options={"readout": args.readout})
    path = model.save(Path(args.out))
    qe_mm = 1000.0 * float(model.input_distance(data.X).mean())
    print(f"trained {args.map} on {data.n_detections:,} samples; "
          f"training quantization error {qe_mm:.2f} mm; wrote {path}")
    return 0
