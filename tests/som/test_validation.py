"""Bad parameters and bad data raise som errors that say what is valid."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from som import (
    HebbianAssociation,
    NotFittedError,
    SelfOrganizingMap,
    SomDataError,
    SomError,
    SomParameterError,
)


@pytest.mark.parametrize("kwargs, match", [
    (dict(rows=0), "rows must be an integer >= 1"),
    (dict(cols=-2), "cols must be an integer >= 1"),
    (dict(rows=2.0), "rows must be an integer"),
    (dict(n_iterations=0), "n_iterations"),
    (dict(learning_rate=0.0), r"learning_rate must be a number in \(0, 1\]"),
    (dict(learning_rate=1.5), r"\(0, 1\]"),
    (dict(learning_rate=float("nan")), "learning_rate"),
    (dict(sigma=0.0), "sigma must be"),
    (dict(sigma=-1.0), "sigma must be"),
    (dict(sigma_end=1.0), r"sigma_end must be a number in \(0, 0.7\]"),
    (dict(learning_rate_end=0.95), "learning_rate_end"),
    (dict(anneal_start=1.5), "anneal_start"),
    (dict(neighborhood="bubble"), r"\['gaussian', 'paper', 'printed'\]"),
    (dict(update="oja"), r"\['kohonen', 'printed'\]"),
    (dict(topology="torus"), r"\['hexagonal', 'rectangular'\]"),
    (dict(init="zeros"), r"\['pca', 'random', 'sample'\]"),
    (dict(training="minibatch"), r"\['batch', 'online'\]"),
    (dict(training="batch", update="printed"), "training='batch' needs"),
    (dict(random_state="seed"), "random_state must be"),
    (dict(n_epochs=0), "n_epochs"),
    (dict(schedule="exponential"), r"\['inverse_time', 'paper'\]"),
    (dict(schedule_time_constant=0.0), "schedule_time_constant must be"),
])
def test_bad_map_parameters_raise_at_construction(kwargs, match):
    params = dict(rows=3, cols=3) | kwargs
    with pytest.raises(SomParameterError, match=match):
        SelfOrganizingMap(params.pop("rows"), params.pop("cols"), **params)


def test_bad_parameters_set_later_raise_at_fit():
    m = SelfOrganizingMap(3, 3)
    m.sigma = -1.0
    with pytest.raises(SomParameterError, match="sigma"):
        m.fit(np.zeros((5, 2)))
    with pytest.raises(SomParameterError, match="valid ones are"):
        m.set_params(sigmaa=1.0)


def _maps(**kw):
    return SelfOrganizingMap(3, 3, **kw), SelfOrganizingMap(3, 3, **kw)


@pytest.mark.parametrize("kwargs, match", [
    (dict(readout="mean"), r"\['weighted', 'winner'\]"),
    (dict(activation="relu"), r"\['authors_tanh', 'constant', 'gaussian', 'tanh'\]"),
    (dict(hebbian_rule="anti"), r"\['oja', 'positive'\]"),
    (dict(link_scope="all"), r"\['neighborhood', 'winners'\]"),
    (dict(link_normalization="l2"), r"\['column', 'none', 'row'\]"),
    (dict(unlinked="zero"), r"\['nearest', 'raise'\]"),
    (dict(hebbian_rate=0.0), "hebbian_rate"),
    (dict(top_k=0), "top_k"),
    (dict(activation_width=-1.0), "activation_width"),
    (dict(standardize="yes"), "standardize"),
])
def test_bad_association_parameters_raise(kwargs, match):
    with pytest.raises(SomParameterError, match=match):
        HebbianAssociation(*_maps(), **kwargs)


def test_maps_must_share_the_iteration_count_and_be_maps():
    with pytest.raises(SomParameterError, match="same sample each iteration"):
        HebbianAssociation(SelfOrganizingMap(3, 3, n_iterations=10), SelfOrganizingMap(3, 3))
    with pytest.raises(SomParameterError, match="must be a SelfOrganizingMap"):
        HebbianAssociation(SelfOrganizingMap(3, 3), "map")


@pytest.mark.parametrize("X", [np.zeros((0, 3)), np.zeros((4, 0)), np.zeros((2, 2, 2)),
                               [["a", "b"]], np.array([[1.0, np.nan]]),
                               np.array([[np.inf, 1.0]])])
def test_unusable_data_raises(X):
    with pytest.raises(SomDataError):
        SelfOrganizingMap(2, 2).fit(X)


@settings(max_examples=30, deadline=None)
@given(hnp.arrays(np.float64, hnp.array_shapes(min_dims=2, max_dims=2, min_side=1, max_side=6),
                  elements=st.sampled_from([0.0, 1.0, np.nan, np.inf, -np.inf])))
def test_fit_accepts_finite_data_and_rejects_the_rest(X):
    m = SelfOrganizingMap(2, 2, n_iterations=5, random_state=0)
    if np.isfinite(X).all():
        assert m.fit(X).weights_.shape == (4, X.shape[1])
    else:
        with pytest.raises(SomDataError, match="NaN or inf"):
            m.fit(X)


def test_queries_before_fit_raise_not_fitted():
    m = SelfOrganizingMap(2, 2)
    for call in (m.predict, m.transform, m.quantization_error, m.topographic_error):
        with pytest.raises(NotFittedError, match="not fitted"):
            call(np.zeros((1, 2)))
    h = HebbianAssociation(*_maps())
    for call in (h.predict, h.input_winner, h.input_distance):
        with pytest.raises(NotFittedError):
            call(np.zeros((1, 2)))
    with pytest.raises(NotFittedError):
        h.linked_output_units()
    with pytest.raises(NotFittedError):
        h.save("never-written.npz")


def test_wrong_dimension_and_mismatched_pairs_raise():
    m = SelfOrganizingMap(2, 2, n_iterations=10).fit(np.zeros((5, 3)))
    with pytest.raises(SomDataError, match="fitted on 3"):
        m.predict(np.zeros((1, 2)))
    with pytest.raises(SomDataError, match="same number of samples"):
        HebbianAssociation(*_maps()).fit(np.zeros((5, 3)), np.zeros((4, 2)))


def test_every_som_error_is_a_som_error():
    for exc in (SomParameterError, SomDataError, NotFittedError):
        assert issubclass(exc, SomError)
    assert issubclass(SomParameterError, ValueError)
