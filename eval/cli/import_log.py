"""``nao-pointing import-log``: a real robot's CSV log saved as a babbling dataset (Parquet)."""

from __future__ import annotations

import argparse
from pathlib import Path

from eval.cli._options import DEFAULT_ROBOT, add_robot_option
from eval.cli._types import input_file, out_name

#: The library's hints in Python spelling -> the flags of this command.
_FLAG_SPELLINGS = {
    "pass angle_unit='deg'": "pass --angle-unit deg",
    "pass length_unit='mm'": "pass --length-unit mm",
    "Map your names with columns={'marker_x': 'your_name', ...}":
        "rename the log's columns to these names",
}


def _delimiter(text: str) -> str:
    """An argparse ``type``: one character (``\\t`` spelled out is a tab)."""
    value = "\t" if text in ("\\t", "tab") else text
    if len(value) != 1 or value in "\r\n\"":
        raise argparse.ArgumentTypeError(
            f"expected one character (e.g. , ; or \\t for a tab), got {text!r}")
    return value


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``import-log`` sub-command."""
    from babbling.log_format import ANGLE_UNITS, LENGTH_UNITS, csv_columns

    example = csv_columns(("JOINT",))
    p = sub.add_parser(
        "import-log",
        help="save a real robot's CSV babbling log as a dataset (Parquet) for train and evaluate",
        description="Reads a robot's CSV log (one header row, then one row per frame) and "
        "saves it as a babbling dataset, checked like a synthetic one (shapes, finite "
        "values, increasing time, units, the body's joint limits). Columns: "
        f"{example['marker_x']}, {example['marker_y']}, {example['marker_z']} (the marker in "
        f"the body's base frame) and {example['JOINT']} for each arm joint of the body; "
        f"optional: {example['t']} (s, increasing) and {example['detected']} (0/1). "
        "See docs/babbling.md.",
    )
    p.add_argument("log", metavar="LOG.csv", type=input_file, help="the CSV log to read")
    p.add_argument("--out", required=True, metavar="F", type=out_name,
                   help="dataset file to write (.parquet), atomically; an existing file that "
                   "is not a dataset is refused (--force)")
    p.add_argument("--force", action="store_true",
                   help="replace an --out file that is not a dataset")
    add_robot_option(p)
    p.add_argument("--delimiter", type=_delimiter, default=",", metavar="C",
                   help="the column separator: one character, \\t for a tab (default ,)")
    p.add_argument("--angle-unit", choices=list(ANGLE_UNITS), default="rad",
                   help="unit of the joint columns (default rad)")
    p.add_argument("--length-unit", choices=list(LENGTH_UNITS), default="m",
                   help="unit of the marker columns (default m)")
    p.set_defaults(func=run)


def check_out(out: str, force: bool = False) -> Path:
    """The output path, refused before any reading if it cannot be a dataset file.

    Raises
    ------
    EvalInputError
        If it does not end in ``.parquet``, or :func:`eval.cli._paths.check_out_file`
        refuses it (a folder, a missing or unwritable folder, an existing file
        that is not a dataset without ``force``).
    """
    from eval.cli._paths import check_out_file, is_dataset_file
    from eval.errors import EvalInputError

    if Path(out).suffix != ".parquet" and not Path(out).is_dir():
        raise EvalInputError(f"--out {out!r}: a dataset file ends in .parquet")
    return check_out_file(out, what="a dataset written by nao-pointing", ours=is_dataset_file,
                          force=force)


def _in_flags(message: str) -> str:
    """The library's message with its Python hints spelled as this command's flags."""
    for python, flag in _FLAG_SPELLINGS.items():
        message = message.replace(python, flag)
    return message


def run(args: argparse.Namespace) -> int:
    """Read the log for the body, save the dataset, print a one-line summary."""
    import numpy as np

    from babbling import BabblingDataset, BodyLayout
    from babbling.errors import BabblingError
    from nao_kin.bodies import get_body

    out = check_out(args.out, args.force)
    body = get_body(args.robot or DEFAULT_ROBOT)
    try:
        data = BabblingDataset.from_csv(
            args.log, delimiter=args.delimiter, layout=BodyLayout.of(body),
            limits_rad=np.column_stack([body.arm_lower, body.arm_upper]),
            angle_unit=args.angle_unit, length_unit=args.length_unit)
    except BabblingError as exc:
        raise type(exc)(_in_flags(str(exc))) from None
    path = data.save(out)
    print(f"imported {data.n_frames:,} frames ({data.n_detections:,} detections) of body "
          f"{body.name} from {args.log}; wrote {path}")
    return 0
