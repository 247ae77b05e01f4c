"""Growing a trained pair: corners and on-grid units keep their weights, links carry over."""

from __future__ import annotations

import numpy as np
import pytest

from som import HebbianAssociation, SelfOrganizingMap, SomParameterError
from som.growth import corner_units, grow_association, grow_map, interpolation_matrix


def _pair(X, Y, size=5, n=2000):
    return HebbianAssociation(SelfOrganizingMap(size, size, n_iterations=n, random_state=1),
                              SelfOrganizingMap(size, size, n_iterations=n, random_state=2),
                              random_state=3).fit(X, Y)


@pytest.fixture(scope="module")
def small(pairs):
    X, Y = pairs
    return _pair(X, Y)


def test_interpolation_matrix_is_a_partition_of_unity():
    B = interpolation_matrix(5, 5, 15, 15)
    assert B.shape == (225, 25)
    assert (B >= 0).all()
    np.testing.assert_allclose(B.sum(axis=1), 1.0)
    np.testing.assert_array_equal(interpolation_matrix(3, 4, 3, 4), np.eye(12))


def test_growth_preserves_corners_and_links(small):
    grown = grow_association(small, 15, 15, link_scale=1.0)
    old_c, new_c = corner_units(5, 5), corner_units(15, 15)
    for old_map, new_map in ((small.input_map, grown.input_map),
                             (small.output_map, grown.output_map)):
        assert new_map.weights_.shape == (225, old_map.weights_.shape[1])
        np.testing.assert_array_equal(new_map.weights_[new_c], old_map.weights_[old_c])
    np.testing.assert_allclose(grown.raw_links_[np.ix_(new_c, new_c)],
                               small.raw_links_[np.ix_(old_c, old_c)], rtol=1e-12)
    default = grow_association(small, 15, 15)
    np.testing.assert_allclose(default.raw_links_.sum(), small.raw_links_.sum(), rtol=1e-12)


def test_on_grid_growth_keeps_every_unit_and_its_strongest_link(small):
    grown = grow_association(small, 9, 9)  # every old unit lands on a new grid point
    old_at_new = np.array([2 * r * 9 + 2 * c for r in range(5) for c in range(5)])
    np.testing.assert_allclose(grown.input_map.weights_[old_at_new], small.input_map.weights_)
    np.testing.assert_allclose(grown.output_map.weights_[old_at_new],
                               small.output_map.weights_)
    linked = grown.linked_output_units()[old_at_new]
    np.testing.assert_array_equal(linked, old_at_new[small.linked_output_units()])


def test_grown_pair_keeps_training_and_is_seed_deterministic(small, pairs):
    X, Y = pairs
    runs = []
    for _ in range(2):
        g = grow_association(small, 10, 10, n_iterations=1000)
        idx = np.random.default_rng(0).integers(0, len(X), 1000)
        g.partial_fit(X[idx], Y[idx])
        runs.append(g)
    assert runs[0].n_iter_ == 1000
    np.testing.assert_array_equal(runs[0].links_, runs[1].links_)
    assert runs[0].predict(X[:5]).shape == (5, 4)
    # the small model is untouched
    assert small.input_map.weights_.shape == (25, 3)


def test_growth_rejects_shrinking_and_unfitted(small):
    with pytest.raises(SomParameterError, match="cannot grow"):
        grow_map(small.input_map, 3, 3)
    with pytest.raises(SomParameterError, match="link_scale"):
        grow_association(small, 6, 6, link_scale=-1.0)
    with pytest.raises(Exception, match="not fitted"):
        grow_map(SelfOrganizingMap(2, 2), 4, 4)
