"""The printed update diverges, and fit says so, at every map size."""

from __future__ import annotations

import numpy as np
import pytest

from som import HebbianAssociation, SelfOrganizingMap, SomTrainingError
from som.divergence import DIVERGENCE_FACTOR, check_diverged, reference_scale


@pytest.mark.parametrize("side", [5, 15])
def test_the_printed_update_raises_at_5x5_and_15x15(side, pairs):
    X, Y = pairs
    maps = [SelfOrganizingMap(side, side, update="printed") for _ in range(2)]
    with pytest.raises(SomTrainingError, match="training diverged"):
        HebbianAssociation(*maps, random_state=0).fit(X, Y)


@pytest.mark.parametrize("side", [5, 15])
def test_a_single_printed_map_raises_too(side, pairs):
    X, _ = pairs
    with pytest.raises(SomTrainingError, match="update='printed'"):
        SelfOrganizingMap(side, side, update="printed", random_state=1).fit(X)


@pytest.mark.parametrize("side", [5, 15])
def test_the_kohonen_update_stays_within_the_data_s_range(side, pairs):
    X, _ = pairs
    m = SelfOrganizingMap(side, side, random_state=1).fit(X)
    lo, hi = X.min(axis=0), X.max(axis=0)
    assert np.all(m.weights_ >= lo - 1e-12) and np.all(m.weights_ <= hi + 1e-12)


def test_finite_weights_far_beyond_the_data_count_as_diverged():
    Z = np.array([[0.0, 0.0], [1.0, 2.0]])
    ref = reference_scale(Z)
    assert ref[1] == 2.0
    check_diverged(Z, ref, 10, "test")  # the data themselves are fine
    far = Z + [DIVERGENCE_FACTOR * 2.0 + 2.0, 0.0]
    with pytest.raises(SomTrainingError, match="more than 1000 x the data's extent"):
        check_diverged(far, ref, 10, "test")
    with pytest.raises(SomTrainingError, match="non-finite"):
        check_diverged(np.array([[np.inf, 0.0]]), ref, 10, "test")
