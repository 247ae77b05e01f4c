"""``nao-pointing evaluate``: the metrics of a saved model (or the body's IK) on a saved dataset."""

from __future__ import annotations

import argparse
import json

from eval.cli._options import add_dataset_option, add_robot_option, resolve_robot
from eval.cli._types import input_file


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``evaluate`` sub-command."""
    p = sub.add_parser(
        "evaluate",
        help="quantization, reach and pointing errors of a model (or the IK) on a dataset",
        description="Presents the dataset's marker positions to a saved model (or to the "
        "body's IK with --ik: analytic for the Nao, numerical for the other bodies) and "
        "prints mean, SD and n of the quantization error (mm), the reach error (mm, marker "
        "at the predicted posture) and the pointing angle (deg). The body is the one the "
        "dataset names; the model must be of the same body.",
    )
    add_dataset_option(p)
    add_robot_option(p, unset=True, unset_default="the body the dataset names")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--model", type=input_file, metavar="F",
                   help="model file (nao-pointing train)")
    g.add_argument("--ik", action="store_true",
                   help="evaluate the body's IK instead (analytic for the Nao, numerical "
                   "for the others)")
    p.add_argument("--json", action="store_true",
                   help="print JSON: the body's name and each metric's summary")
    p.add_argument("--force", action="store_true",
                   help="load a model past the soft memory bound (docs/limits.md)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Evaluate and print the metrics."""
    from babbling import BabblingDataset
    from eval.cli._memory import check_model_file
    from eval.cli._paths import require_detections
    from eval.experiments.metrics import METRICS, ik_errors, model_errors
    from eval.experiments.training import check_layout, load_model
    from nao_kin.bodies import get_body

    if args.model is not None:
        check_model_file(args.model, force=args.force)
    data = BabblingDataset.load(args.dataset)
    require_detections(data, args.dataset, "to evaluate on")
    model, model_layout = (None, None) if args.ik else load_model(args.model)
    named = {f"dataset {args.dataset!r}": data.body_name}
    if model_layout is not None:
        named[f"model {args.model!r}"] = model_layout.name
    body = get_body(resolve_robot(args.robot, named))
    check_layout(data.layout, body, f"dataset {args.dataset!r}")
    if model_layout is not None:
        check_layout(model_layout, body, f"model {args.model!r}")
    if args.ik:
        errors, _ = ik_errors(body, data.X)
    else:
        errors = model_errors(body, model, data.X)
    summaries = errors.summaries()
    if args.json:
        print(json.dumps({"body": body.name, **{k: (None if v is None else v.to_dict())
                                                for k, v in summaries.items()}}, indent=2))
        return 0
    print(f"{'body':<16} {body.name}")
    for name in METRICS:
        s = summaries[name]
        print(f"{name:<16} {'n/a (no map)' if s is None else str(s)}")
    return 0
