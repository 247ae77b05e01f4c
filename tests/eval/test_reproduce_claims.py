"""The claims' verdict rules and the prose built from them, on synthetic per-seed numbers."""

import json

import numpy as np
import pytest
from scipy import stats

from eval.errors import EvalInputError
from eval.experiments.claims import (
    NOT_SIGNIFICANT,
    NOT_TESTABLE,
    REFUTED,
    REPRODUCED,
    RULES,
    Rules,
    counts,
    judge,
    pointing_claims,
    table1_claims,
)
from eval.experiments.stats import SeedMean
from eval.report.claims_text import (
    departures,
    reach_paragraph,
    table1_paragraphs,
    verdict_sentence,
)

RNG = np.random.default_rng(12)
BASE = RNG.normal(30.0, 3.0, size=10)  # a per-seed error, mm


def test_a_clear_gain_in_the_papers_direction_is_reproduced():
    better = BASE - 5.0 + RNG.normal(0, 0.5, 10)
    v = judge(BASE, better)
    res = stats.ttest_rel(BASE, better)
    assert v.verdict == REPRODUCED
    assert v.t == pytest.approx(res.statistic) and v.p == pytest.approx(res.pvalue)
    assert v.df == 9 and v.n_seeds == 10
    assert v.effect == pytest.approx(np.mean(BASE - better)) and v.effect > 0
    lo, hi = v.effect_ci95
    assert lo < v.effect < hi


def test_a_clear_loss_is_refuted_and_noise_is_not_significant():
    worse_than_claimed = BASE + 5.0 + RNG.normal(0, 0.5, 10)
    assert judge(BASE, worse_than_claimed).verdict == REFUTED
    assert judge(BASE, worse_than_claimed).effect < 0
    noise = BASE + RNG.normal(0, 3.0, 10)
    v = judge(BASE, noise)
    assert v.p >= RULES.alpha and v.verdict == NOT_SIGNIFICANT


def test_alpha_decides_at_the_boundary():
    better = BASE - 1.0 + RNG.normal(0, 1.5, 10)
    p = stats.ttest_rel(BASE, better).pvalue
    assert judge(BASE, better, Rules(alpha=p * 1.01)).verdict == REPRODUCED
    assert judge(BASE, better, Rules(alpha=p * 0.99)).verdict == NOT_SIGNIFICANT


@pytest.mark.parametrize("n", [1, 2])
def test_fewer_than_three_seeds_is_not_testable(n):
    v = judge(BASE[:n], BASE[:n] - 10.0)
    assert v.verdict == NOT_TESTABLE and v.p is None and v.t is None and v.df is None
    assert v.effect == pytest.approx(10.0)
    assert (v.effect_ci95 is None) == (n == 1)
    assert "not testable" in v.test


def test_differences_without_spread():
    assert judge(BASE, BASE).verdict == NOT_SIGNIFICANT
    v = judge(BASE, BASE - 2.0)  # the same gain on every seed
    assert v.verdict == REPRODUCED and v.p == 0.0 and v.t is None
    assert judge(BASE, BASE + 2.0).verdict == REFUTED


@pytest.mark.parametrize("args", [([1.0, 2.0], [1.0]), ([], []), ([1.0, np.nan, 2.0],
                                                                   [0.0, 0.0, 0.0])])
def test_bad_input(args):
    with pytest.raises(EvalInputError):
        judge(*args)


def _means(n_seeds=6):
    """Synthetic per-seed means: quantization falls with data and size; reach does not."""
    rng = np.random.default_rng(3)
    out = {}
    for label, level in (("5x5", 30.0), ("15x15", 20.0)):
        for k, f in enumerate((0.01, 0.1, 1.0)):
            out[(label, f)] = {"quantization_mm": level - 4 * k + rng.normal(0, 0.2, n_seeds),
                               "reach_mm": 30.0 + rng.normal(0, 2.0, n_seeds),
                               "pointing_deg": 8.0 + rng.normal(0, 1.0, n_seeds)}
    return out


def test_every_claim_once_per_measure():
    claims = table1_claims(_means(), ["5x5", "15x15"], [0.01, 0.1, 1.0])
    ids = [c.id for c in claims]
    assert len(ids) == len(set(ids)) == 3 * (2 * 2 + 3)  # measures x (data steps + sizes)
    quant = [c for c in claims if c.measure == "quantization_mm"]
    assert {c.verdict for c in quant} == {REPRODUCED}
    assert {c.kind for c in claims} == {"data", "size"}
    assert {c.unit for c in claims if c.measure == "pointing_deg"} == {"deg"}
    assert sum(counts(claims).values()) == len(claims)
    json.dumps([c.to_dict() for c in claims])  # plain values only


def test_pointing_claim_on_the_measures_given():
    means = {"5x5": {"reach_mm": BASE + 10, "pointing_deg": BASE / 3},
             "15x15": {"reach_mm": BASE, "pointing_deg": BASE / 3 + RNG.normal(0, 1, 10)}}
    claims = pointing_claims(means, "5x5", "15x15")
    assert [c.measure for c in claims] == ["reach_mm", "pointing_deg"]
    assert claims[0].verdict == REPRODUCED and claims[0].kind == "pointing"
    with pytest.raises(EvalInputError):
        pointing_claims({"5x5": {}, "15x15": {}}, "5x5", "15x15")


def _case(c):
    return f"{c.worse} -> {c.better} ({c.result.effect:+.2f} {c.unit}"


def test_prose_says_a_trend_holds_only_where_it_is_reproduced():
    claims = table1_claims(_means(), ["5x5", "15x15"], [0.01, 0.1, 1.0])
    assert {c.verdict for c in claims} >= {REPRODUCED, NOT_SIGNIFICANT}
    for measure in ("quantization_mm", "reach_mm", "pointing_deg"):
        mine = [c for c in claims if c.kind == "data" and c.measure == measure]
        text = verdict_sentence(mine, "that more data lowers the error")
        held = text.split("is reproduced for ", 1)[1].split("; ")[0] if (
            "is reproduced for " in text) else ""
        for c in mine:
            assert _case(c) in text
            assert (_case(c) in held) == (c.verdict == REPRODUCED), (measure, c.id)
    page = " ".join(table1_paragraphs(claims, RULES.alpha))
    assert all(_case(c) in page for c in claims)


def test_the_page_says_where_reach_departs_from_the_papers_measure():
    claims = table1_claims(_means(), ["5x5", "15x15"], [0.01, 0.1, 1.0])
    pairs = departures(claims)
    assert pairs and all(q.verdict == REPRODUCED and r.verdict != REPRODUCED for q, r in pairs)
    text = reach_paragraph(claims)
    assert "departs from the paper's measure" in text
    for _, r in pairs:
        assert f"{r.worse} -> {r.better}: quantization reproduced" in text
    quant_only = [c for c in claims if c.measure == "quantization_mm"]
    assert "the same verdict" in reach_paragraph(quant_only)


def test_seed_mean_interval():
    values = BASE[:5]
    s = SeedMean.of(values)
    lo, hi = stats.t.interval(0.95, 4, loc=np.mean(values), scale=stats.sem(values))
    assert s.n == 5 and s.ci_low == pytest.approx(lo) and s.ci_high == pytest.approx(hi)
    one = SeedMean.of(values[:1])
    assert one.mean == values[0] and one.sd is None and one.ci_low is None and not one.has_ci
    assert one.ci_method == "not applicable: 1 seed"
    for bad in ([], [np.nan, 1.0]):
        with pytest.raises(EvalInputError):
            SeedMean.of(bad)
