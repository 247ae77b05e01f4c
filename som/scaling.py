"""Optional per-dimension standardization (standard scores) of a map's data.

The authors' own public SOM library (guidoschillaci/SOMs) normalises every
map's input per dimension by its standard score before the winner search,
the Hebbian update and the activation. The paper does not say whether its
runs did, or fed the maps raw metres and radians: nobody knows. So it is an
option (``HebbianAssociation(standardize=True)``, ``TrainingConfig.standardize``),
off by default. Standardizing (zero mean, unit variance per dimension, fitted
on the training data) gives every dimension the same pull on the winner
search and the same share of the random initialization; it changes which unit
wins, not the units of what the model returns (predictions and weights are
mapped back to the original units).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Standardizer:
    """``z = (x - mean) / scale`` per dimension.

    Attributes
    ----------
    mean, scale : ndarray, shape (n_features,)
        ``scale`` is the standard deviation, or 1 where it is 0.
    """

    mean: np.ndarray
    scale: np.ndarray

    @classmethod
    def fit(cls, X: np.ndarray) -> Standardizer:
        """Mean and spread of ``X`` (n_samples, n_features)."""
        std = X.std(axis=0)
        return cls(X.mean(axis=0), np.where(std > 0.0, std, 1.0))

    @classmethod
    def identity(cls, n_features: int) -> Standardizer:
        """The standardizer that changes nothing."""
        return cls(np.zeros(n_features), np.ones(n_features))

    @property
    def is_identity(self) -> bool:
        """Whether the transform changes nothing (mean 0, scale 1)."""
        return not self.mean.any() and bool((self.scale == 1.0).all())

    def transform(self, X: np.ndarray) -> np.ndarray:
        """Original units to model units, same shape (``X`` itself for the identity)."""
        if self.is_identity:
            return X
        return np.ascontiguousarray((X - self.mean) / self.scale)

    def inverse_transform(self, Z: np.ndarray) -> np.ndarray:
        """Model units back to original units, same shape."""
        return Z * self.scale + self.mean
