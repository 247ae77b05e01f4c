"""Parameter sweeps: every cell of a grid babbled, trained and evaluated, resumable, anywhere.

>>> grid = SweepGrid(maps="5x5,15x15", minutes="1,4,16,40", seeds="0-2")  # doctest: +SKIP
>>> result = run_sweep(grid, "results/", engine=JoblibEngine(2))         # doctest: +SKIP
>>> write_report(ResultsStore("results/").read(result.keys), "results/_report")  # doctest: +SKIP

The pieces, one module each:

- :mod:`eval.sweep.grid`: the axes (:class:`SweepGrid`), the cells and their keys (:class:`Cell`);
- :mod:`eval.sweep.cell`: one cell in a worker (:func:`run_cell`);
- :mod:`eval.sweep.store`: the Parquet results folder (:class:`ResultsStore`);
- :mod:`eval.sweep.engine`: joblib or Dask (:class:`JoblibEngine`, :class:`DaskEngine`);
- :mod:`eval.sweep.run`: the missing cells run on an engine into a store (:func:`run_sweep`);
- :mod:`eval.sweep.report`: learning curves with 95% confidence intervals over seeds.

See ``docs/sweep.md``.
"""

from nao_kin import _lazy

__getattr__, __dir__ = _lazy.exports(__name__, {
    "eval.sweep.cell": ("CellError", "run_cell", "run_cells", "warm_up"),
    "eval.sweep.engine": ("DaskEngine", "JoblibEngine", "make_engine"),
    "eval.sweep.grid": ("SWEEP_VERSION", "Cell", "SweepGrid"),
    "eval.sweep.report": ("CurvePoint", "learning_curves", "to_csv", "to_markdown",
        "write_report"),
    "eval.sweep.run": ("MAX_CHUNK", "SweepResult", "plan_chunks", "run_sweep"),
    "eval.sweep.store": ("SCHEMA", "ResultsStore"),
})

__all__ = [
    "MAX_CHUNK",
    "SCHEMA",
    "SWEEP_VERSION",
    "Cell",
    "CellError",
    "CurvePoint",
    "DaskEngine",
    "JoblibEngine",
    "ResultsStore",
    "SweepGrid",
    "SweepResult",
    "learning_curves",
    "make_engine",
    "plan_chunks",
    "run_cell",
    "run_cells",
    "run_sweep",
    "to_csv",
    "to_markdown",
    "warm_up",
    "write_report",
]
