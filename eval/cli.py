"""The ``nao-pointing`` command line.

Each sub-command lives in its own module of :mod:`eval.commands` and exposes
``register(subparsers)``; this module discovers them, parses the arguments and
maps the packages' own exceptions to a one-line message and exit status 2.
Results go to stdout, progress to stderr.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence

import eval.commands

EXIT_USAGE = 2


def _package_errors() -> tuple[type[BaseException], ...]:
    """The base exception of every package; imported lazily to keep start-up light."""
    from babbling.errors import BabblingError
    from eval.errors import EvalError
    from nao_kin.errors import NaoKinError
    from som.errors import SomError

    return (NaoKinError, BabblingError, SomError, EvalError)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command of :mod:`eval.commands`."""
    parser = argparse.ArgumentParser(
        prog="nao-pointing",
        description="Pointing from motor babbling on a Nao robot: babble, train, "
        "evaluate, reproduce the paper, benchmark and view.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for info in sorted(pkgutil.iter_modules(eval.commands.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"eval.commands.{info.name}")
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except _package_errors() as exc:
        print(f"nao-pointing: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("nao-pointing: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
