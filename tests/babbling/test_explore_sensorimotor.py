"""babbling.explore.sensorimotor: the three online models against the protocol's promises."""

from __future__ import annotations

import numpy as np
import pytest

from babbling.errors import ConfigError, DataError
from babbling.explore.protocols import (
    SENSORIMOTOR_MODELS,
    SensorimotorModel,
    make_sensorimotor,
)
from babbling.explore.sensorimotor import local_linear, nearest, weighted_nearest  # noqa: F401
from babbling.explore.sensorimotor.voxels import VoxelIndex, scan_k_nearest
from eval.experiments import explore_som  # noqa: F401  (registers som_hebbian)
from nao_kin.bodies import get_body
from som.hebbian import HebbianAssociation
from som.map import SelfOrganizingMap

NAMES = ("nearest", "local_linear", "som_hebbian", "weighted_nearest")
#: Small settings of som_hebbian for the tests: the schedule over the test's stream.
SOM_SMALL = {"horizon_samples": 2000, "init_samples": 100}


@pytest.fixture(scope="module")
def body():
    return get_body("nao")


@pytest.fixture(scope="module")
def stream(body):
    """2,000 uniform postures of the Nao's arm and their hand positions, seed 0."""
    q = np.random.default_rng(0).uniform(body.arm_lower, body.arm_upper, (2000, body.n_arm))
    return q, body.hand_position(q)


def small(name: str) -> dict:
    return SOM_SMALL if name == "som_hebbian" else {}


def test_the_models_are_registered_and_follow_the_protocol(body):
    for name in NAMES:
        assert name in SENSORIMOTOR_MODELS
        model = make_sensorimotor(name, body, **small(name))
        assert isinstance(model, SensorimotorModel)
        assert model.n_samples == 0
        assert model.inverse(np.zeros(3)) is None


@pytest.mark.parametrize(("name", "params", "match"), [
    ("nearest", {"k": 3}, "takes no parameter"),
    ("local_linear", {"k": 3}, "k must be"),
    ("local_linear", {"ridge_m2": -1.0}, "ridge_m2"),
    ("local_linear", {"bandwidth_m": 0.0}, "bandwidth_m"),
    ("local_linear", {"posture_bandwidth_rad": float("nan")}, "posture_bandwidth_rad"),
    ("weighted_nearest", {"k": 0}, "k must be"),
    ("weighted_nearest", {"sigma_m": 0.0}, "sigma_m"),
    ("weighted_nearest", {"sigma_m": float("inf")}, "sigma_m"),
    ("weighted_nearest", {"bandwidth_m": 0.01}, "takes no parameter"),
    ("som_hebbian", {"horizon_samples": 0}, "horizon_samples"),
    ("som_hebbian", {"init_samples": 1.5}, "init_samples"),
    ("som_hebbian", {"readout": "body"}, "readout"),
    ("som_hebbian", {"rows": True}, "rows"),
    ("som_hebbian", {"training": {"sigma": -1.0}}, "sigma"),
    ("som_hebbian", {"training": {"epochs": 3}}, "unknown training setting"),
    ("som_hebbian", {"map_size": 5}, "takes no parameter"),
])
def test_bad_parameters_raise_config_errors(body, name, params, match):
    with pytest.raises(ConfigError, match=match):
        make_sensorimotor(name, body, **params)


@pytest.mark.parametrize("name", NAMES)
def test_bad_pairs_raise_data_errors(body, name):
    model = make_sensorimotor(name, body, **small(name))
    with pytest.raises(DataError, match="q_rad must have shape"):
        model.add(np.zeros(body.n_arm + 1), np.zeros(3))
    with pytest.raises(DataError, match="x_m must be finite"):
        model.add(np.zeros(body.n_arm), np.array([0.1, np.nan, 0.0]))
    assert model.n_samples == 0


@pytest.mark.parametrize("cell_m", [0.005, 0.02, 0.1])
def test_the_voxel_search_equals_a_scan(cell_m):
    """Exact k nearest, ties to the first added, for goals near and far, while points arrive."""
    rng = np.random.default_rng(1)
    X = np.round(rng.uniform(-0.2, 0.2, (1500, 3)), 2)  # on a 1 cm lattice: many ties
    X[::9] = X[0]  # and duplicates
    index = VoxelIndex(cell_m)
    for i in range(X.shape[0]):
        index.add(X, i)
        far = i % 3 == 0
        goal = rng.uniform(-0.6, 0.6, 3) if far else np.round(rng.uniform(-0.2, 0.2, 3), 2)
        for k in (1, 5):
            if i + 1 < k:
                continue
            got = np.empty(k, np.int64), np.empty(k)
            want = np.empty(k, np.int64), np.empty(k)
            index.k_nearest(X, i + 1, goal, *got)
            scan_k_nearest(X, i + 1, goal, *want)
            np.testing.assert_array_equal(got[0], want[0])
            np.testing.assert_array_equal(got[1], want[1])
    # The scan itself: nearest first, the first added on ties.
    idx, d2 = np.empty(3, np.int64), np.empty(3)
    scan_k_nearest(X, X.shape[0], X[0], idx, d2)
    np.testing.assert_array_equal(idx, [0, 9, 18])
    np.testing.assert_array_equal(d2, 0.0)


def test_nearest_returns_the_stored_posture_of_a_stored_outcome(body, stream):
    q, x = stream
    model = make_sensorimotor("nearest", body)
    for i in range(500):
        model.add(q[i], x[i])
    for i in (0, 17, 499):
        np.testing.assert_array_equal(model.inverse(x[i]), q[i])
    # A tie goes to the pair added first.
    model.add(q[600], x[17])
    np.testing.assert_array_equal(model.inverse(x[17]), q[17])


def test_local_linear_recovers_an_affine_map(body):
    rng = np.random.default_rng(5)
    centre = 0.5 * (body.arm_lower + body.arm_upper)
    A = rng.uniform(-2.0, 2.0, (body.n_arm, 3))
    x = rng.uniform(-0.05, 0.05, (300, 3))
    q = centre + x @ A.T  # within the limits: |x A^T| <= 0.3 rad
    exact = make_sensorimotor("local_linear", body, ridge_m2=0.0)
    default = make_sensorimotor("local_linear", body)
    for qi, xi in zip(q, x, strict=True):
        exact.add(qi, xi)
        default.add(qi, xi)
    goals = rng.uniform(-0.04, 0.04, (20, 3))
    for g in goals:
        np.testing.assert_allclose(exact.inverse(g), centre + A @ g, atol=1e-9)
        np.testing.assert_allclose(default.inverse(g), centre + A @ g, atol=1e-3)
    # Outcomes on a plane without ridge: singular normal equations, least squares instead.
    flat = make_sensorimotor("local_linear", body, ridge_m2=0.0)
    for qi, xi in zip(q, x * [1.0, 1.0, 0.0], strict=True):
        flat.add(qi, xi)
    p = flat.inverse(np.array([0.01, -0.02, 0.0]))
    assert np.isfinite(p).all() and (p >= body.arm_lower).all() and (p <= body.arm_upper).all()
    # With fewer than k pairs it answers as nearest does.
    few = make_sensorimotor("local_linear", body, k=8)
    for i in range(7):
        few.add(q[i], x[i])
    np.testing.assert_array_equal(few.inverse(x[3] + 1e-6), q[3])


def test_weighted_nearest_with_one_neighbour_is_nearest(body, stream):
    q, x = stream
    wnn, nn = make_sensorimotor("weighted_nearest", body, k=1), make_sensorimotor("nearest", body)
    goals = np.random.default_rng(3).uniform(-0.1, 0.3, (50, 3))
    for i in range(500):
        wnn.add(q[i], x[i])
        nn.add(q[i], x[i])
    for g in (*goals, x[7]):
        np.testing.assert_array_equal(wnn.inverse(g), nn.inverse(g))
    np.testing.assert_array_equal(wnn.inverse(x[7]), q[7])


def test_weighted_nearest_on_a_linear_map(body):
    """Symmetric posture neighbours of the guess on a linear map: the guess itself; random
    pairs: the weighted mean a direct computation gives (Explauto's unshifted weights)."""
    rng = np.random.default_rng(6)
    centre = 0.5 * (body.arm_lower + body.arm_upper)
    B = rng.uniform(-0.1, 0.1, (3, body.n_arm))  # outcome (m) = B (q - centre)
    steps = 0.05 * np.concatenate([np.eye(body.n_arm), -np.eye(body.n_arm)])
    q = np.concatenate([centre[None], centre + steps])
    model = make_sensorimotor("weighted_nearest", body, k=len(q), sigma_m=0.003)
    for qi in q:
        model.add(qi, B @ (qi - centre))
    np.testing.assert_allclose(model.inverse(np.zeros(3)), centre, atol=1e-12)
    q = centre + rng.uniform(-0.3, 0.3, (300, body.n_arm))
    x = (q - centre) @ B.T
    model = make_sensorimotor("weighted_nearest", body, sigma_m=0.02)
    for qi, xi in zip(q, x, strict=True):
        model.add(qi, xi)
    for g in rng.uniform(-0.03, 0.03, (20, 3)):
        guess = q[np.argmin(((x - g) ** 2).sum(axis=1))]
        near = np.argsort(((q - guess) ** 2).sum(axis=1), kind="stable")[:10]
        w = np.exp(-((x[near] - g) ** 2).sum(axis=1) / (2 * 0.02 ** 2))
        np.testing.assert_allclose(model.inverse(g), w @ q[near] / w.sum(), atol=1e-12)
    few = make_sensorimotor("weighted_nearest", body, sigma_m=1.0)  # weights ~ equal
    for i in range(3):
        few.add(q[i], x[i])
    np.testing.assert_allclose(few.inverse(x[0]), q[:3].mean(axis=0), atol=1e-3)


@pytest.mark.parametrize("name", NAMES)
def test_postures_stay_within_the_limits(body, stream, name):
    q, x = stream
    model = make_sensorimotor(name, body, **small(name))
    goals = np.random.default_rng(2).uniform(-1.0, 1.0, (50, 3))  # mostly out of reach
    for i in range(300):
        model.add(q[i], x[i])
        p = model.inverse(goals[i % 50])
        assert p.shape == (body.n_arm,)
        assert (p >= body.arm_lower).all() and (p <= body.arm_upper).all()


def run(body, name, q, x, asked, goals, checkpoints):
    """Interleaved add and inverse (of ``asked[i]``); the reach errors (m) on ``goals``
    at each checkpoint, the answers, the model."""
    model = make_sensorimotor(name, body, **small(name))
    out, answers = [], []
    for i in range(q.shape[0]):
        model.add(q[i], x[i])
        answers.append(model.inverse(asked[i]))
        if i + 1 in checkpoints:
            p = np.array([model.inverse(g) for g in goals])
            out.append(np.linalg.norm(body.hand_position(p) - goals, axis=1))
    return out, np.array(answers), model


@pytest.fixture(scope="module")
def asked(stream):
    """The goal asked after each pair: the outcomes in another order, seed 4."""
    return stream[1][np.random.default_rng(4).permutation(2000)]


@pytest.fixture(scope="module")
def runs(body, stream, asked):
    q, x = stream
    qt = np.random.default_rng(9).uniform(body.arm_lower, body.arm_upper, (200, body.n_arm))
    goals = body.hand_position(qt)
    return {name: run(body, name, q, x, asked, goals, (200, 2000)) for name in NAMES}


@pytest.mark.parametrize("name", NAMES)
def test_reach_error_falls_as_samples_accumulate(runs, name):
    (early, late), _, _ = runs[name]
    assert np.median(late) < 0.8 * np.median(early)
    assert np.mean(late) < np.mean(early)


def test_local_linear_reaches_better_than_nearest(runs):
    assert np.median(runs["local_linear"][0][1]) < np.median(runs["nearest"][0][1])


@pytest.mark.parametrize("name", NAMES)
def test_same_pairs_same_answers(body, stream, asked, runs, name):
    q, x = stream
    _, again, _ = run(body, name, q[:600], x[:600], asked, x[:1], ())
    # The first 600 answers of the 2,000-pair run came from the same pairs, in a new model.
    np.testing.assert_array_equal(again, runs[name][1][:600])


def test_som_hebbian_online_equals_offline_on_the_same_order(stream, runs):
    q, x = stream
    model = runs["som_hebbian"][2]
    model.online.sync()
    maps = [SelfOrganizingMap(15, 15, n_iterations=2000) for _ in range(2)]
    offline = HebbianAssociation(*maps, random_state=0)
    offline.partial_fit(x[:100], q[:100]).partial_fit(x[100:], q[100:])
    trained = model.association
    np.testing.assert_array_equal(trained.input_map.weights_, offline.input_map.weights_)
    np.testing.assert_array_equal(trained.output_map.weights_, offline.output_map.weights_)
    np.testing.assert_array_equal(trained.links_, offline.links_)
    assert trained.n_iter_ == offline.n_iter_ == 2000


def test_som_hebbian_answers_as_nearest_before_its_maps_exist(body, stream):
    q, x = stream
    model = make_sensorimotor("som_hebbian", body, init_samples=50)
    for i in range(49):
        model.add(q[i], x[i])
    assert not model.initialized
    np.testing.assert_array_equal(model.inverse(x[10]), q[10])
    model.add(q[49], x[49])
    assert model.initialized and model.association.n_iter_ == 50


def test_som_hebbian_reaches_no_closer_than_its_best_motor_unit(body, stream, runs):
    model = runs["som_hebbian"][2]
    goals = stream[1][::40]
    reached = body.marker_position(np.array([model.inverse(g) for g in goals]))
    bound = explore_som.winner_bound_m(model, goals)
    assert bound.shape == (goals.shape[0],) and (bound > 0).any()
    assert (np.linalg.norm(reached - goals, axis=1) >= bound - 1e-12).all()
    empty = make_sensorimotor("som_hebbian", body, init_samples=50)
    with pytest.raises(ConfigError, match="50 pairs"):
        explore_som.winner_bound_m(empty, goals)
