"""Readouts of a trained pair: the continuous one is exact where the relation is linear,
the body-aware one never does worse than the winner, all run on the Nao."""

from __future__ import annotations

import numpy as np
import pytest

from babbling import babble
from eval.errors import EvalInputError
from eval.experiments.training import train_pair
from eval.readouts import READOUTS, LocalLinearReadout, body_readout, readout_errors


def _linear_pairs(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    Y = rng.uniform(-1.0, 1.0, (n, 4))
    A = rng.normal(size=(4, 3))
    return Y @ A + 0.1, Y, A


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


def test_body_readout_never_worse_than_winner():
    X, Y, A = _linear_pairs(2000, 5)

    def forward(q):
        return q @ A + 0.1

    model = train_pair(X, Y, 5, 5, seed=2, n_iterations=2000)
    e_body = np.linalg.norm(forward(body_readout(model, X, forward)) - X, axis=1)
    e_win = np.linalg.norm(forward(model.predict(X)) - X, axis=1)
    assert (e_body <= e_win + 1e-12).all()
    assert e_body.mean() < e_win.mean()


def test_input_checks():
    with pytest.raises(EvalInputError, match="ridge"):
        LocalLinearReadout(ridge=-1.0)
    with pytest.raises(EvalInputError, match="not fitted"):
        LocalLinearReadout().predict(np.zeros((1, 3)))


def test_every_readout_on_the_nao(nao):
    train, test = babble(3, 0), babble(1, 1)
    model = train_pair(train.X, train.Y, 8, 8, seed=0, n_iterations=4000)
    errors = readout_errors(nao, model, test.X, train.X, train.Y)
    assert list(errors) == list(READOUTS)
    reach = {k: v.reach_mm.mean() for k, v in errors.items()}
    assert reach["body"] <= reach["winner"]
    assert reach["local_linear"] < reach["winner"]
    np.testing.assert_array_equal(errors["winner"].quantization_mm,
                                  errors["body"].quantization_mm)
