"""The ``nao-pointing`` command line: one thin module per sub-command.

Each sub-command lives in its own module of this package (``babble``,
``bench``, ``evaluate``, ``reproduce``, ``study``, ``sweep``, ``train``,
``view``) and exposes ``register(subparsers)``, which adds its parser and sets
``func`` to a callable taking the parsed arguments and returning an exit
status. A command parses its flags, calls the library and prints: results on
stdout, progress on stderr. :func:`main` is the one boundary: a bad flag (the
parser's error) and the packages' own exceptions are one line starting
``nao-pointing: error:`` and exit status 2; Ctrl-C at any moment is one line
and exit status 130; any other exception is an internal error, one line naming
the file that holds its traceback and exit status 1 (``--debug`` shows the
traceback instead). Modules starting with ``_`` are helpers shared by the
commands (:mod:`eval.cli._options`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import signal
import sys
import tempfile
import traceback
from collections.abc import Sequence
from typing import TextIO

from eval import interrupts
from eval.interrupts import InterruptWatch

#: Exit status of a bad input (a flag, a file, a value the packages refuse).
EXIT_USAGE = 2
#: Exit status of an unexpected internal error.
EXIT_INTERNAL = 1
#: Exit status after Ctrl-C (128 + SIGINT), as a shell reports it.
EXIT_INTERRUPTED = 130
#: The prefix of the file an internal error's traceback is written to (in the temp folder).
TRACEBACK_PREFIX = "nao-pointing-traceback-"


class CliParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr and exit status 2.

    argparse prints the usage and then the error; here the error alone, with a
    pointer to ``--help``, so that every bad input reads the same.
    """

    def error(self, message: str) -> None:  # noqa: D102 (argparse's)
        see = f"; see {self.prog} --help"
        self.exit(EXIT_USAGE, f"nao-pointing: error: {one_line(message)}{see}\n")


def one_line(text: object) -> str:
    """``str(text)`` with its whitespace runs (newlines included) made single spaces."""
    return " ".join(str(text).split())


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
    from nao_kin.files import package_version

    parser = CliParser(
        prog="nao-pointing",
        description="Pointing from motor babbling on a body with an arm and a head camera "
        "(the Nao of the paper, or another of the registry: --robot): babble, train, "
        "evaluate, reproduce the paper, benchmark and view.",
    )
    parser.add_argument("--version", action="version",
                        version=f"nao-pointing {package_version()}",
                        help="print the version and exit")
    parser.add_argument("--debug", action="store_true",
                        help="on an internal error, show the traceback (by default it is "
                        "written to a file in the temporary folder)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in command_names():
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def report_internal_error(exc: BaseException, *, debug: bool = False,
                          stream: TextIO | None = None) -> int:
    """Report an unexpected exception in one line; returns :data:`EXIT_INTERNAL`.

    Parameters
    ----------
    exc : BaseException
        The exception (with its traceback).
    debug : bool
        Print the full traceback on ``stream`` instead of writing it to a file.
    stream : file, optional
        Where the line goes; ``sys.stderr`` by default.

    Notes
    -----
    Without ``debug`` the traceback goes to a new file
    ``nao-pointing-traceback-*.txt`` of :func:`tempfile.gettempdir` and the
    line ``nao-pointing: internal error: TYPE: MESSAGE (full traceback in PATH)``
    names it. If that file cannot be written the line says so and suggests
    ``--debug``.
    """
    stream = sys.stderr if stream is None else stream
    text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    what = f"{type(exc).__name__}: {one_line(exc)}" if str(exc) else type(exc).__name__
    if debug:
        stream.write(text)
        print(f"nao-pointing: internal error: {what}", file=stream)
        return EXIT_INTERNAL
    try:
        fd, path = tempfile.mkstemp(prefix=TRACEBACK_PREFIX, suffix=".txt", text=True)
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        where = f"full traceback in {path}"
    except OSError as write_error:
        where = f"the traceback could not be written ({one_line(write_error)}); rerun with --debug"
    print(f"nao-pointing: internal error: {what} ({where})", file=stream)
    return EXIT_INTERNAL


def report_interrupt(stream: TextIO | None = None) -> int:
    """Say ``nao-pointing: interrupted``; returns :data:`EXIT_INTERRUPTED`.

    A second Ctrl-C while the program winds down is ignored from here on, so
    that it cannot print a traceback of its own.
    """
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread: nothing to silence
        pass
    print("nao-pointing: interrupted", file=sys.stderr if stream is None else stream)
    return EXIT_INTERRUPTED


def _check_version_alone(parser: argparse.ArgumentParser, argv: Sequence[str]) -> None:
    """Refuse ``--version`` beside anything but ``--debug`` (argparse would print and exit 0)."""
    top = []
    for token in argv:
        if not token.startswith("-"):
            top.append(token)  # the command (or a stray word): nothing after it is ours
            break
        top.append(token)
    if "--version" in top:
        others = [t for t in argv if t not in ("--version", "--debug")]
        if others:
            parser.error(f"--version takes no command or argument, got {' '.join(others)}")


def _option_action(parser: argparse.ArgumentParser, token: str) -> argparse.Action | None:
    """The action ``token`` names in ``parser``: exactly, or as the unique prefix of a long flag."""
    actions = parser._option_string_actions
    if token in actions:
        return actions[token]
    if token.startswith("--") and "=" not in token:
        found = {actions[o] for o in actions if o.startswith(token)}
        if len(found) == 1:
            return found.pop()
    return None


def _looks_like_option(parser: argparse.ArgumentParser, token: str) -> bool:
    """Whether argparse would read ``token`` as a flag of ``parser`` (not as a value)."""
    if token == "-":  # a value (standard input)
        return False
    if token == "--" or (token.startswith("--") and "=" in token):
        return True
    if _option_action(parser, token) is not None:
        return True
    return not token.startswith("--") and token[:2] in parser._option_string_actions


def _subcommand(parser: argparse.ArgumentParser, token: str) -> argparse.ArgumentParser | None:
    """The sub-command parser ``token`` names in ``parser``, if any."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) and token in action.choices:
            return action.choices[token]
    return None


def attach_dash_values(parser: argparse.ArgumentParser, argv: Sequence[str]) -> list[str]:
    """``argv`` with ``--flag -VALUE`` written ``--flag=-VALUE`` where ``-VALUE`` is a value.

    argparse reads a token starting with ``-`` after a flag as another flag
    (``--map -3x5``: "expected one argument"), except for plain negative
    numbers; joined, the value reaches the flag's own check ("argument
    --map: ..."). A flag is joined when it takes one value (of the command
    it belongs to, abbreviations included) and the next token is not itself
    a flag of that command; everything after ``--`` is left as it is.
    """
    out: list[str] = []
    current = parser
    tokens = list(argv)
    k = 0
    while k < len(tokens):
        token = tokens[k]
        if token == "--":
            out += tokens[k:]
            break
        sub = _subcommand(current, token)
        if sub is not None:
            current = sub
        else:
            action = _option_action(current, token) if token.startswith("-") else None
            nxt = tokens[k + 1] if k + 1 < len(tokens) else None
            if (action is not None and action.nargs is None and action.option_strings
                    and nxt is not None and nxt.startswith("-")
                    and not _looks_like_option(current, nxt)):
                out.append(f"{token}={nxt}")
                k += 2
                continue
        out.append(token)
        k += 1
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (see the module's docstring).

    ``SystemExit`` from the parser (``--help``, ``--version``, a bad flag:
    already one line) passes through.
    """
    args_list = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in args_list
    with InterruptWatch() as interrupt:
        return _run(args_list, debug, interrupt)


def _run(args_list: list[str], debug: bool, interrupt: InterruptWatch) -> int:
    """Parse and run one command under :func:`main`'s error boundary."""
    try:
        try:
            parser = build_parser()
            interrupts.check()  # a Ctrl-C an import swallowed
            _check_version_alone(parser, args_list)
            args = parser.parse_args(attach_dash_values(parser, args_list))
            status = int(args.func(args) or 0)
            interrupts.check()  # swallowed after the last safe point: still not a success
            return status
        except KeyboardInterrupt:
            return report_interrupt()
        except Exception as exc:
            if interrupt.seen:  # a library turned the Ctrl-C into another error
                return report_interrupt()
            try:
                ours = isinstance(exc, _package_errors())
            except Exception:  # the packages cannot even be imported: internal
                ours = False
            if not ours:
                return report_internal_error(exc, debug=debug)
            print(f"nao-pointing: error: {one_line(exc)}", file=sys.stderr)
            return EXIT_USAGE
    except KeyboardInterrupt:  # a Ctrl-C while reporting
        return report_interrupt()


__all__ = [
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "EXIT_USAGE",
    "TRACEBACK_PREFIX",
    "CliParser",
    "attach_dash_values",
    "build_parser",
    "command_names",
    "main",
    "one_line",
    "report_internal_error",
    "report_interrupt",
]
