"""The ``nao-pointing`` command line: one thin module per sub-command.

Each sub-command lives in its own module of this package (``babble``,
``bench``, ``evaluate``, ``reproduce``, ``study``, ``sweep``, ``train``,
``view``) and exposes ``register(subparsers)``, which adds its parser and sets
``func`` to a callable taking the parsed arguments and returning an exit
status. A command parses its flags, calls the library and prints: results on
stdout, progress on stderr. :func:`main` maps the packages' own exceptions to
a one-line message and exit status 2. Modules starting with ``_`` are helpers
shared by the commands (:mod:`eval.cli._options`).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence

EXIT_USAGE = 2


def _package_errors() -> tuple[type[BaseException], ...]:
    """The base exception of every package; imported lazily to keep start-up light."""
    from babbling.errors import BabblingError
    from eval.errors import EvalError
    from nao_kin.errors import NaoKinError
    from som.errors import SomError

    return (NaoKinError, BabblingError, SomError, EvalError)


def command_names() -> tuple[str, ...]:
    """The sub-commands: the modules of this package not starting with ``_``, sorted."""
    return tuple(sorted(info.name for info in pkgutil.iter_modules(__path__)
                        if not info.name.startswith("_")))


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command of :func:`command_names`."""
    parser = argparse.ArgumentParser(
        prog="nao-pointing",
        description="Pointing from motor babbling on a body with an arm and a head camera "
        "(the Nao of the paper, or another of the registry: --robot): babble, train, "
        "evaluate, reproduce the paper, benchmark and view.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in command_names():
        importlib.import_module(f"{__name__}.{name}").register(sub)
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


__all__ = ["EXIT_USAGE", "build_parser", "command_names", "main"]
