"""A sweep's default axes as plain values (no numpy): one cell, the paper's settings.

:class:`eval.sweep.grid.SweepGrid` takes its defaults from here, and the
command line prints them before any of the sweep is imported.
"""

import eval.experiments.paper as paper
from babbling.defaults import CORNER_NOISE_PX
from nao_kin.bodies.registry import NAO
from som.defaults import PAPER_ITERATIONS, PAPER_READOUT

#: The default of each axis of :class:`~eval.sweep.grid.SweepGrid`: one value each.
AXES: dict[str, tuple] = {
    "robots": (NAO,),
    "maps": tuple(m.label for m in paper.MAP_SIZES),
    "minutes": (paper.TRAIN_MINUTES,),
    "fractions": (1.0,),
    "strategies": (paper.STRATEGY,),
    "readouts": (PAPER_READOUT,),
    "noise_px": (CORNER_NOISE_PX,),
    "seeds": (0,),
    "iterations": (PAPER_ITERATIONS,),
}
#: The default length of each test session, minutes.
TEST_MINUTES = paper.SHORT_TEST_MINUTES

__all__ = ["AXES", "TEST_MINUTES"]
