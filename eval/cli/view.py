"""``nao-pointing view``: a body, a babbling dataset, a trained model and a pointing run in 3-D.

The body is ``--robot``, or the one the dataset and the model name (they
must agree), or the Nao when nothing names one. Live (the default) it prints
the viewer's URL on stdout and serves until interrupted; SIGINT, SIGTERM and
SIGHUP close the viewer, which stops its meshcat server, and exit with 128 +
the signal number. With ``--static`` it starts no server and opens no port:
the scene is recorded in memory and written as one self-contained HTML file
(atomically, with the umask's mode), whose path is printed; a file that is
not a page of this viewer is refused unless ``--force``. What each input
draws: :mod:`eval.report.scene`; ``--frame K`` and ``--occluded [N]`` (a
dataset's frames with the camera's line of sight, the occluded ones first):
:mod:`eval.report.sight_scene`.
"""

from __future__ import annotations

import argparse
import signal
import time
from pathlib import Path

from eval.cli import _types
from eval.cli._options import DEFAULT_ROBOT, add_robot_option, resolve_robot
from eval.errors import EvalInputError
from eval.progress import status

#: How many occluded frames ``--occluded`` shows without N.
DEFAULT_OCCLUDED = 10
_STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                      if hasattr(signal, name))


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``view`` sub-command."""
    p = sub.add_parser(
        "view",
        help="show a body, a dataset, a model and a pointing run in 3-D (meshcat)",
        description="Draws a body (the one the dataset or the model names, or --robot; the "
        f"{DEFAULT_ROBOT} when none does) and, on request, a babbling dataset, a trained "
        "model's maps and a pointing run in a meshcat scene, with a legend. Live, prints the "
        "URL and serves until interrupted; with --static, writes a self-contained HTML file.",
    )
    add_robot_option(p, unset=True, unset_default="the body the dataset or the model "
                     f"names, else {DEFAULT_ROBOT}")
    p.add_argument("--dataset", type=Path, default=None, metavar="F",
                   help="a babbling dataset (Parquet) to draw")
    p.add_argument("--model", type=Path, default=None, metavar="F",
                   help="a trained model (HebbianAssociation .npz) whose maps to draw")
    p.add_argument("--trajectories", action="store_true",
                   help="join the dataset's samples by lines in time order")
    frames = p.add_mutually_exclusive_group()
    frames.add_argument("--frame", type=_types.count(0, what="a frame index"), default=None,
                        metavar="K",
                        help="with --dataset: frame K (from 0) at its true posture, with the "
                        "marker, the camera's line of sight (red when the frame is occluded, "
                        "green otherwise) and the collision object that hides the marker")
    frames.add_argument("--occluded", type=_types.count(1, what="a number of frames"),
                        nargs="?", const=DEFAULT_OCCLUDED, default=None, metavar="N",
                        help=f"with --dataset: the first N occluded frames "
                        f"({DEFAULT_OCCLUDED} without N) the same way, one per second as an "
                        "animation (the page's Animations panel steps through them)")
    p.add_argument("--pointing", type=Path, default=None, metavar="DIR",
                   help="a folder with the pointing.csv of `nao-pointing reproduce`")
    p.add_argument("--static", type=Path, default=None, metavar="OUT.html",
                   help="write the scene as one self-contained HTML file and exit (no "
                   "server is started); an existing file that is not such a page is refused "
                   "unless --force")
    p.add_argument("--force", action="store_true",
                   help="with --static, replace an existing file that is not a viewer page")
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


def load_inputs(args: argparse.Namespace):
    """The body, the dataset and the model (None where not given) of the command line.

    Raises
    ------
    EvalInputError
        If ``--robot``, the dataset and the model name different bodies, or a
        file's joints are not its body's.
    """
    from babbling import BabblingDataset
    from eval.experiments.training import check_layout, load_model
    from nao_kin.bodies import get_body

    layouts = {}
    dataset = model = None
    if args.dataset is not None:
        dataset = BabblingDataset.load(args.dataset)
        layouts[f"dataset {str(args.dataset)!r}"] = dataset.layout
    if args.model is not None:
        model, layout = load_model(args.model)
        if layout is not None:
            layouts[f"model {str(args.model)!r}"] = layout
    named = {source: layout.name for source, layout in layouts.items()}
    body = get_body(resolve_robot(args.robot, named, DEFAULT_ROBOT))
    for source, layout in layouts.items():
        check_layout(layout, body, source)
    return body, dataset, model


def check_frame_options(args: argparse.Namespace) -> None:
    """``--frame`` and ``--occluded`` need ``--dataset`` and leave the animation to it.

    Raises
    ------
    EvalInputError
    """
    flag = "--frame" if args.frame is not None else "--occluded" if args.occluded else None
    if flag is None:
        return
    if args.dataset is None:
        raise EvalInputError(f"{flag} shows frames of a dataset; give it with --dataset F")
    if args.pointing is not None:
        raise EvalInputError(f"{flag} and --pointing both animate the arm; give one of them")


def pick(args: argparse.Namespace, dataset):
    """The dataset's frames ``--frame`` or ``--occluded`` asks for (None when neither)."""
    if args.frame is None and args.occluded is None:
        return None
    from eval.report.sight_scene import pick_frames

    return pick_frames(dataset, args.frame, args.occluded, f"dataset {str(args.dataset)!r}")


def draw(viewer, args: argparse.Namespace, dataset, model, picked) -> None:
    """The scene of the command line: the inputs, and the picked frames' lines of sight."""
    from eval.report.scene import build_scene
    from eval.report.sight_scene import draw_frames

    if picked is None:
        build_scene(viewer, dataset, model, args.pointing, trajectories=args.trajectories)
        return
    build_scene(viewer, None, model, None)
    draw_frames(viewer, dataset, picked)


def run(args: argparse.Namespace) -> int:
    """Build the scene; write it (``--static``) or serve it until a signal comes."""
    previous = {s: signal.signal(s, _on_signal) for s in _STOP_SIGNALS}
    viewer = None
    try:
        from nao_kin.viewer import ArmViewer
        from nao_kin.viewer.static_html import check_target

        check_frame_options(args)
        if args.static is not None:
            check_target(args.static, args.force, "--force")
        body, dataset, model = load_inputs(args)
        picked = pick(args, dataset)
        if args.static is not None:
            viewer = ArmViewer(body, serve=False)
            draw(viewer, args, dataset, model, picked)
            print(viewer.save_static(args.static), flush=True)
            return 0
        status(f"nao-pointing view: starting the meshcat server for {body.name} ...")
        viewer = ArmViewer(body, open=args.open)
        draw(viewer, args, dataset, model, picked)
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
