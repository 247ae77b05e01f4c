"""``nao-pointing view``: the Nao, a babbling dataset, a trained model and a pointing run in 3-D.

Live (the default) it prints the viewer's URL on stdout and serves until
interrupted; SIGINT, SIGTERM and SIGHUP close the viewer, which stops its
meshcat server, and exit with 128 + the signal number. With ``--static`` it
writes one self-contained HTML file, prints its path and exits. What each
input draws: :mod:`eval.report.scene`.
"""

from __future__ import annotations

import argparse
import signal
import time
from pathlib import Path

from eval.progress import status

_STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                      if hasattr(signal, name))


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``view`` sub-command."""
    p = sub.add_parser(
        "view",
        help="show the Nao, a dataset, a model and a pointing run in 3-D (meshcat)",
        description="Draws the Nao model and, on request, a babbling dataset, a trained "
        "model's maps and a pointing run in a meshcat scene. Live, prints the URL and "
        "serves until interrupted; with --static, writes a self-contained HTML file.",
    )
    p.add_argument("--dataset", type=Path, default=None, metavar="F",
                   help="a babbling dataset (Parquet) to draw")
    p.add_argument("--model", type=Path, default=None, metavar="F",
                   help="a trained model (HebbianAssociation .npz) whose maps to draw")
    p.add_argument("--pointing", type=Path, default=None, metavar="DIR",
                   help="a folder with the pointing.csv of `nao-pointing reproduce`")
    p.add_argument("--static", type=Path, default=None, metavar="OUT.html",
                   help="write the scene as one self-contained HTML file and exit")
    p.add_argument("--open", action="store_true", help="open the live viewer in a web browser")
    p.set_defaults(func=run)


class _Stopped(Exception):
    """Raised by the signal handler: unwinds to the viewer's close."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _on_signal(signum: int, frame: object) -> None:
    for s in _STOP_SIGNALS:  # a second signal must not interrupt the clean-up
        signal.signal(s, signal.SIG_IGN)
    raise _Stopped(signum)


def run(args: argparse.Namespace) -> int:
    """Build the scene; write it (``--static``) or serve it until a signal comes."""
    previous = {s: signal.signal(s, _on_signal) for s in _STOP_SIGNALS}
    viewer = None
    try:
        from eval.report.scene import build_scene
        from nao_kin.viewer import ArmViewer

        status("nao-pointing view: starting the meshcat server ...")
        viewer = ArmViewer(open=args.open and args.static is None)
        build_scene(viewer, args.dataset, args.model, args.pointing)
        if args.static is not None:
            print(viewer.save_static(args.static), flush=True)
            return 0
        print(viewer.url, flush=True)
        status("nao-pointing view: serving; press Ctrl-C to stop")
        while True:
            time.sleep(1.0)
    except _Stopped as stop:
        status(f"nao-pointing view: stopped by {signal.Signals(stop.signum).name}")
        return 128 + stop.signum
    finally:
        if viewer is not None:
            viewer.close()
        for s, handler in previous.items():
            signal.signal(s, handler)
