"""The maps' names and defaults as plain values (no numpy), for help texts.

The command line prints these before any map code is imported;
:class:`som.training.TrainingConfig` reads :data:`PAPER_ITERATIONS`, and the
readout registry is checked against :data:`MODEL_READOUTS`
(tests/eval/test_startup.py).
"""

#: Online training iterations, one sample each (the paper: 20,000).
PAPER_ITERATIONS = 20000
#: The readouts a model runs itself (:data:`som.readouts.MODEL_READOUTS`), sorted.
MODEL_READOUTS = ("weighted", "winner")
#: The paper's readout: the output unit most strongly linked to the input winner.
PAPER_READOUT = "winner"

__all__ = ["MODEL_READOUTS", "PAPER_ITERATIONS", "PAPER_READOUT"]
