"""The interest models: choices in their space, determinism, progress-driven choice, splits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from babbling.errors import ConfigError, DataError
from babbling.explore.interest import (
    discretized_progress,
    gmm_progress,
    learning_progress,
    random_goal,
    random_motor,
)
from babbling.explore.protocols import GOAL, INTEREST_MODELS, MOTOR, InterestModel, make_interest
from babbling.goal import goal_box
from nao_kin.bodies import get_body

NAMES = ["random_motor", "random_goal", "learning_progress", "discretized_progress",
         "gmm_progress"]


@pytest.fixture(scope="module")
def nao():
    return get_body("nao")


@pytest.fixture(scope="module")
def box(nao):
    return tuple(np.array(v) for v in goal_box(nao))


def rising_corner_run(model, box, n, seed):
    """``n`` cycles: error falls with the attempts in the lower corner eighth, flat elsewhere."""
    mid = 0.5 * (box[0] + box[1])
    rng, noise = np.random.default_rng(seed), np.random.default_rng(100 + seed)
    in_corner, choices = 0, []
    for _ in range(n):
        g = model.choose(rng)
        if model.space == MOTOR:
            e = math.nan
        elif (g < mid).all():
            in_corner += 1
            e = 0.05 * math.exp(-in_corner / 1000)
        else:
            e = max(0.0, 0.05 + 0.001 * noise.standard_normal())
        model.record(g, np.full(3, np.nan), e)
        choices.append(g)
    return np.array(choices)


def test_every_model_is_registered_and_follows_the_protocol(nao, box):
    for name in NAMES:
        assert name in INTEREST_MODELS
        model = make_interest(name, nao, box)
        assert isinstance(model, InterestModel)
        assert model.space == (MOTOR if name == "random_motor" else GOAL)


@pytest.mark.parametrize("name", NAMES)
def test_choices_lie_in_the_space(name, nao, box):
    model = make_interest(name, nao, box)
    q = rising_corner_run(model, box, 3000, seed=0)
    if name == "random_motor":
        ranges = np.asarray(nao.babbling_ranges_rad)
        assert q.shape == (3000, nao.n_arm)
        assert (q >= ranges[:, 0]).all() and (q <= ranges[:, 1]).all()
        assert (q >= nao.arm_lower).all() and (q <= nao.arm_upper).all()
        # spread over the ranges, not stuck in a corner
        assert (q.min(axis=0) < ranges[:, 0] + 0.05).all()
        assert (q.max(axis=0) > ranges[:, 1] - 0.05).all()
    else:
        assert q.shape == (3000, 3)
        assert (q >= box[0]).all() and (q <= box[1]).all()


def test_random_motor_draws_as_the_uniform_strategy(nao, box):
    from babbling.strategies import get_strategy

    model = make_interest("random_motor", nao, box)
    rng = np.random.default_rng(7)
    ours = np.array([model.choose(rng) for _ in range(5)])
    s = get_strategy("uniform").bind(nao)
    theirs = np.random.default_rng(7).uniform(s.low, s.high, (5, nao.n_arm))
    assert np.array_equal(ours, theirs)
    assert model.regions() == []


@pytest.mark.parametrize("name", NAMES)
def test_determinism_by_seed(name, nao, box):
    a = rising_corner_run(make_interest(name, nao, box), box, 1500, seed=3)
    b = rising_corner_run(make_interest(name, nao, box), box, 1500, seed=3)
    c = rising_corner_run(make_interest(name, nao, box), box, 1500, seed=4)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


@pytest.mark.parametrize("name", ["learning_progress", "discretized_progress"])
@pytest.mark.parametrize("seed", [0, 2])
def test_the_rising_region_is_chosen_more_often(name, seed, nao, box):
    g = rising_corner_run(make_interest(name, nao, box), box, 6000, seed)
    mid = 0.5 * (box[0] + box[1])
    share = (g[2000:] < mid).all(axis=1).mean()
    assert share > 2 * 0.125  # the corner is an eighth of the box


def test_random_goal_does_not_prefer_the_rising_region(nao, box):
    # The control of the test above: without interest, the corner gets its eighth.
    g = rising_corner_run(make_interest("random_goal", nao, box), box, 6000, 0)
    share = (g[2000:] < 0.5 * (box[0] + box[1])).all(axis=1).mean()
    assert 0.09 < share < 0.16
    (region,) = make_interest("random_goal", nao, box).regions()
    assert region.n_attempts == 0 and region.interest == 0.0


def _covers_exactly(regions, box, rng):
    """The regions tile the box: volumes add up, every point lies in exactly one (half-open)."""
    vol = sum(float(np.prod(r.high_m - r.low_m)) for r in regions)
    assert vol == pytest.approx(float(np.prod(box[1] - box[0])), rel=1e-12)
    for p in rng.uniform(box[0], box[1], (500, 3)):
        inside = [((r.low_m <= p) & (p < r.high_m)).all() for r in regions]
        assert sum(inside) == 1


def test_a_region_splits_once_past_the_threshold_and_the_children_tile_it(nao, box):
    model = learning_progress.make(nao, box, max_points_per_region=20, window=10)
    rng = np.random.default_rng(0)
    for i in range(20):
        model.record(model.choose(rng), np.zeros(3), 0.05 - 0.001 * i)
    assert len(model.regions()) == 1 and model.regions()[0].n_attempts == 20
    model.record(model.choose(rng), np.zeros(3), 0.03)
    a, b = model.regions()
    assert a.n_attempts + b.n_attempts == 21
    assert min(a.n_attempts, b.n_attempts) >= math.ceil(0.25 * 21)
    dim = int(np.flatnonzero(a.high_m != box[1])[0])
    assert a.high_m[dim] == b.low_m[dim]  # the cut, shared exactly
    assert np.array_equal(a.low_m, box[0]) and np.array_equal(b.high_m, box[1])
    others = [d for d in range(3) if d != dim]
    assert np.array_equal(a.high_m[others], box[1][others])
    assert np.array_equal(b.low_m[others], box[0][others])


@pytest.mark.parametrize("name", ["learning_progress", "discretized_progress"])
def test_regions_tile_the_box_and_count_every_attempt(name, nao, box):
    params = {"max_points_per_region": 30, "window": 20} if name == "learning_progress" else {}
    model = make_interest(name, nao, box, **params)
    rising_corner_run(model, box, 2000, seed=1)
    regions = model.regions()
    assert len(regions) > 8
    assert sum(r.n_attempts for r in regions) == 2000
    assert all(r.interest >= 0.0 for r in regions) and any(r.interest > 0 for r in regions)
    _covers_exactly(regions, box, np.random.default_rng(5))


def test_discretized_cells(nao, box):
    model = discretized_progress.make(nao, box, cells_per_axis=3)
    assert len(model.regions()) == 27
    model.record(box[1].copy(), np.zeros(3), 0.01)  # the upper corner is in the last cell
    assert model.regions()[-1].n_attempts == 1


BAD = [
    (learning_progress.make, {"max_points_per_region": 2}, "max_points_per_region"),
    (learning_progress.make, {"window": 3}, "window"),
    (learning_progress.make, {"window": 0}, "window"),
    (learning_progress.make, {"window": 60, "max_points_per_region": 50}, "window"),
    (learning_progress.make, {"min_child_fraction": 0.7}, "min_child_fraction"),
    (learning_progress.make, {"explore_share": 1.5}, "explore_share"),
    (learning_progress.make, {"worst_share": -0.1}, "worst_share"),
    (learning_progress.make, {"explore_share": 0.6, "worst_share": 0.5}, "explore_share"),
    (learning_progress.make, {"worst_sigma_frac": 0.0}, "worst_sigma_frac"),
    (discretized_progress.make, {"cells_per_axis": 0}, "cells_per_axis"),
    (discretized_progress.make, {"cells_per_axis": 64}, "cells_per_axis"),
    (discretized_progress.make, {"window": 7}, "window"),
    (gmm_progress.make, {"n_components": 0}, "n_components"),
    (gmm_progress.make, {"n_samples": 5}, "n_samples"),
    (gmm_progress.make, {"update_frequency": 0}, "update_frequency"),
    (gmm_progress.make, {"max_iter": 0}, "max_iter"),
    (gmm_progress.make, {"tol": -1.0}, "tol"),
    (gmm_progress.make, {"regularization": 0.0}, "regularization"),
    (gmm_progress.make, {"explore_share": 1.0}, "explore_share"),
    (gmm_progress.make, {"mass_weighted": 1}, "mass_weighted"),
    (gmm_progress.make, {"n_samples": 2.5}, "n_samples"),
    (random_motor.make, {"ranges_rad": ((0.0, 0.1),)}, "ranges_rad"),
    (random_motor.make, {"ranges_rad": ((-9.0, 0.1),) * 4}, "ranges_rad"),
]


@pytest.mark.parametrize(("factory", "params", "word"), BAD)
def test_bad_parameters_name_the_parameter(factory, params, word, nao, box):
    with pytest.raises(ConfigError, match=word):
        factory(nao, box, **params)


@pytest.mark.parametrize("factory", [random_goal.make, learning_progress.make,
                                     discretized_progress.make, gmm_progress.make])
@pytest.mark.parametrize("bad_box", [((0, 0, 0), (1, 1)), ((0, 0, 0), (1, 0, 1)),
                                     ((0, 0, math.nan), (1, 1, 1)), "box"])
def test_bad_goal_box(factory, bad_box, nao):
    with pytest.raises(ConfigError, match="goal_box_m"):
        factory(nao, bad_box)


def test_unknown_parameter_and_bad_error(nao, box):
    with pytest.raises(TypeError):
        learning_progress.make(nao, box, max_points=5)
    model = learning_progress.make(nao, box)
    with pytest.raises(DataError, match="error_m"):
        model.record(box[0], np.zeros(3), math.nan)
    with pytest.raises(DataError, match="error_m"):
        model.record(box[0], np.zeros(3), math.inf)
    with pytest.raises(DataError, match="goal"):
        model.record(np.zeros(2), np.zeros(3), 0.1)
