"""The ``som_hebbian`` sensorimotor model: the paper's map pair, trained as the pairs arrive.

Two self-organizing maps (input: the marker's 3-D position, output: the arm's
joints) linked by Hebbian weights (:class:`som.hebbian.HebbianAssociation`),
trained by the paper's online rule one pair per motor execution
(:class:`som.online.OnlineAssociation`), in the order the pairs come: the
schedule of the learning rate and of the neighbourhood is expressed in
samples seen, over ``horizon_samples`` (after that many pairs the maps have
been through the paper's whole schedule; later pairs train at its last values).

The maps' initial weights (uniform within the data's range, the paper's
"random values"; :mod:`som.init`) and, with ``standardize``, the scalers need
data: until ``init_samples`` pairs have arrived the model answers as
``nearest`` does on the pairs so far; then the pair is initialized from
those pairs and trained on them in order (iterations ``0 .. init_samples - 1``
of the schedule), and every later pair is one more iteration. The result is
the offline ``HebbianAssociation.partial_fit`` on the same pairs in the same
order, bit for bit (tests/som/test_online.py).

It lives in ``eval`` and registers itself when imported (the exploration
comparison imports it): ``babbling`` does not import ``som`` (docs/architecture.md).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from babbling.errors import ConfigError
from babbling.explore.protocols import register_sensorimotor
from babbling.explore.sensorimotor.params import check_count, check_known
from babbling.explore.sensorimotor.samples import StoredPairsModel, check_vector
from nao_kin.body import Body
from som import HebbianAssociation, SelfOrganizingMap, TrainingConfig
from som.defaults import MODEL_READOUTS, PAPER_ITERATIONS, PAPER_READOUT
from som.errors import SomError
from som.online import OnlineAssociation
from som.training import PAPER_TRAINING

#: Map side: the paper's larger map, 15x15 units.
DEFAULT_MAP_SIDE = 15
#: Pairs seen before the maps are initialized: this module's choice, 0.5% of the
#: paper's 20,000 (the budget of an exploration run), enough for the data's
#: range along each axis to be close to the workspace's.
DEFAULT_INIT_SAMPLES = 100


class SomHebbian(StoredPairsModel):
    """The paper's SOM + Hebbian pair, trained online; ``nearest`` before initialization.

    Parameters
    ----------
    body : Body
        The arm (:class:`StoredPairsModel`; the pairs are kept for the nearest answers).
    rows, cols : int >= 1, default :data:`DEFAULT_MAP_SIDE` (15)
        Size of both maps (the paper's larger map).
    horizon_samples : int >= 1, default 20000
        Length of the schedule in pairs (``n_iterations`` of the maps; default
        :data:`som.defaults.PAPER_ITERATIONS`, the paper's iterations and the
        exploration budget).
    init_samples : int >= 1, default :data:`DEFAULT_INIT_SAMPLES`
        Pairs gathered before the maps are initialized from them.
    readout : {"winner", "weighted"}, default "winner"
        The pair's readout (:data:`som.defaults.PAPER_READOUT`, the paper's).
    seed : int >= 0, default 0
        Seeds the maps' initial weights.
    training : TrainingConfig, dict or None, default None
        The rest of the training settings (:class:`som.training.TrainingConfig`;
        None: :data:`som.training.PAPER_TRAINING`); its ``n_iterations`` is
        replaced by ``horizon_samples``.

    Raises
    ------
    ConfigError
        On a bad parameter (the som package's message kept).
    """

    def __init__(self, body: Body, rows: int = DEFAULT_MAP_SIDE, cols: int = DEFAULT_MAP_SIDE,
                 horizon_samples: int = PAPER_ITERATIONS,
                 init_samples: int = DEFAULT_INIT_SAMPLES, readout: str = PAPER_READOUT,
                 seed: int = 0, training: TrainingConfig | dict | None = None) -> None:
        self.horizon_samples = check_count(horizon_samples, "horizon_samples")
        self.init_samples = check_count(init_samples, "init_samples")
        self.seed = check_count(seed, "seed", minimum=0)
        if readout not in MODEL_READOUTS:
            raise ConfigError(f"readout must be one of {list(MODEL_READOUTS)}, got {readout!r}")
        self.readout = readout
        try:
            if training is None:
                training = PAPER_TRAINING
            elif isinstance(training, dict):
                training = TrainingConfig.from_dict(training)
            elif not isinstance(training, TrainingConfig):
                raise ConfigError("training must be a som TrainingConfig, a dict of its "
                                  f"fields or None, got {type(training).__name__}")
            self.training = dataclasses.replace(training, n_iterations=self.horizon_samples)
            maps = [SelfOrganizingMap(check_count(rows, "rows"), check_count(cols, "cols"),
                                      **self.training.map_kwargs()) for _ in range(2)]
            self.association = HebbianAssociation(*maps, readout=readout, random_state=self.seed,
                                                  **self.training.association_kwargs())
        except SomError as exc:
            raise ConfigError(f"som_hebbian: {exc}") from exc
        super().__init__(body)
        self.online: OnlineAssociation | None = None

    @property
    def initialized(self) -> bool:
        """Whether the maps exist yet (``init_samples`` pairs have arrived)."""
        return self.online is not None

    def add(self, q_rad: np.ndarray, x_m: np.ndarray) -> None:
        """Learn one pair: posture ``(n_arm,)`` rad, marker position ``(3,)`` m.

        The ``init_samples``-th pair initializes the maps and trains them on
        every pair so far, in order; each later pair is one online iteration.
        """
        q, x = self.store.add(q_rad, x_m)
        if self.online is not None:
            self.online.step(x, q)
        elif self.store.n_samples == self.init_samples:
            self.association.partial_fit(self.store.outcomes_m, self.store.postures_rad)
            self.online = OnlineAssociation(self.association)

    def inverse(self, x_goal_m: np.ndarray) -> np.ndarray | None:
        """The pair's posture for the goal, ``(n_arm,)`` rad within the limits; None when empty.

        Before initialization: the posture of the nearest stored outcome.
        """
        if self.store.n_samples == 0:
            return None
        g = check_vector(x_goal_m, 3, "x_goal_m")
        if self.online is None:
            return self.nearest_posture(g)
        return self.clip(self.online.predict_one(g))


def winner_bound_m(model: SomHebbian, targets_m: np.ndarray) -> np.ndarray:
    """Per target, the distance to the nearest marker any one motor unit's posture gives, (n,), m.

    The winner readout answers with one output unit's posture (clipped to the
    limits), so its reach error on a target is at least this bound: what the
    map's resolution leaves, whatever the Hebbian links choose. Forward
    kinematics, for analysis only.

    Raises
    ------
    ConfigError
        If the maps are not initialized yet.
    """
    if model.online is None:
        raise ConfigError(f"som_hebbian: the maps exist after {model.init_samples} pairs; "
                          f"{model.n_samples} were added")
    a = model.online.sync()
    postures = a.output_map.weights_
    if a.standardize:
        postures = a.y_scaler_.inverse_transform(postures)
    body = model.store.body
    markers = body.marker_position(body.check_arm(np.asarray(postures), clip=True))
    targets = np.asarray(targets_m, dtype=np.float64).reshape(-1, 3)
    return np.min(np.linalg.norm(targets[:, None, :] - markers[None, :, :], axis=2), axis=1)


def make_som_hebbian(body: Body, **params) -> SomHebbian:
    """Factory of ``"som_hebbian"``: the parameters of :class:`SomHebbian`."""
    check_known("som_hebbian", params, ("rows", "cols", "horizon_samples", "init_samples",
                                        "readout", "seed", "training"))
    return SomHebbian(body, **params)


register_sensorimotor("som_hebbian", make_som_hebbian)

__all__ = ["DEFAULT_INIT_SAMPLES", "DEFAULT_MAP_SIDE", "SomHebbian", "make_som_hebbian",
           "winner_bound_m"]
