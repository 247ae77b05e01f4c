"""The self-collision benchmark runs end to end and agrees with coal (no timed assertions)."""

import dataclasses

from babbling.config import ObservationConfig
from eval.bench import modules, run_all


def test_selfcollision_bench_quick():
    assert "selfcollision" in modules()
    rows = run_all(["selfcollision"], quick=True)
    posture, session = rows[:2]
    assert posture.unit == "postures" and posture.ours_per_s > 0 and posture.baseline_per_s > 0
    assert posture.extra["missed_by_ours"] == 0  # conservative: never clear where coal is not
    assert posture.extra["agreement"] >= 0.97
    assert session.unit == "frames" and session.ours_per_s > 0 and session.baseline_per_s > 0
    assert session.extra["skipped_targets"] >= 0
    assert 1.0 <= session.extra["samples_per_segment"]
    assert "postures per straight segment" in session.notes
    has_occlusion = "occlusion" in {f.name for f in dataclasses.fields(ObservationConfig)}
    assert len(rows) == (3 if has_occlusion else 2)
    if has_occlusion:
        both = rows[2]
        assert both.extra["detection_rate"] <= both.extra["detection_rate_off"]
