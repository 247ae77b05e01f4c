"""``nao-pointing evaluate``: the metrics of a saved model (or the IK) on a saved dataset."""

from __future__ import annotations

import argparse
import json

from eval.cli._options import add_dataset_option


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``evaluate`` sub-command."""
    p = sub.add_parser(
        "evaluate",
        help="quantization, reach and pointing errors of a model on a dataset",
        description="Presents the dataset's marker positions to a saved model (or to the "
        "analytic IK with --ik) and prints mean, SD and n of the quantization error (mm), "
        "the reach error (mm, marker at the predicted posture) and the pointing angle (deg).",
    )
    add_dataset_option(p)
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--model", help="model file (nao-pointing train)")
    g.add_argument("--ik", action="store_true", help="evaluate the analytic IK instead")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Evaluate and print the metrics."""
    from babbling import BabblingDataset
    from eval.experiments.metrics import METRICS, ik_errors, model_errors
    from nao_kin import NaoModel
    from som import HebbianAssociation

    nao = NaoModel.load()
    X = BabblingDataset.load(args.dataset).X
    if args.ik:
        errors, _ = ik_errors(nao, X)
    else:
        errors = model_errors(nao, HebbianAssociation.load(args.model), X)
    summaries = errors.summaries()
    if args.json:
        print(json.dumps({k: (None if v is None else v.to_dict()) for k, v in summaries.items()},
                         indent=2))
        return 0
    for name in METRICS:
        s = summaries[name]
        print(f"{name:<16} {'n/a (no map)' if s is None else str(s)}")
    return 0
