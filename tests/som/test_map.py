"""SelfOrganizingMap: properties of training, queries and options."""

from __future__ import annotations

import numpy as np
import pytest

from som import Grid, SelfOrganizingMap, SomTrainingError
from som.init import initial_weights


@pytest.mark.parametrize("training", ["online", "batch"])
def test_training_drives_the_quantization_error_far_below_the_initial_one(spiral, training):
    m = SelfOrganizingMap(8, 8, n_iterations=4000, training=training, n_epochs=15,
                          random_state=5).fit(spiral)
    w0 = initial_weights(spiral, m.grid, "random", np.random.default_rng(5))
    qe0 = np.linalg.norm(spiral[:, None, :] - w0[None], axis=-1).min(axis=1).mean()
    assert m.quantization_error(spiral) < 0.4 * qe0


def _mean_weight_distance(weights, grid, low, high):
    d_grid = np.sqrt(grid.sq_distances())
    d_w = np.linalg.norm(weights[:, None] - weights[None], axis=-1)
    mask = (d_grid >= low) & (d_grid <= high)
    return d_w[mask].mean()


def test_neighbouring_units_end_closer_than_distant_ones(square):
    m = SelfOrganizingMap(8, 8, n_iterations=6000, sigma=2.0, sigma_end=0.3,
                          neighborhood="gaussian", random_state=0).fit(square)
    near = _mean_weight_distance(m.weights_, m.grid, 1.0, 1.0)
    far = _mean_weight_distance(m.weights_, m.grid, 4.0, np.inf)
    assert near < 0.3 * far
    assert m.topographic_error(square) < 0.1
    # The same statistic on shuffled weights shows no order: the check can fail.
    shuffled = np.random.default_rng(0).permutation(m.weights_)
    assert _mean_weight_distance(shuffled, m.grid, 1.0, 1.0) > 0.7 * _mean_weight_distance(
        shuffled, m.grid, 4.0, np.inf)


def test_two_separated_clusters_both_get_units():
    rng = np.random.default_rng(3)
    centres = np.array([[0.0, 0.0, 0.0], [10.0, 10.0, 10.0]])
    X = np.concatenate([c + 0.1 * rng.standard_normal((500, 3)) for c in centres])
    m = SelfOrganizingMap(4, 4, n_iterations=3000, random_state=1).fit(X)
    for c in centres:
        assert np.linalg.norm(m.weights_ - c, axis=1).min() < 0.5
    assert m.winner_distance(X).max() < 1.0


def test_same_seed_same_bytes_other_seed_other_weights(pairs):
    X, _ = pairs
    a = SelfOrganizingMap(6, 5, n_iterations=2000, random_state=7).fit(X)
    b = SelfOrganizingMap(6, 5, n_iterations=2000, random_state=7).fit(X)
    c = SelfOrganizingMap(6, 5, n_iterations=2000, random_state=8).fit(X)
    assert a.weights_.tobytes() == b.weights_.tobytes()
    assert not np.array_equal(a.weights_, c.weights_)


def test_queries_agree_with_each_other(pairs):
    X, _ = pairs
    m = SelfOrganizingMap(5, 7, n_iterations=1500, random_state=0).fit(X)
    D = m.transform(X[:300])
    assert D.shape == (300, 35) and m.weights_.shape == (35, 3)
    ref = np.linalg.norm(X[:300, None, :] - m.weights_[None], axis=-1)
    assert np.allclose(D, ref, rtol=1e-12, atol=1e-15)
    assert np.array_equal(m.predict(X[:300]), ref.argmin(axis=1))
    assert np.allclose(m.winner_distance(X[:300]), ref.min(axis=1))
    assert m.quantization_error(X[:300]) == pytest.approx(ref.min(axis=1).mean())
    assert m.predict(X[0]).shape == (1,)  # one sample is the batch of one


def test_topographic_error_counts_non_adjacent_best_pairs():
    # Units on a line in the data but scrambled on the grid: every sample errs.
    m = SelfOrganizingMap(1, 4)
    m.weights_ = np.array([[0.0], [2.0], [1.0], [3.0]])  # grid order 0, 2, 1, 3
    m.n_features_in_, m.n_iter_ = 1, 0
    X = np.array([[0.4], [2.6]])  # best pairs (0, 2) and (3, 1): grid distance 2 each
    assert m.topographic_error(X) == 1.0
    assert m.topographic_error(np.array([[1.4]])) == 0.0  # pair (2, 1): adjacent


def test_partial_fit_in_chunks_equals_one_pass(pairs):
    X, _ = pairs
    # The first call initializes from its data, so both start with the same chunk.
    one = SelfOrganizingMap(5, 5, n_iterations=2000, random_state=2).partial_fit(X[:300])
    two = SelfOrganizingMap(5, 5, n_iterations=2000, random_state=2).partial_fit(X[:300])
    assert np.array_equal(one.weights_, two.weights_)
    one.partial_fit(X[300:])
    two.partial_fit(X[300:1100]).partial_fit(X[1100:])
    assert one.n_iter_ == two.n_iter_ == 2000
    assert np.array_equal(one.weights_, two.weights_)


def test_batch_training_orders_and_is_deterministic(square):
    kw = dict(training="batch", n_epochs=15, sigma=2.0, sigma_end=0.5, random_state=4)
    a = SelfOrganizingMap(6, 6, **kw).fit(square)
    b = SelfOrganizingMap(6, 6, **kw).fit(square)
    assert np.array_equal(a.weights_, b.weights_) and a.n_iter_ == 15
    near = _mean_weight_distance(a.weights_, a.grid, 1.0, 1.0)
    assert near < 0.3 * _mean_weight_distance(a.weights_, a.grid, 4.0, np.inf)
    assert a.topographic_error(square) < 0.1


def test_hexagonal_map_trains(square):
    m = SelfOrganizingMap(6, 6, topology="hexagonal", n_iterations=4000, sigma=2.0,
                          sigma_end=0.3, neighborhood="gaussian", random_state=0).fit(square)
    assert m.quantization_error(square) < 0.1
    assert m.topographic_error(square) < 0.15


def test_initializations(pairs):
    X, _ = pairs
    grid, rng = Grid(4, 6), np.random.default_rng(0)
    w = initial_weights(X, grid, "random", rng)
    assert w.shape == (24, 3)
    assert np.all((w >= X.min(0)) & (w <= X.max(0)))
    w = initial_weights(X, grid, "sample", rng)
    assert all((X == row).all(axis=1).any() for row in w)
    w = initial_weights(X, grid, "pca", rng)
    centred = w - X.mean(0)
    assert np.linalg.matrix_rank(centred, tol=1e-10) == 2
    assert np.allclose(w.mean(0), X.mean(0))
    m = SelfOrganizingMap(4, 6, init="pca", n_iterations=500).fit(X)
    assert np.isfinite(m.weights_).all()


def test_printed_update_sign_diverges_and_says_so(square):
    m = SelfOrganizingMap(3, 3, update="printed", n_iterations=5000, random_state=0)
    with pytest.raises(SomTrainingError, match="update='kohonen'"):
        m.fit(square)


def test_every_neighbourhood_gives_the_winner_weight_one(square):
    # On a one-unit map only h(i, i) matters, and all three forms give 1.
    fits = [SelfOrganizingMap(1, 1, neighborhood=nb, n_iterations=300, random_state=0)
            .fit(square).weights_ for nb in ("paper", "gaussian", "printed")]
    assert np.array_equal(fits[0], fits[1]) and np.array_equal(fits[0], fits[2])


def test_sigma_factor_distinguishes_paper_from_standard(square):
    paper = SelfOrganizingMap(5, 5, n_iterations=1000, random_state=0).fit(square)
    standard = SelfOrganizingMap(5, 5, n_iterations=1000, random_state=0,
                                 sigma=0.7 * np.sqrt(np.pi), sigma_end=0.1 * np.sqrt(np.pi),
                                 neighborhood="gaussian").fit(square)
    assert np.allclose(paper.weights_, standard.weights_, rtol=1e-9, atol=1e-12)
