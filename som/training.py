"""The paper's training settings in one place: :data:`PAPER_TRAINING`.

:class:`~som.map.SelfOrganizingMap` and :class:`~som.hebbian.HebbianAssociation`
read their defaults from :data:`PAPER_TRAINING`, and so does every command
that trains a pair; nothing else writes these numbers down.

>>> from som import PAPER_TRAINING, SelfOrganizingMap, TrainingConfig
>>> PAPER_TRAINING.n_iterations, PAPER_TRAINING.learning_rate, PAPER_TRAINING.sigma
(20000, 0.9, 0.7)
>>> short = TrainingConfig(n_iterations=500)
>>> SelfOrganizingMap(5, 5, **short.map_kwargs()).n_iterations
500
>>> TrainingConfig.from_dict(short.to_dict()) == short
True
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

from som._validation import (
    check_bool,
    check_float,
    check_option,
    check_schedule,
    check_schedule_kind,
)
from som.defaults import PAPER_ITERATIONS
from som.errors import SomParameterError
from som.rules import ACTIVATIONS, HEBBIAN_RULES
from som.schedule import INVERSE_TIME_CONSTANT, SCHEDULES

#: Fields of :class:`TrainingConfig` that :class:`~som.map.SelfOrganizingMap` takes.
MAP_FIELDS = (
    "n_iterations", "learning_rate", "sigma", "learning_rate_end", "sigma_end", "anneal_start",
    "schedule", "schedule_time_constant",
)
#: Fields of :class:`TrainingConfig` that :class:`~som.hebbian.HebbianAssociation` takes.
ASSOCIATION_FIELDS = ("hebbian_rate", "hebbian_rule", "activation", "standardize")


@dataclass(frozen=True)
class TrainingConfig:
    """Training settings of a map pair; the defaults are the paper's (or say why not).

    The paper (sections 3.1-3.2; see NAO_FACTS.md) gives the iterations, the
    starting learning rate and spread, the half-way start of the annealing and
    the Hebbian rate; it gives no end values for the annealing, so those are
    this package's choices.

    Parameters
    ----------
    n_iterations : int >= 1, default 20000
        Online iterations, one sample each (the paper: 20,000).
    learning_rate : float in (0, 1], default 0.9
        ``eta`` during the hold phase (the paper: 0.9).
    sigma : float > 0, default 0.7
        Neighbourhood spread during the hold phase, in grid spacings (the paper: 0.7).
    learning_rate_end : float in (0, learning_rate], default 0.01
        ``eta`` at the last iteration. Not in the paper (it says only "annealed
        exponentially"); 0.01 is this package's choice.
    sigma_end : float in (0, sigma], default 0.1
        Spread at the last iteration. Not in the paper; 0.1 is this package's
        choice, which leaves the last updates to the winner alone.
    anneal_start : float in [0, 1], default 0.5
        Fraction of the iterations held constant before annealing (the paper:
        the first half).
    hebbian_rate : float > 0, default 0.01
        ``eta_h``, the Hebbian links' scaling factor (the paper: 0.01).

    The remaining four settings name choices of the authors' own public SOM
    library (guidoschillaci/SOMs) that the paper does not print; each default
    is this package's reading of the paper, so that default results do not
    depend on them.

    schedule : {"paper", "inverse_time"}, default "paper"
        ``"inverse_time"``: ``eta0 / (1 + t / tau)`` and ``sigma0 / (1 + t / tau)``,
        the authors' library's schedule (:mod:`som.schedule`).
    schedule_time_constant : float > 0, default 500.0
        ``tau`` of ``"inverse_time"``, in iterations (the authors' library: 500).
    hebbian_rule : {"positive", "oja"}, default "positive"
        The links' learning rule (:mod:`som.rules`): the paper's positive rule,
        or Oja's rule (an option of the authors' library).
    activation : {"tanh", "authors_tanh", "gaussian", "constant"}, default "tanh"
        The units' activation in the Hebbian update and the weighted readout:
        the paper's ``1 / (1 + tanh d)``, or ``1 / (1 + 2 tanh |d|)``, the
        authors' library's (:mod:`som.rules`).
    standardize : bool, default False
        Standard-score each map's input per dimension before the winner search,
        the Hebbian update and the activation, as the authors' library does
        (:mod:`som.scaling`). Whether the paper's runs did is not known.

    Raises
    ------
    SomParameterError
        If a value is out of its range (checked on construction).
    """

    n_iterations: int = PAPER_ITERATIONS
    learning_rate: float = 0.9
    sigma: float = 0.7
    learning_rate_end: float = 0.01
    sigma_end: float = 0.1
    anneal_start: float = 0.5
    hebbian_rate: float = 0.01
    schedule: str = "paper"
    schedule_time_constant: float = INVERSE_TIME_CONSTANT
    hebbian_rule: str = "positive"
    activation: str = "tanh"
    standardize: bool = False

    def __post_init__(self) -> None:
        checked = check_schedule(self.n_iterations, self.learning_rate, self.learning_rate_end,
                                 self.sigma, self.sigma_end, self.anneal_start)
        names = ("n_iterations", "learning_rate", "learning_rate_end", "sigma", "sigma_end",
                 "anneal_start")
        for name, value in zip(names, checked, strict=True):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "hebbian_rate", check_float(self.hebbian_rate, "hebbian_rate"))
        _, tau = check_schedule_kind(self.schedule, self.schedule_time_constant, SCHEDULES)
        object.__setattr__(self, "schedule_time_constant", tau)
        check_option(self.hebbian_rule, "hebbian_rule", HEBBIAN_RULES)
        check_option(self.activation, "activation", list(ACTIVATIONS))
        object.__setattr__(self, "standardize", check_bool(self.standardize, "standardize"))

    def map_kwargs(self) -> dict[str, int | float | str]:
        """Keyword arguments for :class:`~som.map.SelfOrganizingMap` (see :data:`MAP_FIELDS`)."""
        return {name: getattr(self, name) for name in MAP_FIELDS}

    def association_kwargs(self) -> dict[str, float | str | bool]:
        """Keyword arguments for :class:`~som.hebbian.HebbianAssociation`."""
        return {name: getattr(self, name) for name in ASSOCIATION_FIELDS}

    def to_dict(self) -> dict[str, int | float | str | bool]:
        """Every field by name, JSON-safe; :meth:`from_dict` reads it back."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: object) -> TrainingConfig:
        """A config from :meth:`to_dict`'s output; missing fields take the paper's values.

        Raises
        ------
        SomParameterError
            If ``data`` is not a mapping, names an unknown field, or holds an
            out-of-range value.
        """
        if not isinstance(data, dict):
            raise SomParameterError(
                f"a training config must be a dict of fields, got {type(data).__name__}"
            )
        known = [f.name for f in fields(cls)]
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise SomParameterError(
                f"unknown training setting(s) {unknown}; the settings are {known}"
            )
        return cls(**data)


#: The paper's settings, the default of every map, association and command.
PAPER_TRAINING = TrainingConfig()

__all__ = ["ASSOCIATION_FIELDS", "MAP_FIELDS", "PAPER_TRAINING", "TrainingConfig"]
