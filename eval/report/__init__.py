"""What the experiments show: figures, the report page, Table 1 in Markdown, 3-D scenes.

- :mod:`~eval.report.figures`: matplotlib figures (PNG), written atomically;
- :mod:`~eval.report.canvas`: a figure without pyplot (:func:`new_figure`), drawn
  once and written as a PNG (:func:`save_figure`);
- :mod:`~eval.report.tables`: Table 1 over seeds and the claims as Markdown
  (:func:`table1_markdown`, :func:`~eval.report.tables.claims_markdown`);
- :mod:`~eval.report.page`: the ``README.md`` of a reproduce run, every
  finding built from the numbers it states (:func:`render`);
- :mod:`~eval.report.claims_text`: its findings on Table 1 and the paper's
  claims, built from the claims' verdicts alone;
- :mod:`~eval.report.presets_text`: its "Two presets" section, the run's
  Table 1 beside the paper-fit preset's stored judgement, and what the fit implies;
- :mod:`~eval.report.names`: how the pages name a body, and what they say
  of the paper's figures for a body other than the Nao;
- :mod:`~eval.report.scene`: a dataset, a model and a pointing run drawn into
  the meshcat viewer (:func:`build_scene`, ``nao-pointing view``).

This package takes results as plain values (rows, dicts, arrays) and imports
nothing of :mod:`eval.experiments`, which calls it.
"""

from nao_kin import _lazy

__getattr__, __dir__ = _lazy.exports(__name__, {
    "eval.report.canvas": ("new_figure", "save_figure"),
    "eval.report.page": ("render",),
    "eval.report.scene": ("build_scene",),
    "eval.report.tables": ("table1_markdown",),
})

__all__ = ["build_scene", "new_figure", "render", "save_figure", "table1_markdown"]
