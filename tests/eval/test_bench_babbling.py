"""The babbling benchmark runs end to end and its two pipelines agree (no timed assertions)."""

from eval.bench import modules, run_all


def test_babbling_bench_quick():
    assert "babbling" in modules()
    (row,) = run_all(["babbling"], quick=True)
    assert row.name == "babbling session" and row.unit == "frames"
    assert row.ours_per_s > 0 and row.baseline_per_s > 0
    assert row.extra["same_status"]
    assert row.extra["max_abs_diff_m"] < 1e-9
    assert 0.5 < row.extra["detection_rate"] <= 1.0


def test_babbling_bench_on_another_body():
    """The benchmark takes a body: both pipelines agree on Romeo's head-tracked camera too."""
    from eval.bench.babbling import run
    from nao_kin.bodies import get_body

    (row,) = run(quick=True, body=get_body("romeo"))
    assert row.extra["body"] == "romeo"
    assert row.extra["same_status"]
    assert row.extra["max_abs_diff_m"] < 1e-9
