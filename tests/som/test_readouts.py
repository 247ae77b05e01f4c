"""Readouts of a trained pair: one registry; the continuous one is exact where the relation
is linear, the body-aware one never does worse than the winner (robot-free)."""

from __future__ import annotations

import numpy as np
import pytest

from som import (
    HebbianAssociation,
    NotFittedError,
    SelfOrganizingMap,
    SomDataError,
    SomParameterError,
    UnlinkedUnitError,
)
from som.readouts import (
    MODEL_READOUTS,
    READOUTS,
    LocalLinearReadout,
    Readout,
    body_readout,
    get_readout,
    postures_by_readout,
    readout_names,
    readout_postures,
)


def train_pair(X, Y, rows, cols, *, seed, n_iterations):
    """Two maps and their links, seeded as ``eval.training.train_pair`` seeds them."""
    s_in, s_out, s_assoc = (int(s.generate_state(1)[0])
                            for s in np.random.SeedSequence(seed).spawn(3))
    return HebbianAssociation(
        SelfOrganizingMap(rows, cols, n_iterations=n_iterations, random_state=s_in),
        SelfOrganizingMap(rows, cols, n_iterations=n_iterations, random_state=s_out),
        random_state=s_assoc).fit(X, Y)


def _linear_pairs(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    Y = rng.uniform(-1.0, 1.0, (n, 4))
    A = rng.normal(size=(4, 3))
    return Y @ A + 0.1, Y, A


# ------------------------------------------------------------------ registry
def test_one_registry_in_a_fixed_order():
    assert READOUTS == readout_names() == ("winner", "weighted", "body", "local_linear")
    assert MODEL_READOUTS == ("weighted", "winner")
    for name in READOUTS:
        entry = get_readout(name)
        assert isinstance(entry, Readout) and entry.name == name and entry.summary
    assert {n for n in READOUTS if get_readout(n).in_model} == set(MODEL_READOUTS)
    assert [n for n in READOUTS if get_readout(n).needs_forward] == ["body"]
    assert [n for n in READOUTS if get_readout(n).needs_training_pairs] == ["local_linear"]


def test_the_model_accepts_exactly_its_own_readouts():
    def make(name):
        return HebbianAssociation(SelfOrganizingMap(2, 2), SelfOrganizingMap(2, 2), readout=name)

    for name in READOUTS:
        if name in MODEL_READOUTS:
            assert make(name).readout == name
        else:
            with pytest.raises(SomParameterError, match="readout"):
                make(name)


@pytest.mark.parametrize("bad", ["best", "", None, 3])
def test_unknown_readouts_list_the_known_ones(bad):
    with pytest.raises(SomParameterError, match="local_linear"):
        get_readout(bad)


@pytest.fixture(scope="module")
def arm(pairs):
    X, Y = pairs
    model = train_pair(X[:1600], Y[:1600], 6, 6, seed=1, n_iterations=3000)
    return model, X, Y


def test_every_readout_by_name_on_a_toy_arm(arm, forward):
    model, X, Y = arm
    train_x, train_y, test_x = X[:1600], Y[:1600], X[1600:]
    got = postures_by_readout(model, test_x, forward=forward, X_train=train_x,
                              Y_train=train_y)
    assert list(got) == list(READOUTS)
    llm = LocalLinearReadout().fit(model, train_x, train_y)
    for name, q in got.items():
        assert q.shape == (test_x.shape[0], 4)
        np.testing.assert_array_equal(
            q, readout_postures(model, test_x, name, forward=forward, local_linear=llm))
    np.testing.assert_array_equal(got["winner"], model.predict(test_x))
    np.testing.assert_array_equal(got["weighted"], model.predict(test_x, readout="weighted"))
    reach = {k: np.linalg.norm(forward(q) - test_x, axis=1).mean() for k, q in got.items()}
    assert reach["body"] <= reach["winner"]
    assert reach["local_linear"] < reach["winner"]


def test_missing_ingredients_are_named(arm):
    model, X, _ = arm
    with pytest.raises(SomParameterError, match="forward"):
        readout_postures(model, X[:5], "body")
    with pytest.raises(SomParameterError, match="LocalLinearReadout"):
        readout_postures(model, X[:5], "local_linear")
    with pytest.raises(SomParameterError, match="X_train"):
        postures_by_readout(model, X[:5], ["winner", "local_linear"])
    assert list(postures_by_readout(model, X[:5], ["winner"])) == ["winner"]


# -------------------------------------------------------------- local linear
def test_local_linear_exact_on_linear_relation():
    rng = np.random.default_rng(0)
    X = rng.uniform(-1.0, 1.0, (3000, 3))
    M = rng.normal(size=(3, 4))
    Y = X @ M + np.array([0.3, -0.2, 0.1, 0.0])
    model = train_pair(X, Y, 5, 5, seed=1, n_iterations=2000)
    llm = LocalLinearReadout().fit(model, X, Y)
    assert llm.has_map_.all()
    np.testing.assert_allclose(llm.predict(X), Y, atol=1e-9)
    winner_err = np.abs(model.predict(X) - Y).max()
    assert winner_err > 0.05  # the winner readout is piecewise constant


def test_local_linear_beats_winner_on_smooth_nonlinear_relation():
    rng = np.random.default_rng(2)
    X = rng.uniform(-1.0, 1.0, (4000, 3))
    Y = np.column_stack([np.sin(X[:, 0]), X[:, 1] ** 2, np.cos(X[:, 2]), X[:, 0] * X[:, 1]])
    model = train_pair(X[:3000], Y[:3000], 6, 6, seed=3, n_iterations=3000)
    llm = LocalLinearReadout().fit(model, X[:3000], Y[:3000])
    test_x, test_y = X[3000:], Y[3000:]
    e_llm = np.linalg.norm(llm.predict(test_x) - test_y, axis=1).mean()
    e_win = np.linalg.norm(model.predict(test_x) - test_y, axis=1).mean()
    assert e_llm < 0.5 * e_win


def test_units_with_few_samples_fall_back_to_winner():
    X, Y, _ = _linear_pairs(400, 4)
    model = train_pair(X, Y, 4, 4, seed=0, n_iterations=500)
    llm = LocalLinearReadout(min_samples=10**6).fit(model, X, Y)
    assert not llm.has_map_.any()
    np.testing.assert_array_equal(llm.predict(X), model.predict(X))


# ---------------------------------------------------------------- body-aware
def test_body_readout_never_worse_than_winner():
    X, Y, A = _linear_pairs(2000, 5)

    def forward(q):
        return q @ A + 0.1

    model = train_pair(X, Y, 5, 5, seed=2, n_iterations=2000)
    e_body = np.linalg.norm(forward(body_readout(model, X, forward)) - X, axis=1)
    e_win = np.linalg.norm(forward(model.predict(X)) - X, axis=1)
    assert (e_body <= e_win + 1e-12).all()
    assert e_body.mean() < e_win.mean()


def test_body_readout_returns_linked_output_units(arm, forward):
    model, X, _ = arm
    q = body_readout(model, X[:300], forward)
    units = (q[:, None, :] == model.output_weights_[None]).all(axis=-1)
    assert units.any(axis=1).all()
    winners = model.input_winner(X[:300])
    chosen = units.argmax(axis=1)
    linked = model.links_[winners, chosen] > 0
    assert linked.all()


# -------------------------------------------------------------------- checks
def test_input_checks(arm, forward):
    model, X, Y = arm
    with pytest.raises(SomParameterError, match="ridge"):
        LocalLinearReadout(ridge=-1.0)
    with pytest.raises(SomParameterError, match="min_samples"):
        LocalLinearReadout(min_samples=0)
    with pytest.raises(NotFittedError, match="not fitted"):
        LocalLinearReadout().predict(np.zeros((1, 3)))
    with pytest.raises(SomDataError, match="same number of samples"):
        LocalLinearReadout().fit(model, X[:10], Y[:9])
    with pytest.raises(SomDataError, match="features"):
        body_readout(model, np.zeros((2, 2)), forward)
    with pytest.raises(SomDataError, match="forward must map"):
        body_readout(model, X[:2], lambda q: q)
    with pytest.raises(NotFittedError):
        body_readout(HebbianAssociation(SelfOrganizingMap(2, 2), SelfOrganizingMap(2, 2)),
                     X[:2], forward)


def test_body_readout_raises_like_winner_on_unlinked_units(pairs, forward):
    X, Y = pairs
    model = HebbianAssociation(SelfOrganizingMap(6, 6, n_iterations=5),
                               SelfOrganizingMap(6, 6, n_iterations=5), random_state=0,
                               unlinked="raise").fit(X, Y)  # most input units never won
    with pytest.raises(UnlinkedUnitError, match="unlinked='nearest'"):
        body_readout(model, X, forward)
    model.set_params(unlinked="nearest")
    q = body_readout(model, X, forward)
    e_body = np.linalg.norm(forward(q) - X, axis=1)
    e_win = np.linalg.norm(forward(model.predict(X)) - X, axis=1)
    assert (e_body <= e_win + 1e-12).all()
