"""Evaluation on another robot's arm: the maps and readouts against a numerical IK.

:func:`body_comparison` babbles a training and a test session on an
:class:`nao_kin.bodies.ArmBody` (:func:`babbling.bodies.babble_body`), trains
a pair, and measures the reach error (distance from the target to the end
frame at the predicted posture) of the readouts of :mod:`som.readouts` and of
the numerical IK baseline (:meth:`~nao_kin.bodies.ArmBody.solve_ik`; the
Nao's analytic IK does not carry over to other arms).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from babbling.bodies import babble_body

import eval.experiments.paper as paper
from eval.experiments.stats import Summary
from eval.experiments.training import child_seeds, map_size, train_pair
from nao_kin.bodies import ArmBody
from som import PAPER_TRAINING, TrainingConfig
from som.readouts import LocalLinearReadout, readout_postures

BODY_READOUTS = ("winner", "body", "local_linear")
NUMERICAL_IK = "numerical IK"


@dataclass(frozen=True)
class BodyResult:
    """Reach errors on one body.

    Attributes
    ----------
    body : str
    map_size : str
    n_train, n_test : int
        Detections in the sessions.
    n_voxels : int
        Occupied 1 cm voxels of the training detections.
    reach_mm : dict
        Readout name (and :data:`NUMERICAL_IK`) -> per-target errors (mm). The IK
        runs on the first ``n_ik`` test targets.
    """

    body: str
    map_size: str
    n_train: int
    n_test: int
    n_voxels: int
    reach_mm: dict

    def summaries(self) -> dict[str, Summary]:
        """Mean, SD and n of each method's reach error."""
        return {k: Summary.of(v) for k, v in self.reach_mm.items()}


def body_comparison(
    body: ArmBody, *, train_minutes: float = paper.TRAIN_MINUTES,
    test_minutes: float = paper.SHORT_TEST_MINUTES, size: object = paper.MAP_SIZES[-1],
    training: TrainingConfig = PAPER_TRAINING, seed: int = 0, n_test: int = 5000,
    n_ik: int = 200,
) -> BodyResult:
    """Babble, train and measure each readout and the numerical IK on ``body``.

    Parameters
    ----------
    body : ArmBody
    train_minutes, test_minutes : float
        Default training length: the paper's.
    size : som.MapSize (or any spelling of one)
        Both maps' size (default: the paper's large map, 15x15).
    training : som.TrainingConfig
        Default: the paper's.
    seed : int
        One seed for the sessions and the maps.
    n_test : int
        Test targets used (the first of the test session's detections).
    n_ik : int
        Test targets given to the (slow, per-target) IK baseline.

    Returns
    -------
    BodyResult
    """
    size = map_size(size)
    s_train, s_test, s_map = child_seeds(seed, 3)
    train = babble_body(body, train_minutes, s_train)
    X_test = babble_body(body, test_minutes, s_test).X[:n_test]
    model = train_pair(train.X, train.Y, size, seed=s_map, training=training)

    def forward(q):
        return body.positions(q, clip=True)

    llm = LocalLinearReadout().fit(model, train.X, train.Y)
    reach = {}
    for name in BODY_READOUTS:
        q = readout_postures(model, X_test, name, forward=forward, local_linear=llm)
        reach[name] = 1000.0 * np.linalg.norm(forward(q) - X_test, axis=1)
    q_ik, _ = body.solve_ik(X_test[:n_ik], seed=seed)
    reach[NUMERICAL_IK] = 1000.0 * np.linalg.norm(forward(q_ik) - X_test[:n_ik], axis=1)
    return BodyResult(body.name, size.label, int(train.X.shape[0]), int(X_test.shape[0]),
                      train.n_voxels(), reach)


__all__ = ["BODY_READOUTS", "NUMERICAL_IK", "BodyResult", "body_comparison"]
