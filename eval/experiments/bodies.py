"""Evaluation on any body of the registry: the maps and readouts against the body's own IK.

:func:`body_comparison` babbles a training and a test session on a body
(:func:`babbling.babble` with ``body=``), trains a pair, and measures the
reach error (distance from the target to the marker at the predicted
posture) of the readouts of :mod:`som.readouts` and of the body's IK
(:meth:`nao_kin.body.Body.solve_ik`: the closed form on the Nao, the
numerical IK on the other bodies; named by
:func:`eval.experiments.robots.ik_label`).
"""

from __future__ import annotations

from dataclasses import dataclass

import eval.experiments.paper as paper
from babbling import babble, occupied_voxels
from eval.experiments.metrics import ik_errors
from eval.experiments.readouts import readout_errors
from eval.experiments.robots import ik_label
from eval.experiments.stats import Summary
from eval.experiments.training import child_seeds, map_size, train_pair
from nao_kin.body import Body, as_body
from som import PAPER_TRAINING, TrainingConfig

#: The readouts compared on a body (the weighted one, poor on any body, is left out).
BODY_READOUTS = ("winner", "body", "local_linear")


@dataclass(frozen=True)
class BodyResult:
    """Reach errors on one body.

    Attributes
    ----------
    body : str
        The body's registry name.
    map_size : str
    n_train, n_test : int
        Detections used for training, test targets.
    n_voxels : int
        Occupied 1 cm voxels of the training detections.
    baseline : str
        The IK's name in :attr:`reach_mm` (``"analytic IK"`` or ``"numerical IK"``).
    reach_mm : dict
        Readout name (and :attr:`baseline`) -> per-target errors (mm). The IK
        runs on the first ``n_ik`` test targets.
    """

    body: str
    map_size: str
    n_train: int
    n_test: int
    n_voxels: int
    baseline: str
    reach_mm: dict

    def summaries(self) -> dict[str, Summary]:
        """Mean, SD and n of each method's reach error."""
        return {k: Summary.of(v) for k, v in self.reach_mm.items()}


def body_comparison(
    body: Body, *, train_minutes: float = paper.TRAIN_MINUTES,
    test_minutes: float = paper.SHORT_TEST_MINUTES, size: object = paper.MAP_SIZES[-1],
    training: TrainingConfig = PAPER_TRAINING, seed: int = 0, n_test: int = 5000,
    n_ik: int = 200,
) -> BodyResult:
    """Babble, train and measure each readout and the body's IK on ``body``.

    Parameters
    ----------
    body : nao_kin.body.Body
        Any body (``nao_kin.bodies.get_body(name)``).
    train_minutes, test_minutes : float
        Session lengths (default training length: the paper's).
    size : som.MapSize (or any spelling of one)
        Both maps' size (default: the paper's large map, 15x15).
    training : som.TrainingConfig
        Default: the paper's.
    seed : int
        One seed for the sessions and the maps.
    n_test : int
        Test targets used (the first of the test session's detections).
    n_ik : int
        Test targets given to the IK baseline (the numerical one costs about
        a millisecond per target in a batch).

    Returns
    -------
    BodyResult
    """
    body = as_body(body)
    size = map_size(size)
    s_train, s_test, s_map = child_seeds(seed, 3)
    train = babble(train_minutes, s_train, body=body)
    X_test = babble(test_minutes, s_test, body=body).X[:n_test]
    model = train_pair(train.X, train.Y, size, seed=s_map, training=training)
    errors = readout_errors(body, model, X_test, train.X, train.Y, readouts=BODY_READOUTS)
    reach = {name: e.reach_mm for name, e in errors.items()}
    baseline = ik_label(body)
    reach[baseline] = ik_errors(body, X_test[:n_ik], frame=body.marker_frame)[0].reach_mm
    return BodyResult(body.name, size.label, int(train.X.shape[0]), int(X_test.shape[0]),
                      occupied_voxels(train.X), baseline, reach)


__all__ = ["BODY_READOUTS", "BodyResult", "body_comparison"]
