"""Sensorimotor models of the exploration loop, one module each, registered on import.

``nearest`` (:mod:`.nearest`), ``weighted_nearest`` (:mod:`.weighted_nearest`,
Explauto's WNN) and ``local_linear`` (:mod:`.local_linear`) implement
:class:`babbling.explore.protocols.SensorimotorModel`; build one by name with
:func:`babbling.explore.protocols.make_sensorimotor`. The paper's map pair,
``som_hebbian``, is :mod:`eval.experiments.explore_som` (``babbling`` does not
import ``som``); importing it registers it.
"""

from babbling.explore.sensorimotor import local_linear, nearest, weighted_nearest
from babbling.explore.sensorimotor.local_linear import LocalLinear
from babbling.explore.sensorimotor.nearest import NearestNeighbour
from babbling.explore.sensorimotor.weighted_nearest import WeightedNearest

__all__ = ["LocalLinear", "NearestNeighbour", "WeightedNearest", "local_linear", "nearest",
           "weighted_nearest"]
