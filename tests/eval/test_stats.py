"""Our t-test and t quantile give scipy.stats' bits without importing scipy.stats."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from eval.experiments.stats import PairedTTest, paired_t, t_quantile

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("seed", range(4))
def test_paired_t_is_ttest_rel_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    for _ in range(200):
        n = int(rng.integers(2, 12)) if rng.random() < 0.5 else int(rng.integers(12, 2000))
        a = rng.normal(rng.normal(), rng.uniform(0.01, 50.0), n)
        b = a + rng.normal(0.1 * rng.normal(), rng.uniform(0.001, 5.0), n)
        expected = stats.ttest_rel(a, b)
        assert paired_t(a, b) == (float(expected.statistic), float(expected.pvalue))


def test_paired_test_record():
    a, b = np.array([3.0, 4.0, 6.0, 5.5]), np.array([2.0, 3.5, 4.0, 5.0])
    res = PairedTTest.of(a, b)
    assert (res.t, res.p, res.df) == (*paired_t(a, b), 3)
    assert res.mean_difference == pytest.approx(1.0)


@pytest.mark.parametrize("df", [1, 2, 4, 9, 29, 1400])
@pytest.mark.parametrize("q", [0.95, 0.975, 0.995])
def test_t_quantile_is_scipy_stats_t_ppf(df, q):
    assert t_quantile(q, df) == float(stats.t.ppf(q, df))


def test_the_claims_need_no_scipy_stats():
    code = ("import sys, numpy as np\n"
            "from eval.experiments.claims import judge, RULES\n"
            "from eval.experiments.stats import SeedMean, PairedTTest\n"
            "SeedMean.of([1.0, 2.0, 4.0]); PairedTTest.of(np.ones(5), np.arange(5.0))\n"
            "print('scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"
