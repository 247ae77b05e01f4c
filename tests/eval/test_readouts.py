"""eval.experiments.readouts.readout_errors: every readout of som.readouts scored on the Nao.

(The readouts' own tests, robot-free, are in tests/som/test_readouts.py.)"""

from __future__ import annotations

import numpy as np

from babbling import babble
from eval.experiments.readouts import readout_errors
from eval.experiments.training import train_pair
from som import TrainingConfig
from som.readouts import READOUTS


def test_every_readout_on_the_nao(nao):
    train, test = babble(3, 0), babble(1, 1)
    model = train_pair(train.X, train.Y, "8x8", seed=0,
                       training=TrainingConfig(n_iterations=4000))
    errors = readout_errors(nao, model, test.X, train.X, train.Y)
    assert list(errors) == list(READOUTS)
    reach = {k: v.reach_mm.mean() for k, v in errors.items()}
    assert reach["body"] <= reach["winner"]
    assert reach["local_linear"] < reach["winner"]
    np.testing.assert_array_equal(errors["winner"].quantization_mm,
                                  errors["body"].quantization_mm)
    sub = readout_errors(nao, model, test.X, train.X, train.Y, readouts=("local_linear",))
    np.testing.assert_array_equal(sub["local_linear"].reach_mm, errors["local_linear"].reach_mm)
