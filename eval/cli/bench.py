"""``nao-pointing bench``: time every hot path beside its obvious alternative."""

from __future__ import annotations

import argparse
import json

from eval.cli._options import comma_choices
from eval.progress import status


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``bench`` sub-command."""
    p = sub.add_parser(
        "bench",
        help="time the hot paths beside their obvious alternatives and print the ratios",
        description="Times each hot path (FK, babbling, SOM training, IK, ...) beside the "
        "obvious alternative in the same run, on the same data, and prints rates and ratios.",
    )
    from eval.bench import names as bench_names

    names = tuple(bench_names())
    p.add_argument("--only", default=None, metavar="NAME[,NAME...]",
                   help=f"benchmarks to run, comma-separated: {', '.join(names)} "
                   "(default: all)")
    p.add_argument("--quick", action="store_true",
                   help="small sizes, for a smoke test (figures are not meaningful)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the benchmarks and print the table (or JSON) on stdout."""
    from eval.bench import format_table, names, run_all
    from eval.errors import EvalInputError

    only = None
    if args.only is not None:  # checked here, before any timing: a status 2, not an exit
        try:
            only = comma_choices(tuple(names()), "benchmark")(args.only)
        except argparse.ArgumentTypeError as exc:
            raise EvalInputError(f"argument --only: {exc}") from None
    status("nao-pointing bench: timing (this takes a little while) ...")
    rows = run_all(only=only, quick=args.quick)
    if args.json:
        print(json.dumps([r.to_dict() for r in rows], indent=2))
    else:
        print(format_table(rows))
    return 0
