"""Shared data for the som tests: small, seeded, fast."""

from __future__ import annotations

import numpy as np
import pytest


def arm_forward(Y: np.ndarray) -> np.ndarray:
    """A smooth 4-D -> 3-D map, like postures (n, 4) -> hand positions (n, 3)."""
    return np.column_stack([
        0.2 * np.cos(Y[:, 0]) * np.cos(Y[:, 1]),
        0.2 * np.sin(Y[:, 0]) + 0.05 * Y[:, 2],
        0.1 * Y[:, 1] + 0.05 * Y[:, 3],
    ])


def arm_like(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` pairs (X: hand-like (n, 3), Y: posture-like (n, 4)), postures uniform in [-1, 1]."""
    Y = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(n, 4))
    return arm_forward(Y), Y


@pytest.fixture(scope="session")
def pairs() -> tuple[np.ndarray, np.ndarray]:
    """2,000 training pairs (X: 3-D, Y: 4-D)."""
    return arm_like(2000, seed=0)


@pytest.fixture(scope="session")
def forward():
    """The forward function of :func:`pairs` (postures (n, 4) -> points (n, 3))."""
    return arm_forward


@pytest.fixture(scope="session")
def invertible() -> tuple[np.ndarray, np.ndarray]:
    """3,000 pairs of a one-to-one relation: Y uniform in [-1, 1]^2, X a 3-D embedding of it."""
    Y = np.random.default_rng(4).uniform(-1.0, 1.0, size=(3000, 2))
    X = np.column_stack([np.cos(Y[:, 0]), np.sin(Y[:, 0]), 0.5 * Y[:, 1] + 0.2 * Y[:, 0] ** 2])
    return X, Y


@pytest.fixture(scope="session")
def spiral() -> np.ndarray:
    """4,000 noisy points on a helix: a curve that a random fill of its box covers badly."""
    rng = np.random.default_rng(2)
    t = rng.uniform(0.0, 4.0 * np.pi, 4000)
    curve = np.column_stack([np.cos(t), np.sin(t), t / (4.0 * np.pi)])
    return curve + 0.01 * rng.standard_normal(curve.shape)


@pytest.fixture(scope="session")
def square() -> np.ndarray:
    """3,000 points uniform in the unit square."""
    return np.random.default_rng(1).random((3000, 2))
