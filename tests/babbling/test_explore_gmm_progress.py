"""The ``gmm_progress`` interest model: its EM, its choice by competence progress, its regions."""

from __future__ import annotations

import numpy as np
import pytest

from babbling.explore.interest import _gmm, gmm_progress
from babbling.goal import goal_box
from nao_kin.bodies import get_body


@pytest.fixture(scope="module")
def box():
    """The Nao's goal box (the model does not use the body itself)."""
    return tuple(np.array(v) for v in goal_box(get_body("nao")))


def test_em_recovers_well_separated_clusters():
    rng = np.random.default_rng(0)
    centres = np.array([[0.0] * 5, [8.0, 0, 0, 0, 0], [0, 8.0, 0, 8.0, 0]])
    X = np.concatenate([c + 0.5 * rng.standard_normal((40, 5)) for c in centres])
    weights, means, covs, resp, history = _gmm.fit_mixture(X, 3, 1e-2)
    order = [int(np.argmin(((means - c) ** 2).sum(axis=1))) for c in centres]
    assert sorted(order) == [0, 1, 2]
    np.testing.assert_allclose(means[order], centres, atol=0.3)
    np.testing.assert_allclose(weights[order], 1 / 3, atol=1e-6)
    np.testing.assert_allclose(resp.sum(axis=1), 1.0, atol=1e-12)
    assert (resp.argmax(axis=1) == np.repeat(order, 40)).all()
    np.testing.assert_allclose(covs[order[0]], 0.25 * np.eye(5), atol=0.2)


@pytest.mark.parametrize("seed", range(5))
def test_em_objective_never_decreases(seed):
    """The penalized log-likelihood EM maximizes, on windows like the model's (40 x 5, 6)."""
    rng = np.random.default_rng(seed)
    X = rng.standard_normal((40, 5)) * [1, 2, 0.5, 1, 3] + rng.integers(0, 3, (40, 1))
    *_, history = _gmm.fit_mixture(X, 6, 1e-2, max_iter=200, tol=0.0)
    assert len(history) >= 2 and np.isfinite(history).all()
    assert (np.diff(history) >= -1e-9 * np.abs(history[1:])).all()


def test_em_initialization_is_deterministic_and_picks_spread_rows():
    X = np.array([[0.0, 0], [1, 0], [10, 0], [0, 10], [0.5, 0.5]])
    means = _gmm.farthest_point_means(X, 3)
    # nearest the mean (2.3, 2.1) first, then the farthest row from it, then from both
    np.testing.assert_array_equal(means, X[[4, 2, 3]])


def feed(model, box, trend_a, seed):
    """40 attempts alternating between halves A (x below the middle) and B, then 4,000 goals
    drawn; the share of them in A. The error in A falls over time (``trend_a`` 1: rising
    competence) or stays flat (0); flat in B; noise of 2 mm everywhere."""
    rng = np.random.default_rng(seed)
    mid = 0.5 * (box[0][0] + box[1][0])
    high_a, low_b = box[1].copy(), box[0].copy()
    high_a[0] = low_b[0] = mid
    for t in range(model.n_samples):
        if t % 2 == 0:
            g = rng.uniform(box[0], high_a)
            e = 0.05 - trend_a * 0.045 * t / model.n_samples
        else:
            g = rng.uniform(low_b, box[1])
            e = 0.05
        model.record(g, np.full(3, np.nan), e + 0.002 * rng.standard_normal())
    draws = np.array([model.choose(rng) for _ in range(4000)])
    assert (draws >= box[0]).all() and (draws <= box[1]).all()
    return (draws[:, 0] < mid).mean()


def test_the_half_where_competence_rises_gets_more_goals(box):
    """Over 12 seeds (one fit each is noisy: EM may spend several components on a half)."""
    rising = np.array([feed(gmm_progress.make(None, box), box, 1, s) for s in range(12)])
    flat = np.array([feed(gmm_progress.make(None, box), box, 0, s) for s in range(12)])
    assert rising.mean() > 0.52 and abs(flat.mean() - 0.5) < 0.05
    assert (rising - flat).mean() > 0.03 and (rising > flat).sum() >= 9


def test_goals_uniform_until_the_first_fit_and_fits_on_schedule(box):
    model = gmm_progress.make(None, box)
    rng = np.random.default_rng(1)
    goals = []
    for t in range(69):
        g = model.choose(rng)
        goals.append(g)
        model.record(g, np.full(3, np.nan), 0.01 * (t % 7))
        assert model.n_fits == (0 if t + 1 < 40 else 1 + (t + 1 - 40) // 10)
    first = np.array(goals[:40])
    assert (first >= box[0]).all() and (first <= box[1]).all()
    assert (np.ptp(first, axis=0) > 0.7 * (box[1] - box[0])).all()  # spread over the box


def test_regions_one_box_per_component(box):
    model = gmm_progress.make(None, box)
    (whole,) = model.regions()
    assert whole.interest == 0.0 and whole.n_attempts == 0
    np.testing.assert_array_equal(whole.low_m, box[0])
    rng = np.random.default_rng(2)
    for _ in range(57):
        model.record(model.choose(rng), np.full(3, np.nan), 0.1 * rng.random())
    regions = model.regions()
    assert len(regions) == gmm_progress.N_COMPONENTS
    assert sum(r.n_attempts for r in regions) == gmm_progress.N_SAMPLES
    for r in regions:
        assert (r.low_m >= box[0]).all() and (r.high_m <= box[1]).all()
        assert (r.low_m <= r.high_m).all() and r.interest >= 0.0
    # interest: exp of the time-competence covariance for each supported component
    supported = model._weights * gmm_progress.N_SAMPLES >= 1.0
    np.testing.assert_allclose([r.interest for r in regions],
                               np.where(supported, np.exp(model._covs[:, 0, 4]), 0.0))


def test_a_constant_competence_column_is_handled(box):
    """Every attempt failed: one competence, a column of zeros after standardizing."""
    model = gmm_progress.make(None, box)
    rng = np.random.default_rng(3)
    for _ in range(80):
        model.record(model.choose(rng), np.full(3, np.nan), 0.3)
    assert model.n_fits == 5
    assert all(np.isfinite(r.interest) for r in model.regions())
    g = np.array([model.choose(rng) for _ in range(200)])
    assert (g >= box[0]).all() and (g <= box[1]).all()
