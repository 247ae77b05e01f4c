"""The experiments on top of the body, the experience and the maps, and the command line.

The sub-packages, from the bottom up:

- :mod:`eval.report`: figures, the report page, Table 1 in Markdown, 3-D scenes;
- :mod:`eval.experiments`: the measures, Table 1, the pointing experiment,
  the reproduction of the paper and the comparisons beyond it;
- :mod:`eval.sweep`: parameter grids of babble -> train -> evaluate cells,
  resumable, on joblib or Dask;
- :mod:`eval.bench`: each hot path timed beside its obvious alternative;
- :mod:`eval.cli`: the ``nao-pointing`` command line, one thin module per command.

Beside them: :mod:`eval.errors` (the package's exceptions), :mod:`eval.io`
(atomic text and JSON files), :mod:`eval.progress` (progress on stderr).

``eval`` sits at the top of the import graph: it may import ``nao_kin``,
``babbling`` and ``som``; nothing imports ``eval``.
"""

from eval.errors import EvalError

__all__ = ["EvalError"]
