"""The paper's claims, each tested over seeds with fixed rules, and its verdict.

The rules are data (:data:`RULES`) and one function (:func:`judge`):

- **test**: a two-sided paired t-test over seeds (:func:`~eval.experiments.stats.paired_t`,
  as ``scipy.stats.ttest_rel``)
  on the per-seed means: for each seed, the mean error of the case the
  paper says is worse and of the case it says is better;
- **effect**: the mean over seeds of (worse - better), in the measure's
  unit (mm or deg); positive is the paper's direction;
- **verdict**: with fewer than :attr:`Rules.min_seeds` seeds ``not
  testable``; else, at ``p < alpha`` (0.05), ``reproduced`` if the effect is
  in the paper's direction and ``refuted`` if against it; otherwise ``not
  significant``. Differences with no spread over seeds (a range below 1e-9
  of their size) cannot be t-tested: all zero is ``not significant`` (p 1),
  all of one sign is significant (p 0, no t statistic).

The claims (:func:`table1_claims`, :func:`pointing_claims`), each once per
measure (:data:`MEASURES`): more data lowers the error (each map, from each
fraction to the next), the larger map beats the smaller (each fraction),
and the larger map points better in the pointing experiment.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass

import numpy as np

from eval.errors import EvalInputError
from eval.experiments.stats import SeedMean, paired_t

REPRODUCED, REFUTED, NOT_SIGNIFICANT, NOT_TESTABLE = (
    "reproduced", "refuted", "not significant", "not testable")
VERDICTS = (REPRODUCED, REFUTED, NOT_SIGNIFICANT, NOT_TESTABLE)
#: The measures a claim is tested on: name -> (what it is, unit).
MEASURES = {
    "quantization_mm": ("quantization error", "mm"),
    "reach_mm": ("reach error", "mm"),
    "pointing_deg": ("pointing angle", "deg"),
}


@dataclass(frozen=True)
class Rules:
    """The fixed rules of every verdict (see the module's docstring)."""

    alpha: float = 0.05
    min_seeds: int = 3
    test: str = "paired t-test over seeds (two-sided) on the per-seed means"


#: The rules every claim is judged by (docs/reproduce.md states them).
RULES = Rules()


@dataclass(frozen=True)
class Verdict:
    """A claim's test: the statistic, p, the effect and the verdict.

    ``t``, ``df`` and ``p`` are None when the test did not run (``not
    testable``); ``t`` is None as well when the differences have no spread.
    ``effect`` and its confidence interval (``effect_ci95``, None with one
    seed) are in the measure's unit, positive in the paper's direction.
    """

    test: str
    n_seeds: int
    t: float | None
    df: int | None
    p: float | None
    effect: float
    effect_ci95: tuple[float, float] | None
    verdict: str


def judge(worse, better, rules: Rules = RULES) -> Verdict:
    """The verdict on "``better`` has the lower error", from per-seed means.

    Parameters
    ----------
    worse, better : array_like, shape (n_seeds,)
        Per seed, the mean error of the case the paper says is worse and of
        the one it says is better (same seeds, same order).
    rules : Rules

    Raises
    ------
    EvalInputError
        If the shapes differ, there is no seed, or a value is not finite.
    """
    a = np.asarray(worse, dtype=np.float64).ravel()
    b = np.asarray(better, dtype=np.float64).ravel()
    if a.shape != b.shape or a.size == 0 or not (np.isfinite(a).all() and np.isfinite(b).all()):
        raise EvalInputError("a claim needs the same number (>= 1) of finite per-seed means "
                             f"on both sides, got {a.size} and {b.size}")
    diff = SeedMean.of(a - b)
    ci = None if not diff.has_ci else (diff.ci_low, diff.ci_high)
    n = int(a.size)
    if n < rules.min_seeds:
        return Verdict(f"{NOT_TESTABLE}: {n} seed(s), the test needs {rules.min_seeds}", n,
                       None, None, None, diff.mean, ci, NOT_TESTABLE)
    d = a - b
    if float(np.ptp(d)) <= 1e-9 * max(float(np.abs(d).max()), np.finfo(float).tiny):
        t, p = None, (1.0 if diff.mean == 0.0 else 0.0)
    else:
        t, p = paired_t(a, b)
    if p < rules.alpha and diff.mean != 0.0:
        verdict = REPRODUCED if diff.mean > 0 else REFUTED
    else:
        verdict = NOT_SIGNIFICANT
    return Verdict(rules.test, n, t, n - 1, p, diff.mean, ci, verdict)


@dataclass(frozen=True)
class Claim:
    """One claim of the paper on one measure, and its verdict.

    ``kind`` is ``"data"`` (more data lowers the error), ``"size"`` (the
    larger map beats the smaller) or ``"pointing"`` (the larger map points
    better); ``worse`` and ``better`` name the cases (``"5x5 first 1%"``).
    """

    id: str
    kind: str
    claim: str
    measure: str
    unit: str
    worse: str
    better: str
    result: Verdict

    @property
    def verdict(self) -> str:
        """The verdict (one of :data:`VERDICTS`)."""
        return self.result.verdict

    def to_dict(self) -> dict:
        """Plain dict for summary.json (the verdict's fields at the top level)."""
        d = asdict(self)
        d.update(d.pop("result"))
        d["effect_ci95"] = None if d["effect_ci95"] is None else list(d["effect_ci95"])
        return d


def _claim(kind: str, text: str, measure: str, worse: tuple[str, np.ndarray],
           better: tuple[str, np.ndarray], rules: Rules) -> Claim:
    what, unit = MEASURES[measure]
    ident = f"{kind}:{worse[0]}>{better[0]}:{measure}".replace(" ", "_")
    return Claim(ident, kind, f"{text} ({what})", measure, unit, worse[0], better[0],
                 judge(worse[1], better[1], rules))


def _pct(fraction: float) -> str:
    return f"{100 * fraction:g}%"


def table1_claims(means: Mapping, maps: list[str], fractions: list[float],
                  rules: Rules = RULES) -> list[Claim]:
    """The Table 1 claims on every measure the means hold.

    Parameters
    ----------
    means : mapping
        ``(map label, fraction) -> {measure: per-seed means (n_seeds,)}``
        for the first-share cells (the paper's).
    maps : list of str
        Map labels, smallest first.
    fractions : list of float
        Shares of the session, increasing.
    """
    out = []
    fractions = sorted(fractions)
    for measure in MEASURES:
        for label in maps:
            for lo, hi in zip(fractions, fractions[1:], strict=False):
                out.append(_claim(
                    "data", f"{label}: more data lowers the error, {_pct(lo)} -> {_pct(hi)}",
                    measure, (f"{label} first {_pct(lo)}", means[(label, lo)][measure]),
                    (f"{label} first {_pct(hi)}", means[(label, hi)][measure]), rules))
        for small, large in zip(maps, maps[1:], strict=False):
            for f in fractions:
                out.append(_claim(
                    "size", f"{large} beats {small} on the first {_pct(f)}", measure,
                    (f"{small} first {_pct(f)}", means[(small, f)][measure]),
                    (f"{large} first {_pct(f)}", means[(large, f)][measure]), rules))
    return out


def pointing_claims(means: Mapping, small: str, large: str,
                    rules: Rules = RULES) -> list[Claim]:
    """The pointing experiment's claim, once per measure both maps' means hold.

    ``means`` maps each model's tag to ``{measure: per-seed means over the
    detected frames (n_seeds,)}``.
    """
    measures = [m for m in MEASURES if m in means[small] and m in means[large]]
    if not measures:
        raise EvalInputError(f"no measure of the pointing experiment for {small} and {large}")
    return [_claim("pointing", f"{large} points better than {small} in the pointing experiment",
                   m, (f"{small} pointing", means[small][m]),
                   (f"{large} pointing", means[large][m]), rules) for m in measures]


def counts(claims: list[Claim]) -> dict[str, int]:
    """How many claims got each verdict (every verdict listed, 0 included)."""
    return {v: sum(c.verdict == v for c in claims) for v in VERDICTS}


__all__ = ["MEASURES", "NOT_SIGNIFICANT", "NOT_TESTABLE", "REFUTED", "REPRODUCED", "RULES",
           "VERDICTS", "Claim", "Rules", "Verdict", "counts", "judge", "pointing_claims",
           "table1_claims"]
