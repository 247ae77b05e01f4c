"""The brain: self-organizing maps, Hebbian association between two maps, map metrics.

Also the values every caller shares: :class:`MapSize` (a map size parsed once,
with its one label) and :data:`PAPER_TRAINING` (:class:`TrainingConfig`, the
paper's training settings that every default reads). The readouts of a
trained pair (winner, weighted, body-aware, local linear) and their registry
are the sub-package :mod:`som.readouts`; files are :mod:`som.io`.

Robot-independent: numpy and numba only; nothing here imports ``nao_kin``,
``babbling`` or ``eval``. The names below are imported from their modules on
first use (PEP 562), so that ``import som.size`` imports no numpy.

>>> import numpy as np
>>> from som import HebbianAssociation, SelfOrganizingMap
>>> rng = np.random.default_rng(0)
>>> Y = rng.uniform(-1, 1, (2000, 2))            # "postures"
>>> X = np.column_stack([np.cos(Y[:, 0]), np.sin(Y[:, 0]) + Y[:, 1]])  # "hand positions"
>>> model = HebbianAssociation(SelfOrganizingMap(8, 8, n_iterations=3000),
...                            SelfOrganizingMap(8, 8, n_iterations=3000),
...                            random_state=0).fit(X, Y)
>>> model.predict(X[:5]).shape
(5, 2)
"""

import importlib

#: Each public name's module.
_MODULE_OF = {name: f"som.{module}" for module, names in {
    "errors": ("NotFittedError", "SomDataError", "SomError", "SomFileError", "SomFormatError",
               "SomParameterError", "SomTrainingError", "UnlinkedUnitError"),
    "grid": ("Grid",),
    "growth": ("grow_association", "grow_map"),
    "hebbian": ("HebbianAssociation",),
    "io": ("load",),
    "map": ("SelfOrganizingMap",),
    "scaling": ("Standardizer",),
    "schedule": ("annealed",),
    "size": ("MAX_SIDE", "MapSize"),
    "training": ("PAPER_TRAINING", "TrainingConfig"),
}.items() for name in names}


def __getattr__(name: str) -> object:
    """A public name, imported from its module on first use and kept (PEP 562)."""
    if name not in _MODULE_OF:
        raise AttributeError(f"module 'som' has no attribute {name!r}")
    globals()[name] = getattr(importlib.import_module(_MODULE_OF[name]), name)
    return globals()[name]


def __dir__() -> list[str]:
    return sorted({*globals(), *_MODULE_OF})


__all__ = [
    "Grid",
    "HebbianAssociation",
    "MAX_SIDE",
    "MapSize",
    "NotFittedError",
    "PAPER_TRAINING",
    "SelfOrganizingMap",
    "SomDataError",
    "SomError",
    "SomFileError",
    "SomFormatError",
    "SomParameterError",
    "SomTrainingError",
    "Standardizer",
    "TrainingConfig",
    "UnlinkedUnitError",
    "annealed",
    "grow_association",
    "grow_map",
    "load",
]
