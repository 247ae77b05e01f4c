"""Summary statistics reported by the experiments: mean, SD and n; means over seeds; the t-test.

- :class:`Summary`: a sample's mean, SD and count (per-sample errors);
- :class:`SeedMean`: the mean over seeds of per-seed values with its t
  confidence interval (none with one seed: not applicable, never NaN);
- :class:`PairedTTest`: the paired-samples t-test.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from eval.errors import EvalInputError


def t_quantile(q: float, df: int) -> float:
    """Student's t quantile: ``scipy.stats.t.ppf(q, df)``, bit for bit.

    Computed by :func:`scipy.special.stdtrit` (what ``scipy.stats.t`` calls):
    importing ``scipy.stats`` takes most of a second, ``scipy.special`` a
    fraction of it (a test checks the equality).
    """
    from scipy import special

    return float(special.stdtrit(df, q))


def paired_t(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Two-sided paired t-test of ``a`` against ``b``: ``(t, p)``, as ``scipy.stats.ttest_rel``.

    The same arithmetic as scipy's (``mean(d) / sqrt(var(d, ddof=1) / n)``
    with ``d = a - b``, ``p = 2 * stdtr(n - 1, -|t|)``) without importing
    ``scipy.stats`` (see :func:`t_quantile`); a test checks that both give the
    same bits.

    Parameters
    ----------
    a, b : ndarray, shape (n,)
        Paired samples, ``n >= 2``.
    """
    from scipy import special

    d = np.asarray(a, dtype=np.float64).ravel() - np.asarray(b, dtype=np.float64).ravel()
    n = d.size
    mean = np.mean(d)
    var = np.mean((d - mean) ** 2) * (float(n) / (float(n) - 1.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        t = mean / np.sqrt(var / n)
    p = 2 * special.stdtr(float(n - 1), -np.abs(t))
    return float(t), float(p)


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
        # fsum over Python floats (``tolist``): the same exact sum, without a numpy
        # scalar per element
        mean = math.fsum(v.tolist()) / n if n else math.nan
        sd = math.sqrt(math.fsum(((v - mean) ** 2).tolist()) / (n - 1)) if n > 1 else math.nan
        return cls(mean, sd, n)

    def to_dict(self) -> dict:
        """Plain dict (for JSON)."""
        return asdict(self)

    def __str__(self) -> str:
        return f"{self.mean:.2f} ± {self.sd:.2f} (n={self.n})"


#: The confidence level of every interval the experiments report.
CI_LEVEL = 0.95


@dataclass(frozen=True)
class SeedMean:
    """The mean over seeds of per-seed values, with its t confidence interval.

    Attributes
    ----------
    mean : float
        The mean of the per-seed values (exactly rounded sums, as :class:`Summary`).
    sd : float or None
        Their SD over seeds (ddof = 1); None with one seed.
    n : int
        Seeds.
    ci_low, ci_high : float or None
        ``mean -/+ t(1 - (1 - level) / 2, n - 1) * sd / sqrt(n)``; None with
        one seed (the interval is not applicable).
    level : float
        The confidence level (:data:`CI_LEVEL`).
    """

    mean: float
    sd: float | None
    n: int
    ci_low: float | None
    ci_high: float | None
    level: float = CI_LEVEL

    @classmethod
    def of(cls, values, level: float = CI_LEVEL) -> SeedMean:
        """The mean over seeds of ``values`` (one per seed, at least one, finite).

        Raises
        ------
        EvalInputError
            If there is no value or the mean is not finite.
        """
        s = Summary.of(values)
        if s.n == 0 or not math.isfinite(s.mean):
            raise EvalInputError("a mean over seeds needs at least one finite value per seed, "
                                 f"got {values!r}")
        if s.n < 2:
            return cls(s.mean, None, 1, None, None, level)
        half = t_quantile(0.5 + level / 2, s.n - 1) * s.sd / math.sqrt(s.n)
        return cls(s.mean, s.sd, s.n, s.mean - half, s.mean + half, level)

    @property
    def has_ci(self) -> bool:
        """Whether the interval is defined (two seeds or more)."""
        return self.ci_low is not None

    @property
    def ci_method(self) -> str:
        """How the interval was made, or why there is none (for tables)."""
        if not self.has_ci:
            return "not applicable: 1 seed"
        return f"t over {self.n} seeds"

    def to_dict(self) -> dict:
        """Plain dict (for JSON; None where not applicable)."""
        return {**asdict(self), "ci_method": self.ci_method}


@dataclass(frozen=True)
class PairedTTest:
    """A paired-samples t-test (:func:`paired_t`, as ``scipy.stats.ttest_rel``): t, df, p."""

    t: float
    df: int
    p: float
    mean_difference: float

    @classmethod
    def of(cls, a: np.ndarray, b: np.ndarray) -> PairedTTest:
        """Test whether paired samples ``a`` and ``b`` (same shape) differ in mean."""
        a = np.asarray(a, dtype=np.float64).ravel()
        b = np.asarray(b, dtype=np.float64).ravel()
        t, p = paired_t(a, b)
        return cls(t, int(a.size - 1), p, float(np.mean(a - b)))

    def to_dict(self) -> dict:
        """Plain dict (for JSON)."""
        return asdict(self)
