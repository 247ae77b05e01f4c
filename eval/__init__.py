"""The experiments: metrics, Table 1, the pointing experiment, sweeps, reports,
benchmarks and the ``nao-pointing`` command line.

``eval`` sits at the top of the import graph: it may import ``nao_kin``,
``babbling`` and ``som``; nothing imports ``eval``.
"""

from eval.errors import EvalError

__all__ = ["EvalError"]
