"""Summary statistics reported by the experiments: mean, SD and n; the paired t-test."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True)
class Summary:
    """Mean, standard deviation (ddof = 1) and count of a sample.

    ``mean`` and ``sd`` are NaN when there are too few values (0, resp. < 2).
    """

    mean: float
    sd: float
    n: int

    @classmethod
    def of(cls, values: np.ndarray) -> Summary:
        """Summarize ``values`` (any shape; NaN values are not allowed).

        Sums are exactly rounded (``math.fsum``): numpy's SIMD reductions can
        differ in the last bit with the arrays' memory alignment, which would
        make the same data summarize differently in two processes.
        """
        v = np.asarray(values, dtype=np.float64).ravel()
        n = int(v.size)
        mean = math.fsum(v) / n if n else math.nan
        sd = math.sqrt(math.fsum((v - mean) ** 2) / (n - 1)) if n > 1 else math.nan
        return cls(mean, sd, n)

    def to_dict(self) -> dict:
        """Plain dict (for JSON)."""
        return asdict(self)

    def __str__(self) -> str:
        return f"{self.mean:.2f} ± {self.sd:.2f} (n={self.n})"


@dataclass(frozen=True)
class PairedTTest:
    """A paired-samples t-test (``scipy.stats.ttest_rel``): t, degrees of freedom, p."""

    t: float
    df: int
    p: float
    mean_difference: float

    @classmethod
    def of(cls, a: np.ndarray, b: np.ndarray) -> PairedTTest:
        """Test whether paired samples ``a`` and ``b`` (same shape) differ in mean."""
        from scipy import stats

        a = np.asarray(a, dtype=np.float64).ravel()
        b = np.asarray(b, dtype=np.float64).ravel()
        res = stats.ttest_rel(a, b)
        return cls(float(res.statistic), int(a.size - 1), float(res.pvalue), float(np.mean(a - b)))

    def to_dict(self) -> dict:
        """Plain dict (for JSON)."""
        return asdict(self)
