"""TrainingConfig: the paper's settings in one place, read by every default."""

from __future__ import annotations

import inspect
import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from som import (
    PAPER_TRAINING,
    HebbianAssociation,
    SelfOrganizingMap,
    SomParameterError,
    TrainingConfig,
)
from som.training import ASSOCIATION_FIELDS, MAP_FIELDS


def test_the_paper_values() -> None:
    assert PAPER_TRAINING == TrainingConfig()
    assert (PAPER_TRAINING.n_iterations, PAPER_TRAINING.learning_rate, PAPER_TRAINING.sigma,
            PAPER_TRAINING.anneal_start, PAPER_TRAINING.hebbian_rate) == (20000, 0.9, 0.7, 0.5,
                                                                          0.01)


def test_defaults_are_read_from_paper_training() -> None:
    m = SelfOrganizingMap(3, 3)
    for name in MAP_FIELDS:
        assert getattr(m, name) == getattr(PAPER_TRAINING, name), name
        default = inspect.signature(SelfOrganizingMap).parameters[name].default
        assert default is getattr(PAPER_TRAINING, name), name
    h = HebbianAssociation(SelfOrganizingMap(2, 2), SelfOrganizingMap(2, 2))
    for name in ASSOCIATION_FIELDS:
        assert getattr(h, name) == getattr(PAPER_TRAINING, name), name
        assert inspect.signature(HebbianAssociation).parameters[name].default is getattr(
            PAPER_TRAINING, name)


def test_every_field_goes_to_one_estimator() -> None:
    names = [f for f in TrainingConfig.__dataclass_fields__]
    assert sorted(names) == sorted(MAP_FIELDS + ASSOCIATION_FIELDS)


configs = st.builds(
    lambda n, eta, f_eta, s, f_s, a, h: TrainingConfig(n, eta, s, eta * f_eta, s * f_s, a, h),
    st.integers(1, 10**6),
    st.floats(1e-3, 1.0),
    st.floats(1e-3, 1.0),
    st.floats(1e-3, 10.0),
    st.floats(1e-3, 1.0),
    st.floats(0.0, 1.0),
    st.floats(1e-6, 10.0),
)


@given(configs)
def test_dict_round_trip_through_json(cfg: TrainingConfig) -> None:
    assert TrainingConfig.from_dict(json.loads(json.dumps(cfg.to_dict()))) == cfg


@given(configs)
def test_kwargs_build_estimators_with_those_settings(cfg: TrainingConfig) -> None:
    m = SelfOrganizingMap(2, 3, **cfg.map_kwargs())
    h = HebbianAssociation(m, SelfOrganizingMap(2, 2, **cfg.map_kwargs()),
                           **cfg.association_kwargs())
    merged = {**m.get_params(), **h.get_params(deep=False)}
    assert TrainingConfig.from_dict({k: merged[k] for k in cfg.to_dict()}) == cfg


def test_missing_fields_take_the_paper_values() -> None:
    assert TrainingConfig.from_dict({"n_iterations": 500}) == TrainingConfig(n_iterations=500)


@pytest.mark.parametrize("changes", [
    {"n_iterations": 0}, {"n_iterations": 2.5}, {"n_iterations": True},
    {"learning_rate": 0.0}, {"learning_rate": 1.5}, {"learning_rate_end": 0.95},
    {"sigma": -1.0}, {"sigma_end": 0.8}, {"anneal_start": 1.1}, {"hebbian_rate": 0.0},
    {"hebbian_rate": float("nan")}, {"sigma": "0.7"},
])
def test_bad_values_raise_on_construction(changes: dict) -> None:
    name = next(iter(changes))
    with pytest.raises(SomParameterError, match=name):
        TrainingConfig(**changes)


@pytest.mark.parametrize("data", [None, [("sigma", 0.7)], {"iterations": 10}])
def test_from_dict_refuses_what_is_not_a_config(data: object) -> None:
    with pytest.raises(SomParameterError):
        TrainingConfig.from_dict(data)


def test_frozen() -> None:
    with pytest.raises(AttributeError):
        PAPER_TRAINING.sigma = 1.0  # type: ignore[misc]
