"""The experiments: the measures, the paper's Table 1 and pointing experiment, and beyond.

- :mod:`~eval.experiments.paper`: the paper's protocol and figures, written
  once (session lengths, map sizes, fractions, Table 1, the pointing results);
- :mod:`~eval.experiments.metrics`: quantization, reach and pointing errors
  of a model or the IK on a body (:func:`model_errors`, :func:`ik_errors`);
- :mod:`~eval.experiments.robots`: body names checked against the registry
  (:func:`robot_name`), the IK baseline's label (:func:`ik_label`) and the
  arm's rest posture;
- :mod:`~eval.experiments.stats`: mean, SD and n (:class:`Summary`), the
  paired t-test (:class:`PairedTTest`);
- :mod:`~eval.experiments.training`: map sizes parsed once
  (:func:`map_size`, :func:`map_sizes`) and the paper's pair of maps with
  Hebbian links, seeded (:func:`train_pair`, :func:`child_seeds`);
- :mod:`~eval.experiments.table1`: Table 1 on a body, with the random
  control (:func:`run_table1`);
- :mod:`~eval.experiments.over_seeds`: Table 1 over seeds, each cell's mean
  over seeds with its CI and the pooled mean and SD;
- :mod:`~eval.experiments.claims`: the paper's claims tested over seeds,
  the verdict rules as data and one function (:func:`~eval.experiments.claims.judge`);
- :mod:`~eval.experiments.seed_run`: the seed lists (``"0-9"``) and one
  seed's run (what each parallel worker runs);
- :mod:`~eval.experiments.pointing`: the pointing experiment on a body, the
  person's motion scaled to its arm (:func:`run_pointing`, :func:`person_for`);
- :mod:`~eval.experiments.reproduce`: both over seeds in parallel, the
  claims, the figures and the report page, on any body of the registry
  (:func:`reproduce`, ``nao-pointing reproduce --seeds 0-9 --robot NAME``);
- :mod:`~eval.experiments.readouts`, :mod:`~eval.experiments.bodies` and
  :mod:`~eval.experiments.study`: the comparisons beyond the paper, the
  readouts against each body's own IK among them (``nao-pointing study``;
  import them from their modules).
"""

from nao_kin import _lazy

__getattr__, __dir__ = _lazy.exports(__name__, {
    "eval.experiments.metrics": ("METRICS", "Errors", "ik_errors", "model_errors"),
    "eval.experiments.pointing": ("PointingResult", "person_for", "run_pointing"),
    "eval.experiments.reproduce": ("ReproduceConfig", "ReproduceResult", "reproduce"),
    "eval.experiments.robots": ("ik_label", "robot_name"),
    "eval.experiments.stats": ("PairedTTest", "Summary"),
    "eval.experiments.table1": ("Table1Row", "run_table1"),
    "eval.experiments.training": ("child_seeds", "map_size", "map_sizes", "train_pair"),
})

__all__ = [
    "METRICS",
    "Errors",
    "PairedTTest",
    "PointingResult",
    "ReproduceConfig",
    "ReproduceResult",
    "Summary",
    "Table1Row",
    "child_seeds",
    "ik_errors",
    "ik_label",
    "map_size",
    "map_sizes",
    "model_errors",
    "person_for",
    "reproduce",
    "robot_name",
    "run_pointing",
    "run_table1",
    "train_pair",
]
