"""Flags shared by several commands: map sizes, the body, old spellings kept for one release."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Mapping, Sequence

from eval.experiments.defaults import ARM_MOTIONS, DEFAULT_ARM_MOTION
from som import MapSize

#: The body when ``--robot`` is not given: the paper's robot.
DEFAULT_ROBOT = "nao"


class DeprecatedAlias(argparse.Action):
    """An old spelling of a flag: stores into the new flag's ``dest`` and says so on stderr.

    The message names the new spelling; the alias goes in the next release.
    """

    def __init__(self, option_strings, dest, *, new: str, **kwargs) -> None:
        self.new = new
        super().__init__(option_strings, dest, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        print(f"nao-pointing: warning: {option_string} is deprecated and goes in the next "
              f"release; use {self.new}", file=sys.stderr)
        setattr(namespace, self.dest, values)


def add_map_option(parser: argparse.ArgumentParser, default, *, many: bool,
                   aliases: tuple[str, ...] = (), what: str = "", unset: bool = False,
                   parse: bool = False) -> None:
    """Add ``--map SIZE`` (or ``--map SIZE[,SIZE...]`` with ``many``) and its old spellings.

    With ``parse``, the parser checks the value (:func:`eval.cli._types.map_size`
    or ``map_sizes``: ``args.map`` is a :class:`som.MapSize` or a tuple of
    them, a bad size is "argument --map: ..."); without, the value stays text
    and the command parses it with :func:`eval.experiments.training.map_size`
    or ``map_sizes``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
    default : som.MapSize or sequence of som.MapSize
        Printed in the help text from the value.
    many : bool
        Whether the flag takes a comma list.
    aliases : tuple of str
        Old spellings (e.g. ``"--maps"``), each printing a deprecation line when used.
    what : str
        What the size is for, for the help text.
    unset : bool
        Leave ``args.map`` None when the flag is not given (the default is
        then the library's, e.g. a grid file's), still printing ``default``.
    """
    from eval.cli import _types

    sizes = (default,) if isinstance(default, MapSize) else tuple(default)
    text = ",".join(MapSize.parse(s).label for s in sizes)
    metavar = "SIZE[,SIZE...]" if many else "SIZE"
    kind = "map sizes" if many else "map size"
    checked = (_types.map_sizes if many else _types.map_size) if parse else None
    parser.add_argument("--map", default=None if unset else text, metavar=metavar,
                        type=checked,
                        help=f"{kind}{what}: ROWSxCOLS or a side, e.g. 15x15 or 15 "
                        f"(default {text})")
    for alias in aliases:
        parser.add_argument(alias, dest="map", metavar=metavar, action=DeprecatedAlias,
                            type=checked, new="--map", help="deprecated spelling of --map")


def add_robot_option(parser: argparse.ArgumentParser, *, unset: bool = False,
                     unset_default: str = "the body its input names") -> None:
    """Add ``--robot NAME``: a body of the registry (:func:`nao_kin.bodies.available_bodies`).

    Parameters
    ----------
    parser : argparse.ArgumentParser
    unset : bool
        Leave ``args.robot`` None when the flag is not given, for commands
        whose input already names its body (a dataset, a model); the command
        then takes the body from there (:func:`resolve_robot`), and an
        explicit ``--robot`` that disagrees is an error.
    unset_default : str
        With ``unset``, the help text's default (e.g. "the body the dataset names").
    """
    from nao_kin.bodies import available_bodies

    names = available_bodies()
    default = unset_default if unset else DEFAULT_ROBOT
    parser.add_argument("--robot", default=None if unset else DEFAULT_ROBOT, choices=names,
                        metavar="NAME",
                        help=f"the body: one of {', '.join(names)} (default {default}; "
                        "see docs/bodies.md)")


def resolve_robot(robot: str | None, named: Mapping[str, str | None],
                  default: str | None = None) -> str:
    """The body's name: ``--robot``, or the one the inputs name; all must agree.

    Parameters
    ----------
    robot : str or None
        ``args.robot`` (None when ``--robot`` was not given).
    named : mapping
        What names a body (e.g. ``"dataset 'a.parquet'"``) -> the name it
        gives (None for an input that names none).
    default : str, optional
        The name when neither ``--robot`` nor an input names one.

    Raises
    ------
    EvalInputError
        If two of them name different bodies, or none names one and there
        is no ``default``; one line saying which.
    """
    from eval.errors import EvalInputError

    given = {"--robot": robot, **named}
    given = {source: name for source, name in given.items() if name is not None}
    if len(set(given.values())) > 1:
        said = ", ".join(f"{source} says {name!r}" for source, name in given.items())
        raise EvalInputError(f"the inputs name different bodies: {said}; pass inputs of one "
                             "body (--robot can only confirm theirs)")
    if given:
        return next(iter(given.values()))
    if default is None:
        raise EvalInputError("no input names a body; pass --robot NAME")
    return default


def add_dataset_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--dataset F``: a babbling dataset written by ``nao-pointing babble``."""
    from eval.cli._types import input_file

    parser.add_argument("--dataset", required=True, metavar="F", type=input_file,
                        help="Parquet dataset (nao-pointing babble or import-log)")


def add_force_option(parser: argparse.ArgumentParser, what: str) -> None:
    """Add ``--force``: replace what ``--out`` names and pass the memory bound (docs/limits.md)."""
    parser.add_argument("--force", action="store_true",
                        help=f"{what}, and run past the soft memory bound "
                        "(docs/limits.md; never past the machine's memory)")


def add_result_folder_options(parser: argparse.ArgumentParser, default: str,
                              also: str = "") -> None:
    """Add ``--out DIR`` (a result folder, written all or nothing) and its ``--force``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
    default : str
        The folder when ``--out`` is not given.
    also : str
        What else ``--force`` replaces, for the help text (e.g. ``"a --fit-file
        that is not a fit"``).
    """
    parser.add_argument("--out", default=default,
                        help=f"output folder (default: {default}/), written all or nothing with "
                        "a MANIFEST.json; a non-empty folder that is not an earlier run's is "
                        "refused")
    extra = f" (and {also})" if also else ""
    parser.add_argument("--force", action="store_true",
                        help=f"replace a non-empty --out folder that holds no MANIFEST.json"
                        f"{extra}, and run past the soft memory bound (docs/limits.md)")


def comma_choices(choices: Sequence[str], what: str) -> Callable[[str], list[str]]:
    """An argparse ``type`` for ``NAME[,NAME...]`` whose names must be among ``choices``.

    Parameters
    ----------
    choices : sequence of str
        The valid names (read from a registry, never typed out).
    what : str
        What a name is, for the message (e.g. ``"benchmark"``).

    Returns
    -------
    callable
        Text -> the names in the order given, without repeats; an empty list
        or an unknown name raises ``argparse.ArgumentTypeError`` naming the
        valid choices (the parser then names the flag: one line, exit status 2).
    """
    valid = tuple(choices)

    def parse(text: str) -> list[str]:
        names = list(dict.fromkeys(s.strip() for s in text.split(",") if s.strip()))
        if not names:
            raise argparse.ArgumentTypeError(
                f"expected one or more {what} names separated by commas; choose from "
                f"{', '.join(valid)}")
        unknown = [n for n in names if n not in valid]
        if unknown:
            raise argparse.ArgumentTypeError(
                f"unknown {what}(s) {', '.join(map(repr, unknown))}; choose from "
                f"{', '.join(valid)}")
        return names

    return parse


def add_arm_motion_option(p: argparse.ArgumentParser) -> None:
    """``--arm-motion {instant,follow}``: how the pointing experiment's arm reaches its postures."""
    p.add_argument("--arm-motion", default=DEFAULT_ARM_MOTION, choices=ARM_MOTIONS,
                   help=default_help(
                       "how the pointing experiment's arm reaches each chosen posture: instant "
                       "(in the frame it is chosen) or follow (every model and the IK command "
                       "an arm that moves there at the camera's 30 Hz under the babbling's "
                       "joint limits, random_targets' max_speed_rad_s and max_accel_rad_s2; "
                       "docs/pointing.md)", DEFAULT_ARM_MOTION,
                       "as before; the effects study decides"))


def default_help(text: str, value: object, note: str = "") -> str:
    """``"TEXT (default VALUE, NOTE)"``: a help text whose default is printed from the value."""
    shown = f"{value:g}" if isinstance(value, float) else str(value)
    return f"{text} (default {shown}{', ' + note if note else ''})"


__all__ = [
    "DEFAULT_ROBOT",
    "add_arm_motion_option",
    "DeprecatedAlias",
    "add_dataset_option",
    "add_force_option",
    "add_result_folder_options",
    "add_map_option",
    "add_robot_option",
    "comma_choices",
    "default_help",
    "resolve_robot",
]
