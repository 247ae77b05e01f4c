"""``nao-pointing calibrate-observer``: fit the fast observation model to the rendered detector."""

from __future__ import annotations

import argparse
import shlex

from eval.cli import _types
from eval.cli._options import add_result_folder_options

#: Default frames (:data:`eval.experiments.calibration.DEFAULT_FRAMES`, kept light for --help;
#: tests/eval/test_calibration.py checks they agree).
DEFAULT_FRAMES = 4000
MAX_FRAMES = 1_000_000


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``calibrate-observer`` sub-command."""
    p = sub.add_parser(
        "calibrate-observer",
        help="fit the fast observation model to OpenCV's ArUco on rendered frames; writes "
        "the detector-calibrated preset",
        description="Renders a stratified sample of marker poses and speeds (distance, viewing "
        "angle, image position, image speed), reads each with OpenCV's ArUco, fits the fast "
        "model's corner noise, detection gates, dropout, blur scale and outliers on the even "
        "frames and checks them on the odd ones (docs/calibration.md). Writes results.json, "
        "detector_calibrated.json (the preset), README.md and figures. Needs the render "
        "extra: pip install \"nao-pointing[render]\".",
    )
    add_result_folder_options(p, "calibration")
    p.add_argument("--frames", type=_types.count(2, MAX_FRAMES, "a number of frames"),
                   default=DEFAULT_FRAMES,
                   help=f"frames of the sample (default {DEFAULT_FRAMES:,}; half fit, half check)")
    p.add_argument("--seed", type=_types.seed, default=0, help="seed of the sample (default 0)")
    p.add_argument("--jobs", type=_types.jobs("-1"), default=-1,
                   help="worker processes (default -1: every core); the result does not "
                   "depend on it")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run)


def _command(args: argparse.Namespace) -> str:
    flags = ["--out", args.out, "--frames", str(args.frames), "--seed", str(args.seed),
             "--jobs", str(args.jobs)]
    return "nao-pointing calibrate-observer " + " ".join(shlex.quote(f) for f in flags)


def run(args: argparse.Namespace) -> int:
    """Sample, render, detect, fit, check, write the folder."""
    import os
    import time
    from pathlib import Path

    from babbling.errors import ConfigError
    from babbling.render._cv import INSTALL_HINT, cv2
    from eval.errors import EvalInputError
    from eval.io import ResultFolder

    try:
        cv2()
    except ConfigError:
        raise EvalInputError(f"calibrate-observer needs OpenCV (opencv-python-headless); "
                             f"install it with: {INSTALL_HINT}") from None
    from eval.bounds import check_memory
    from eval.experiments.calibration_sample import sample_bytes

    check_memory(f"--frames {args.frames}: the sample", sample_bytes(args.frames),
                 force=args.force)
    folder = ResultFolder(args.out, _command(args), args.force)
    from eval.experiments.calibration import calibrate
    from eval.experiments.calibration_report import write_outputs
    from eval.progress import Progress

    bar = Progress(args.frames, "render + ArUco", enabled=not args.quiet)
    t0 = time.perf_counter()
    result = calibrate(args.frames, args.seed, args.jobs, progress=bar.update)
    bar.close()
    wall_s = time.perf_counter() - t0
    workers = (os.cpu_count() or 1) if args.jobs == -1 else args.jobs
    meta = {"command": _command(args), "wall_s": wall_s, "n_jobs": workers}
    with folder as out:
        files = write_outputs(result, out, meta)
    chk = result["check"]
    print(f"calibrate-observer: {args.frames} frames in {wall_s:.1f} s; held-out detection "
          f"rate ArUco {chk['observed_rate']:.3f}, fitted model {chk['predicted_rate']:.3f} "
          f"(tolerance {chk['overall_tol']:.3f}: {'met' if chk['overall_ok'] else 'NOT met'}); "
          f"report {Path(args.out) / files['readme'].name}")
    print(f"preset: {Path(args.out) / files['preset'].name}; to use it, copy it over "
          "eval/experiments/detector_calibrated.json and run e.g. "
          "`nao-pointing reproduce --preset detector-calibrated`")
    return 0
