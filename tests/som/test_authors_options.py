"""The authors' library's choices as named options: properties, defaults, files."""

from __future__ import annotations

import numpy as np
import pytest

from som import (
    PAPER_TRAINING,
    HebbianAssociation,
    SelfOrganizingMap,
    SomParameterError,
    TrainingConfig,
)
from som import _kernels as K
from som.rules import ACTIVATIONS
from som.schedule import INVERSE_TIME_CONSTANT, inverse_time, schedule_values


def pair(cfg: TrainingConfig, rows: int = 4, seed: int = 0, **assoc) -> HebbianAssociation:
    maps = [SelfOrganizingMap(rows, rows, **cfg.map_kwargs()) for _ in range(2)]
    return HebbianAssociation(*maps, random_state=seed, **cfg.association_kwargs(), **assoc)


# ----------------------------------------------------------------- schedule
def test_inverse_time_starts_at_eta0_and_halves_at_tau():
    tau = INVERSE_TIME_CONSTANT
    v = inverse_time(0.9, tau, 20000, np.array([0, int(tau), 3 * int(tau)]))
    assert v == pytest.approx([0.9, 0.45, 0.225], rel=1e-15)
    assert tau == 500.0 and PAPER_TRAINING.schedule_time_constant == 500.0


def test_inverse_time_decreases_and_holds_past_the_end():
    v = schedule_values("inverse_time", 0.7, 0.1, 100, np.arange(120), 0.5, 50.0)
    assert np.all(np.diff(v[:100]) < 0)
    assert np.all(v[100:] == v[99])
    # the end value and the hold fraction play no part
    w = schedule_values("inverse_time", 0.7, 0.001, 100, np.arange(120), 0.9, 50.0)
    assert np.array_equal(v, w)


def test_a_map_follows_its_schedule(pairs):
    X, _ = pairs
    m = SelfOrganizingMap(3, 3, n_iterations=1000, schedule="inverse_time",
                          schedule_time_constant=100.0, random_state=0)
    m.initialize(X, np.random.default_rng(0))
    plan = m.online_plan(1000)
    assert plan.eta[0] == 0.9 and plan.eta[100] == pytest.approx(0.45)
    sigma = np.sqrt(1.0 / (2 * np.pi * plan.c))
    assert sigma[0] == pytest.approx(0.7) and sigma[100] == pytest.approx(0.35)


def test_the_schedule_changes_the_map_but_the_default_is_the_paper_s(pairs):
    X, _ = pairs
    default = SelfOrganizingMap(4, 4, n_iterations=2000, random_state=1).fit(X)
    paper = SelfOrganizingMap(4, 4, n_iterations=2000, schedule="paper", random_state=1).fit(X)
    inv = SelfOrganizingMap(4, 4, n_iterations=2000, schedule="inverse_time",
                            random_state=1).fit(X)
    assert np.array_equal(default.weights_, paper.weights_)
    assert not np.allclose(default.weights_, inv.weights_)


# --------------------------------------------------------------- activation
def test_the_authors_activation_lies_in_one_third_to_one():
    d = np.concatenate([[0.0], np.geomspace(1e-6, 10.0, 200)])
    a = K.activations(d, ACTIVATIONS["authors_tanh"], 1.0)
    assert a[0] == 1.0
    assert np.all((a > 1.0 / 3.0) & (a <= 1.0)) and np.all(np.diff(a) < 0)
    # far away it tends to 1/3 (reached only where tanh rounds to 1)
    far = K.activations(np.array([1e3]), ACTIVATIONS["authors_tanh"], 1.0)
    assert far[0] == pytest.approx(1.0 / 3.0, rel=1e-15)
    assert a == pytest.approx(1.0 / (1.0 + 2.0 * np.tanh(d)), rel=1e-14)


# ------------------------------------------------------------------ Oja's rule
def test_oja_keeps_the_links_bounded_where_the_positive_rule_grows(pairs):
    X, Y = pairs
    grown = {}
    for rule in ("positive", "oja"):
        for n in (2000, 20000):
            cfg = TrainingConfig(n_iterations=n, hebbian_rule=rule, hebbian_rate=0.05)
            grown[rule, n] = pair(cfg).fit(X, Y).raw_links_
    # the positive rule grows with the iterations; Oja's stays below max A / min A = 2
    assert grown["positive", 20000].sum() > 5 * grown["positive", 2000].sum()
    for n in (2000, 20000):
        links = grown["oja", n]
        assert np.all(links >= 0) and links.max() <= 2.0
    assert grown["positive", 20000].max() > 2.0  # the bound is not met by the positive rule


def test_oja_with_the_neighbourhood_scope_stays_bounded(pairs):
    X, Y = pairs
    cfg = TrainingConfig(n_iterations=3000, hebbian_rule="oja", hebbian_rate=0.05,
                         activation="authors_tanh")
    links = pair(cfg, link_scope="neighborhood").fit(X, Y).raw_links_
    assert np.all(links >= 0) and 0 < links.max() <= 3.0


# ----------------------------------------------------------- standardization
def test_standardization_is_invariant_to_affine_rescaling(pairs):
    X, Y = pairs
    cfg = TrainingConfig(n_iterations=1500, standardize=True)
    scale_x, shift_x = np.array([1e3, 0.5, 20.0]), np.array([5.0, -3.0, 0.1])
    scale_y, shift_y = np.array([2.0, 0.01, 7.0, 1.0]), np.array([0.0, 1.0, -2.0, 40.0])
    a = pair(cfg, seed=3).fit(X, Y)
    b = pair(cfg, seed=3).fit(X * scale_x + shift_x, Y * scale_y + shift_y)
    assert np.allclose(a.input_map.weights_, b.input_map.weights_, atol=1e-9)
    assert np.allclose(a.raw_links_, b.raw_links_, atol=1e-9)
    assert np.array_equal(a.input_winner(X[:300]), b.input_winner(X[:300] * scale_x + shift_x))
    pa, pb = a.predict(X[:300]), b.predict(X[:300] * scale_x + shift_x)
    assert np.allclose(pa * scale_y + shift_y, pb, rtol=1e-9, atol=1e-9)


def test_without_standardization_rescaling_changes_the_winners(pairs):
    X, Y = pairs
    cfg = TrainingConfig(n_iterations=1500)
    scale = np.array([1e3, 0.5, 20.0])
    a = pair(cfg, seed=3).fit(X, Y)
    b = pair(cfg, seed=3).fit(X * scale, Y)
    assert not np.array_equal(a.input_winner(X[:300]), b.input_winner(X[:300] * scale))


# --------------------------------------------------------- config and files
OPTIONS = [
    {"schedule": "inverse_time", "schedule_time_constant": 250.0},
    {"hebbian_rule": "oja"},
    {"activation": "authors_tanh"},
    {"standardize": True},
]


@pytest.mark.parametrize("option", OPTIONS)
def test_each_option_round_trips_through_config_and_file(option, pairs, tmp_path):
    X, Y = pairs
    cfg = TrainingConfig(n_iterations=800, **option)
    assert TrainingConfig.from_dict(cfg.to_dict()) == cfg
    model = pair(cfg, rows=3).fit(X, Y)
    for name, value in option.items():
        holder = model.input_map if name.startswith("schedule") else model
        assert getattr(holder, name) == value
    back = HebbianAssociation.load(model.save(tmp_path / "m.npz"))
    assert np.array_equal(back.predict(X[:50]), model.predict(X[:50]))
    for name, value in option.items():
        holder = back.input_map if name.startswith("schedule") else back
        assert getattr(holder, name) == value


def test_the_defaults_are_the_paper_reading():
    t = PAPER_TRAINING
    assert (t.schedule, t.hebbian_rule, t.activation, t.standardize) == (
        "paper", "positive", "tanh", False)


@pytest.mark.parametrize("changes, match", [
    ({"schedule": "exp"}, r"\['inverse_time', 'paper'\]"),
    ({"schedule_time_constant": -1.0}, "schedule_time_constant"),
    ({"hebbian_rule": "bcm"}, r"\['oja', 'positive'\]"),
    ({"activation": "relu"}, r"\['authors_tanh', 'constant', 'gaussian', 'tanh'\]"),
    ({"standardize": "yes"}, "standardize must be True or False"),
])
def test_bad_options_raise_listing_the_valid_ones(changes, match):
    with pytest.raises(SomParameterError, match=match):
        TrainingConfig(**changes)


def test_the_options_at_their_defaults_change_no_bit(pairs):
    X, Y = pairs
    cfg = TrainingConfig(n_iterations=1500)
    explicit = TrainingConfig(n_iterations=1500, schedule="paper", schedule_time_constant=500.0,
                              hebbian_rule="positive", activation="tanh", standardize=False)
    a, b = pair(cfg, seed=5).fit(X, Y), pair(explicit, seed=5).fit(X, Y)
    assert np.array_equal(a.input_map.weights_, b.input_map.weights_)
    assert np.array_equal(a.output_map.weights_, b.output_map.weights_)
    assert np.array_equal(a.raw_links_, b.raw_links_)
