"""``nao-pointing sweep``: a grid of babble -> train -> evaluate cells into a resumable store."""

from __future__ import annotations

import argparse

from eval.cli._options import add_map_option, add_robot_option
from eval.sweep.grid import SweepGrid

_DEFAULT = SweepGrid()
#: Command-line flag -> (SweepGrid field, help text), for the axes given as comma lists
#: besides ``--map``.
AXIS_FLAGS = {
    "minutes": ("minutes", "training babbling minutes"),
    "fractions": ("fractions", "shares of each session's detections trained on, in (0, 1]"),
    "strategies": ("strategies", "babbling strategies"),
    "readouts": ("readouts", "Hebbian readouts"),
    "noise": ("noise_px", "marker-corner pixel noise levels, px"),
    "seeds": ("seeds", "seeds, e.g. 0,1,2 or 0-9"),
    "iterations": ("iterations", "online training iterations"),
}


def _listed(values: tuple) -> str:
    return ",".join(f"{v:g}" if isinstance(v, float) else str(v) for v in values)


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` sub-command."""
    p = sub.add_parser(
        "sweep",
        help="run a grid of babble/train/evaluate cells into a resumable Parquet store",
        description="Each cell babbles a training session (seeded from the cell's seed), trains "
        "the two maps, and measures them on the seed's independent test session; one Parquet "
        "row per cell goes to the store. Cells already in the store are skipped, so an "
        "interrupted sweep continues where it stopped. Axes are comma lists; --grid reads a "
        "TOML file, and the axes given on the command line replace the file's.",
    )
    p.add_argument("--grid", default=None, help="TOML file with the grid (see docs/sweep.md)")
    add_robot_option(p, unset=True)
    add_map_option(p, _DEFAULT.maps, many=True, aliases=("--maps",), what=" of both maps",
                   unset=True)
    for flag, (field, text) in AXIS_FLAGS.items():
        p.add_argument(f"--{flag}", default=None,
                       help=f"{text} (default {_listed(getattr(_DEFAULT, field))})")
    p.add_argument("--test-minutes", type=float, default=None,
                   help=f"length of each test session (default {_DEFAULT.test_minutes:g})")
    p.add_argument("--test-strategy", default=None,
                   help="strategy of the test sessions (default: each cell's own)")
    p.add_argument("--store", default="results", help="results folder (default results/)")
    engine = p.add_argument_group("engine (choose one; default: this process)")
    engine.add_argument("--jobs", type=int, default=None,
                        help="joblib worker processes on this machine (-1: all cores)")
    engine.add_argument("--scheduler", default=None,
                        help="address of a running Dask scheduler, e.g. tcp://HOST:8786")
    engine.add_argument("--dask-local", type=int, default=None, metavar="N",
                        help="start a Dask LocalCluster of N worker processes")
    p.add_argument("--plot", action="store_true",
                   help="write learning curves (PNG, CSV, Markdown) of the grid's cells")
    p.add_argument("--report-dir", default=None,
                   help="where --plot writes (default STORE/_report)")
    p.add_argument("--report-only", action="store_true",
                   help="run nothing: report every cell in the store")
    p.add_argument("--dry-run", action="store_true",
                   help="run nothing: say how many cells the grid has and how many are stored")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run)


def grid_from_args(args: argparse.Namespace) -> SweepGrid:
    """The :class:`~eval.sweep.grid.SweepGrid` of ``--grid`` and the axis flags."""
    grid = SweepGrid() if args.grid is None else SweepGrid.from_toml(args.grid)
    changes = {field: getattr(args, flag) for flag, (field, _) in AXIS_FLAGS.items()
               if getattr(args, flag) is not None}
    if args.map is not None:
        changes["maps"] = args.map
    if args.robot is not None:
        changes["robots"] = args.robot
    for name in ("test_minutes", "test_strategy"):
        if getattr(args, name) is not None:
            changes[name] = getattr(args, name)
    return grid.replace(**changes) if changes else grid


def run(args: argparse.Namespace) -> int:
    """Run the sweep (or report), print the learning-curve table on stdout."""
    from pathlib import Path

    from eval.sweep import (
        ResultsStore,
        learning_curves,
        make_engine,
        run_sweep,
        to_markdown,
        write_report,
    )

    store = ResultsStore(args.store)
    if args.report_only:
        keys = None
    else:
        grid = grid_from_args(args)
        engine = make_engine(args.jobs, args.scheduler, args.dask_local)
        if args.dry_run:
            keys = [c.key for c in grid.cells()]
            n_done = len(set(keys) & store.keys())
            print(f"{len(keys)} cells, {n_done} in {store.path}, {len(keys) - n_done} to run")
            return 0
        result = run_sweep(grid, store, engine=engine, progress=not args.quiet)
        print(f"{len(result.keys)} cells: {result.n_run} run, {result.n_skipped} already in "
              f"{store.path} ({result.elapsed_s:.1f} s)")
        keys = result.keys
    table = store.read(keys)
    print(to_markdown(learning_curves(table)), end="")
    if args.plot or args.report_only:
        out = Path(args.report_dir) if args.report_dir else store.path / "_report"
        for path in write_report(table, out).values():
            print(f"wrote {path}")
    return 0
