"""The babbling-occlusion benchmark: occlusion + self-collision beside self-collision, and coal."""

from eval.bench import format_table, names, run_all


def test_quick_row_times_on_beside_off_and_coal():
    assert "babbling-occlusion" in names()
    (row,) = run_all(["babbling-occlusion"], quick=True)
    assert row.ours_per_s > 0 and row.baseline_per_s > 0
    assert row.extra["body"] == "nao"
    assert 0 < row.extra["tested_share"] <= 1 and row.extra["n_coal"] > 0
    # the marker stays tracked: most frames reach the gate, whose cost is per gated frame
    assert row.extra["tested_share"] > 0.5
    assert row.extra["detected_share"] <= row.extra["tested_share"]
    assert row.extra["both_off_per_s"] > 0
    assert "per frame reaching the gate" in row.notes
    assert row.extra["coal_per_frame_per_s"] > 0
    assert row.extra["session_over_coal"] == row.ours_per_s / row.extra["coal_per_frame_per_s"]
    assert "5e+05" in row.goal and "occlusion on" in row.goal
    table = format_table([row])
    assert "babbling with occlusion" in table and "coal" in table
    assert set(row.to_dict()) >= {"ratio", "extra", "goal_met"}
