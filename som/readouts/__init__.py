"""The readouts of a trained pair, in one registry: how a target becomes a posture.

``winner`` (the paper) and ``weighted`` are run by
:meth:`som.HebbianAssociation.predict`; ``body`` (the linked unit whose forward
kinematics lands nearest, given the body as a callable) and ``local_linear``
(Ritter-style affine maps per input unit) build on a fitted model. All are
robot-independent.

- :mod:`som.readouts.registry`: :data:`READOUTS`, :func:`get_readout`,
  :func:`readout_names`, :func:`readout_postures`, :func:`postures_by_readout`.
- one module per readout: :mod:`~som.readouts.winner`,
  :mod:`~som.readouts.weighted`, :mod:`~som.readouts.body`,
  :mod:`~som.readouts.local_linear`; and :mod:`~som.readouts.links` (which
  output unit each input unit reads out).
"""

from som.readouts.body import Forward, body_readout
from som.readouts.links import UNLINKED, linked_outputs
from som.readouts.local_linear import LocalLinearReadout
from som.readouts.registry import (
    MODEL_READOUTS,
    READOUTS,
    Readout,
    get_readout,
    postures_by_readout,
    readout_names,
    readout_postures,
)
from som.readouts.weighted import weighted_readout
from som.readouts.winner import winner_readout

__all__ = [
    "Forward",
    "LocalLinearReadout",
    "MODEL_READOUTS",
    "READOUTS",
    "Readout",
    "UNLINKED",
    "body_readout",
    "get_readout",
    "linked_outputs",
    "postures_by_readout",
    "readout_names",
    "readout_postures",
    "weighted_readout",
    "winner_readout",
]
