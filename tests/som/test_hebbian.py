"""HebbianAssociation: training, links, readouts and options."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from som import HebbianAssociation, SelfOrganizingMap, UnlinkedUnitError


def _model(n_it=1500, size=(6, 6), seed=0, **kw):
    maps = [SelfOrganizingMap(*size, n_iterations=n_it) for _ in range(2)]
    return HebbianAssociation(*maps, random_state=seed, **kw)


@pytest.fixture(scope="module")
def fitted(pairs):
    X, Y = pairs
    return _model().fit(X, Y)


def _rows_of(P, W):
    """Index of the row of W equal to each row of P (-1 where none is)."""
    eq = (P[:, None, :] == W[None, :, :]).all(axis=2)
    return np.where(eq.any(axis=1), eq.argmax(axis=1), -1)


def test_winner_readout_returns_exactly_the_linked_output_units_weights(fitted, pairs):
    X, _ = pairs
    P = fitted.predict(X)
    assert P.shape == (X.shape[0], 4)
    rows = _rows_of(P, fitted.output_map.weights_)
    assert (rows >= 0).all()
    expected = fitted.linked_output_units()[fitted.input_winner(X)]
    assert np.array_equal(rows, expected)
    assert np.array_equal(expected, fitted.links_.argmax(axis=1)[fitted.input_winner(X)])


def test_links_start_at_zero_and_grow_by_rate_times_activations(fitted, pairs):
    links = fitted.links_
    assert links.shape == (36, 36) and (links >= 0).all()
    # tanh activation lies in (0.5, 1] for d >= 0: each iteration adds (0.25, 1] * rate.
    n_it, rate = fitted.n_iter_, fitted.hebbian_rate
    assert 0.25 * n_it * rate < links.sum() <= n_it * rate
    assert np.count_nonzero(links) <= n_it
    fresh = _model(n_it=1)
    fresh.fit(*pairs)
    assert np.count_nonzero(fresh.links_) == 1


@pytest.mark.parametrize("activation, readout", [("tanh", "winner"), ("gaussian", "winner"),
                                                 ("gaussian", "weighted")])
def test_prediction_recovers_a_one_to_one_relation(invertible, activation, readout):
    X, Y = invertible
    m = _model(n_it=3000, size=(8, 8), activation=activation, readout=readout).fit(X, Y)
    err = np.abs(m.predict(X) - Y).mean()
    assert err < 0.35 * np.abs(Y - Y.mean(axis=0)).mean()


def test_same_seed_same_maps_and_links(pairs):
    a, b = _model(seed=3).fit(*pairs), _model(seed=3).fit(*pairs)
    c = _model(seed=4).fit(*pairs)
    for m in ("input_map", "output_map"):
        assert getattr(a, m).weights_.tobytes() == getattr(b, m).weights_.tobytes()
    assert a.links_.tobytes() == b.links_.tobytes()
    assert not np.array_equal(a.links_, c.links_)


def test_input_distance_is_the_papers_table1_measure(fitted, pairs):
    X, _ = pairs
    d = fitted.input_distance(X)
    w = fitted.input_map.weights_[fitted.input_winner(X)]
    assert np.allclose(d, np.linalg.norm(X - w, axis=1))
    assert np.allclose(d, fitted.input_map.winner_distance(X))


def test_weighted_readout_blends_top_links(pairs):
    X, Y = pairs
    m = _model(activation="gaussian", top_k=4).fit(X, Y)
    P = m.predict(X, readout="weighted")
    assert P.shape == Y.shape and np.isfinite(P).all()
    lo, hi = m.output_map.weights_.min(0), m.output_map.weights_.max(0)
    assert np.all((P >= lo - 1e-12) & (P <= hi + 1e-12))  # a convex combination
    # top_k=1 picks the single best-scoring link: one output unit (up to rounding).
    one = m.set_params(top_k=1).predict(X, readout="weighted")
    W = m.output_map.weights_
    assert np.allclose(np.abs(one[:, None, :] - W[None]).max(axis=2).min(axis=1), 0.0,
                       atol=1e-12)
    # The paper's nearly flat tanh activation lets the strongest links win
    # everywhere, so the weighted readout needs a sharp activation to help.
    flat = _model(top_k=4).fit(X, Y).predict(X, readout="weighted")
    assert np.abs(flat - Y).mean() > np.abs(P - Y).mean()


def test_neighbourhood_links_spread_over_many_pairs(pairs):
    X, Y = pairs
    m = _model(link_scope="neighborhood", n_it=300).fit(X, Y)
    assert np.count_nonzero(m.links_) > 300
    assert (m.links_ >= 0).all()


@pytest.mark.parametrize("norm, axis", [("row", 1), ("column", 0)])
def test_link_normalization(fitted, pairs, norm, axis):
    m = _model(link_normalization=norm).fit(*pairs)
    sums = m.links_.sum(axis=axis)
    assert np.allclose(sums[sums > 0], 1.0)
    assert np.array_equal(m.raw_links_, fitted.raw_links_)


def test_standardize_changes_winners_not_units(pairs):
    X, Y = pairs
    Xs = X * np.array([1000.0, 1.0, 0.001])  # wildly different scales per dimension
    m = _model(standardize=True).fit(Xs, Y)
    assert np.allclose(m.input_map.weights_.std(0), 1.0, atol=0.5)  # model units
    W = m.input_weights_  # back in X's units
    assert np.all((W.min(0) >= Xs.min(0) - 1e-9) & (W.max(0) <= Xs.max(0) + 1e-9))
    P = m.predict(Xs)
    assert (_rows_of(P, m.output_weights_) >= 0).all()
    assert np.allclose(m.input_distance(Xs), np.linalg.norm(Xs - W[m.input_winner(Xs)], axis=1))


def test_unlinked_units_borrow_or_raise(pairs):
    X, Y = pairs
    m = _model(n_it=5).fit(X, Y)  # 5 iterations: most input units never won
    linked = m.linked_output_units()
    assert (linked >= 0).all()
    m.set_params(unlinked="raise")
    raw = m.linked_output_units()
    assert (raw == -1).sum() >= 36 - 5
    with pytest.raises(UnlinkedUnitError, match="unlinked='nearest'"):
        m.predict(X)


def test_partial_fit_continues_links_and_schedules(pairs):
    X, Y = pairs
    a = _model(n_it=1000).partial_fit(X[:200], Y[:200])
    b = _model(n_it=1000).partial_fit(X[:200], Y[:200])
    a.partial_fit(X[200:1000], Y[200:1000])
    b.partial_fit(X[200:600], Y[200:600]).partial_fit(X[600:1000], Y[600:1000])
    assert a.n_iter_ == b.n_iter_ == 1000
    assert np.array_equal(a.links_, b.links_)
    assert np.array_equal(a.output_map.weights_, b.output_map.weights_)


def test_batch_maps_get_links_from_the_trained_maps(pairs):
    maps = [SelfOrganizingMap(5, 5, training="batch", n_epochs=5, n_iterations=800)
            for _ in range(2)]
    m = HebbianAssociation(*maps, random_state=0).fit(*pairs)
    assert m.links_.sum() > 0 and m.n_iter_ == 800
    assert (_rows_of(m.predict(pairs[0]), m.output_map.weights_) >= 0).all()


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(5, 60), d_in=st.integers(1, 4),
       d_out=st.integers(1, 4))
def test_winner_readout_is_an_output_unit_on_any_data(seed, n, d_in, d_out):
    rng = np.random.default_rng(seed)
    X, Y = rng.normal(size=(n, d_in)), rng.normal(size=(n, d_out))
    maps = [SelfOrganizingMap(3, 2, n_iterations=50), SelfOrganizingMap(2, 3, n_iterations=50)]
    m = HebbianAssociation(*maps, random_state=seed).fit(X, Y)
    P = m.predict(rng.normal(size=(7, d_in)))
    assert P.shape == (7, d_out)
    assert (_rows_of(P, m.output_map.weights_) >= 0).all()
