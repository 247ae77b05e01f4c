"""The som benchmark runs (quick sizes) and reports both quantization errors."""

from __future__ import annotations

import math
import sys

import pytest

from eval.bench import som_train


def test_quick_benchmark_rows():
    pytest.importorskip("minisom")
    rows = som_train.run(quick=True)
    assert som_train.NAME == "som" and len(rows) == 2
    first = rows[0]
    for key in ("qe_input_ours_m", "qe_input_minisom_m", "qe_output_ours_rad",
                "qe_output_minisom_rad"):
        assert math.isfinite(first.extra[key]) and first.extra[key] > 0
    assert first.ours_per_s > 0 and first.baseline_per_s > 0
    # Same rule, same samples, same start: the errors agree closely even at quick sizes.
    assert first.extra["qe_input_ours_m"] == pytest.approx(first.extra["qe_input_minisom_m"],
                                                           rel=0.15)


def test_missing_minisom_says_how_to_install(monkeypatch):
    from eval.errors import EvalError

    monkeypatch.setitem(sys.modules, "minisom", None)  # makes `import minisom` fail
    with pytest.raises(EvalError, match=r"nao-pointing\[bench\]"):
        som_train._minisom_class()


def test_arm_data_is_within_reach_and_limits():
    import numpy as np

    X, Q = som_train.arm_data(1000, np.random.default_rng(0))
    reach = np.linalg.norm(X - np.array([0.0, 0.098, 0.100]), axis=1)
    assert X.shape == (1000, 3) and Q.shape == (1000, 4)
    assert reach.max() < 0.25 and reach.min() > 0.05
    assert np.all((Q >= som_train._LIMITS[:, 0]) & (Q <= som_train._LIMITS[:, 1]))
