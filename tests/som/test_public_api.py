"""The public methods other trainers use to drive a map and an association."""

from __future__ import annotations

import numpy as np
import pytest

from som import (
    HebbianAssociation,
    NotFittedError,
    SelfOrganizingMap,
    SomDataError,
    SomTrainingError,
    Standardizer,
)
from som import _kernels as K


def test_a_plan_run_by_hand_trains_exactly_as_fit(square):
    fitted = SelfOrganizingMap(4, 5, n_iterations=800, random_state=3).fit(square)
    m = SelfOrganizingMap(4, 5, n_iterations=800, random_state=3)
    rng = np.random.default_rng(3)
    m.initialize(square, rng)
    assert m.is_fitted and m.n_iter_ == 0
    idx = rng.integers(0, square.shape[0], size=800)
    plan = m.online_plan(800)
    assert plan.weights.shape == (2, 20) and plan.eta.shape == plan.c.shape == (800,)
    K.train_online(plan.weights, square, idx, plan.eta, plan.c, *plan.geometry, plan.workspace)
    m.set_trained_weights(plan.weights, 800)
    np.testing.assert_array_equal(m.weights_, fitted.weights_)
    assert m.n_iter_ == fitted.n_iter_ == 800


def test_without_learning_holds_the_map_still(square):
    m = SelfOrganizingMap(3, 3, n_iterations=100, random_state=0).fit(square)
    plan = m.online_plan(10).without_learning()
    assert not plan.eta.any() and (plan.c == plan.c[-1]).all()
    before = plan.weights.copy()
    K.train_online(plan.weights, square, np.arange(10), plan.eta, plan.c, *plan.geometry,
                   plan.workspace)
    np.testing.assert_array_equal(plan.weights, before)


def test_train_batch_is_what_fit_runs(square):
    kw = dict(training="batch", n_epochs=3, random_state=1)
    fitted = SelfOrganizingMap(4, 4, **kw).fit(square)
    m = SelfOrganizingMap(4, 4, **kw).initialize(square, np.random.default_rng(1))
    np.testing.assert_array_equal(m.train_batch(square).weights_, fitted.weights_)


def test_methods_need_a_fitted_map():
    m = SelfOrganizingMap(2, 2)
    for call in (lambda: m.online_plan(3), lambda: m.train_batch(np.zeros((3, 2))),
                 lambda: m.set_trained_weights(np.zeros((2, 4)), 1)):
        with pytest.raises(NotFittedError):
            call()


def test_trained_weights_are_checked(square):
    m = SelfOrganizingMap(2, 2, n_iterations=10).fit(square)
    with pytest.raises(SomDataError, match="feature-major"):
        m.set_trained_weights(np.zeros((4, 2)), 1)
    with pytest.raises(SomTrainingError, match="diverged"):
        m.set_trained_weights(np.full((2, 4), np.inf), 1)


def test_set_fitted_state_of_a_map(square):
    w = np.arange(12.0).reshape(6, 2)
    m = SelfOrganizingMap(2, 3).set_fitted_state(w, n_iter=5)
    assert m.is_fitted and m.n_features_in_ == 2 and m.n_iter_ == 5
    np.testing.assert_array_equal(m.weights_, w)
    w[0, 0] = 99.0
    assert m.weights_[0, 0] == 0.0  # copied
    with pytest.raises(SomDataError, match="6 units"):
        SelfOrganizingMap(2, 3).set_fitted_state(np.zeros((5, 2)))
    with pytest.raises(SomDataError, match="NaN"):
        SelfOrganizingMap(2, 3).set_fitted_state(np.full((6, 2), np.nan))


def _pair():
    a = SelfOrganizingMap(2, 2).set_fitted_state(np.zeros((4, 3)))
    b = SelfOrganizingMap(2, 3).set_fitted_state(np.zeros((6, 2)))
    return HebbianAssociation(a, b)


def test_set_fitted_state_of_an_association():
    state = dict(raw_links=np.eye(4, 6), activation_widths=[1.0, 2.0],
                 x_scaler=Standardizer.identity(3), y_scaler=Standardizer.identity(2))
    h = _pair().set_fitted_state(**state, n_iter=7)
    assert h.is_fitted and h.n_iter_ == 7
    np.testing.assert_array_equal(h.links_, np.eye(4, 6))
    np.testing.assert_array_equal(h.linked_output_units(), [0, 1, 2, 3])
    for change, match in (({"raw_links": -np.eye(4, 6)}, "raw_links"),
                          ({"raw_links": np.eye(4, 5)}, "raw_links"),
                          ({"activation_widths": [1.0, 0.0]}, "activation_widths"),
                          ({"x_scaler": Standardizer.identity(2)}, "x_scaler")):
        with pytest.raises(SomDataError, match=match):
            _pair().set_fitted_state(**{**state, **change})


def test_an_association_needs_fitted_maps():
    h = HebbianAssociation(SelfOrganizingMap(2, 2), SelfOrganizingMap(2, 2))
    assert not h.is_fitted
    with pytest.raises(NotFittedError):
        h.set_fitted_state(raw_links=np.ones((4, 4)), activation_widths=[1, 1],
                           x_scaler=Standardizer.identity(1), y_scaler=Standardizer.identity(1))
