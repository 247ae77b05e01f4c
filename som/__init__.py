"""The brain: self-organizing maps, Hebbian association between two maps, map metrics.

Also the values every caller shares: :class:`MapSize` (a map size parsed once,
with its one label) and :data:`PAPER_TRAINING` (:class:`TrainingConfig`, the
paper's training settings that every default reads). The readouts of a
trained pair (winner, weighted, body-aware, local linear) and their registry
are the sub-package :mod:`som.readouts`; files are :mod:`som.io`.

Robot-independent: numpy and numba only; nothing here imports ``nao_kin``,
``babbling`` or ``eval``.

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

from som.errors import (
    NotFittedError,
    SomDataError,
    SomError,
    SomFileError,
    SomFormatError,
    SomParameterError,
    SomTrainingError,
    UnlinkedUnitError,
)
from som.grid import Grid
from som.growth import grow_association, grow_map
from som.hebbian import HebbianAssociation
from som.io import load
from som.map import SelfOrganizingMap
from som.scaling import Standardizer
from som.schedule import annealed
from som.size import MAX_SIDE, MapSize
from som.training import PAPER_TRAINING, TrainingConfig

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
