"""The compiled training loops against plain reference implementations of the paper's rules.

Two independent checks: a direct numpy transcription of section 3.1-3.2 (with
the errata fixed as documented), and MiniSom set up to compute the same rule.
"""

from __future__ import annotations

import numpy as np
import pytest

from som import HebbianAssociation, SelfOrganizingMap, annealed
from som.init import initial_weights


def _schedules(m: SelfOrganizingMap):
    t = np.arange(m.n_iterations)
    eta = annealed(m.learning_rate, m.learning_rate_end, m.n_iterations, t, m.anneal_start)
    sigma = annealed(m.sigma, m.sigma_end, m.n_iterations, t, m.anneal_start)
    return eta, sigma


def _reference_step(W, x, eta, sigma, d2, factor):
    w = int(np.argmin(((x - W) ** 2).sum(axis=1)))
    h = np.exp(-d2[w] / (factor * sigma**2))
    W += eta * h[:, None] * (x - W)
    return w, h


def _factor(m):
    return 2.0 if m.neighborhood == "gaussian" else 2.0 * np.pi


@pytest.mark.parametrize("topology, neighborhood", [("rectangular", "paper"),
                                                    ("hexagonal", "paper"),
                                                    ("rectangular", "gaussian"),
                                                    ("hexagonal", "gaussian")])
def test_map_matches_a_direct_transcription(pairs, topology, neighborhood):
    X, _ = pairs
    m = SelfOrganizingMap(4, 5, n_iterations=600, sigma=1.5, topology=topology,
                          neighborhood=neighborhood, random_state=11).fit(X)
    rng = np.random.default_rng(11)
    W = initial_weights(X, m.grid, "random", rng)
    idx = rng.integers(0, X.shape[0], size=m.n_iterations)
    d2 = m.grid.sq_distances()
    for x, e, s in zip(X[idx], *_schedules(m), strict=True):
        _reference_step(W, x, e, s, d2, _factor(m))
    assert np.allclose(m.weights_, W, rtol=1e-10, atol=1e-13)


def _activation(d, kind, width):
    return 1.0 / (1.0 + np.tanh(d)) if kind == "tanh" else np.exp(-d**2 / (2 * width**2))


@pytest.mark.parametrize("activation, scope", [("tanh", "winners"), ("gaussian", "winners"),
                                               ("tanh", "neighborhood")])
def test_association_matches_a_direct_transcription(pairs, activation, scope):
    X, Y = pairs
    maps = [SelfOrganizingMap(3, 4, n_iterations=300, random_state=1),
            SelfOrganizingMap(4, 3, n_iterations=300, sigma=1.0, random_state=2)]
    h = HebbianAssociation(*maps, random_state=5, activation=activation,
                           link_scope=scope).fit(X, Y)
    Wx = initial_weights(X, maps[0].grid, "random", np.random.default_rng(1))
    Wy = initial_weights(Y, maps[1].grid, "random", np.random.default_rng(2))
    idx = np.random.default_rng(5).integers(0, X.shape[0], size=300)
    L = np.zeros((12, 12))
    (ex, sx), (ey, sy) = _schedules(maps[0]), _schedules(maps[1])
    d2x, d2y = maps[0].grid.sq_distances(), maps[1].grid.sq_distances()
    wdx, wdy = h.activation_widths_
    for t, i in enumerate(idx):
        x, y = X[i], Y[i]
        wx, hx = _reference_step(Wx, x, ex[t], sx[t], d2x, 2 * np.pi)
        wy, hy = _reference_step(Wy, y, ey[t], sy[t], d2y, 2 * np.pi)
        ax = _activation(np.linalg.norm(x - Wx, axis=1), activation, wdx)  # after the update
        ay = _activation(np.linalg.norm(y - Wy, axis=1), activation, wdy)
        if scope == "winners":
            L[wx, wy] += 0.01 * ax[wx] * ay[wy]
        else:
            L += 0.01 * np.outer(hx * ax, hy * ay)
    assert np.allclose(h.input_map.weights_, Wx, rtol=1e-10, atol=1e-13)
    assert np.allclose(h.output_map.weights_, Wy, rtol=1e-10, atol=1e-13)
    assert np.allclose(h.links_, L, rtol=1e-10, atol=1e-15)


def test_map_matches_minisom_configured_alike(pairs):
    minisom = pytest.importorskip("minisom")
    X, _ = pairs
    m = SelfOrganizingMap(5, 6, n_iterations=800, random_state=3).fit(X)
    rng = np.random.default_rng(3)
    W0 = initial_weights(X, m.grid, "random", rng)
    data = X[rng.integers(0, X.shape[0], size=m.n_iterations)]
    eta, sigma = _schedules(m)
    # MiniSom's Gaussian exp(-d^2 / (2 s^2)) with s = sqrt(pi) sigma is the paper's form.
    ms = minisom.MiniSom(5, 6, 3, sigma=float(np.sqrt(np.pi) * sigma[0]), learning_rate=0.9,
                         neighborhood_function="gaussian",
                         decay_function=lambda lr, t, T: eta[t])
    ms._sigma_decay_function = lambda s, t, T: np.sqrt(np.pi) * sigma[t]
    ms._weights = W0.reshape(5, 6, 3).copy()
    ms.train(data, m.n_iterations, random_order=False)  # the same samples in the same order
    assert np.allclose(m.weights_, ms.get_weights().reshape(30, 3), rtol=1e-9, atol=1e-12)
