"""The realism study: its conditions, statistics and page (fast: made-up per-seed values)."""

from __future__ import annotations

import math

import pytest

from eval.cli.realism import CONDITION_NAMES, OBSERVER_NAMES
from eval.errors import EvalInputError
from eval.experiments.presets import DEFAULT, get_preset
from eval.experiments.realism import (
    CONDITIONS,
    DEFAULT_CONDITIONS,
    PAPER_FIGURES,
    SWITCHES,
    condition_settings,
    direction,
    select_conditions,
    summarize,
)
from eval.report.realism_page import findings, render

SEEDS = (0, 1, 2, 3, 4)
PAPER_CELL = "table1 15x15 100% quantization_mm"


def test_the_cli_names_the_same_conditions():
    assert set(CONDITION_NAMES) == set(DEFAULT_CONDITIONS) - {"none"}
    assert set(CONDITION_NAMES + OBSERVER_NAMES) == set(CONDITIONS) - {"none"}


def test_the_observer_conditions_change_the_observation_and_nothing_else():
    calibrated, motion = condition_settings(DEFAULT, "calibrated")
    fitted = get_preset("detector-calibrated")
    assert motion == "instant" and calibrated.values() == {
        **DEFAULT.values(), "corner_noise_px": fitted.corner_noise_px,
        "outlier_rate": fitted.outlier_rate}
    assert calibrated.babbling_config().observation == fitted.babbling_config().observation
    rendered, _ = condition_settings(DEFAULT, "rendered")
    assert rendered.values() == DEFAULT.values()
    assert rendered.babbling_config() == DEFAULT.babbling_config().replace(
        observation=DEFAULT.babbling_config().observation.replace(observer="rendered"))


def test_the_switches_are_the_realism_fields_and_the_arm_motion():
    from eval.experiments.presets import REALISM_FIELDS

    assert {s.field for s in SWITCHES} == {*REALISM_FIELDS, "arm_motion"}


def test_each_condition_turns_on_exactly_its_switches():
    for condition in CONDITIONS:
        preset, arm_motion = condition_settings(DEFAULT, condition)
        for s in SWITCHES:
            on = condition in (s.name, "all")
            got = arm_motion if s.field == "arm_motion" else getattr(preset, s.field)
            assert got == (s.on if on else s.off), (condition, s.name)
    with pytest.raises(EvalInputError, match="unknown condition"):
        condition_settings(DEFAULT, "gravity")


def test_select_conditions_keeps_none_first_and_refuses_unknown_names():
    assert select_conditions("all,occlusion") == ("none", "occlusion", "all")
    assert select_conditions(None) == DEFAULT_CONDITIONS
    assert select_conditions("rendered") == ("none", "rendered")
    with pytest.raises(EvalInputError, match="--only"):
        select_conditions("occlusion,wind")


def test_direction_needs_significance():
    assert direction(-1.0, 0.01) == "towards"
    assert direction(1.0, 0.01) == "away"
    assert direction(-1.0, 0.2) == "no significant change"
    assert direction(-1.0, math.nan) == "no significant change"


def _per_seed(shift: dict) -> dict:
    """``none`` near the paper's figure with seed noise; each condition shifted by ``shift``."""
    paper = PAPER_FIGURES[PAPER_CELL]
    noise = [0.3, -0.2, 0.1, -0.4, 0.2]
    out = {}
    for c in ("none", *shift):
        for s, e in zip(SEEDS, noise, strict=True):
            delta = shift.get(c, 0.0)
            out[(c, s)] = {PAPER_CELL: paper + 5.0 + e + delta + 0.05 * s * (c != "none"),
                           "detection_rate": 0.8 + 0.01 * e}
    return out


def test_summarize_reports_paired_changes_and_the_paper_direction():
    per_seed = _per_seed({"occlusion": -3.0, "arm_motion": 4.0, "head_limits": 0.0})
    conditions = ("none", "occlusion", "head_limits", "arm_motion")
    rows = {(r["condition"], r["measure"]): r for r in summarize(per_seed, conditions, SEEDS)}
    none = rows[("none", PAPER_CELL)]
    assert none["n_seeds"] == 5 and none["ci_low"] < none["mean"] < none["ci_high"]
    assert math.isnan(none["change"]) and none["vs_paper"] == ""
    occ = rows[("occlusion", PAPER_CELL)]
    assert occ["change_ci_low"] < occ["change"] < occ["change_ci_high"] < 0
    assert occ["change_p"] < 0.05 and occ["vs_paper"] == "towards"
    assert rows[("arm_motion", PAPER_CELL)]["vs_paper"] == "away"
    # no paper figure for the detection rate: no direction, but the change is there
    assert rows[("occlusion", "detection_rate")]["vs_paper"] == ""
    assert rows[("occlusion", "detection_rate")]["change_p"] == 1.0  # all differences zero


def test_the_page_states_only_significant_changes():
    per_seed = _per_seed({"occlusion": -3.0, "head_limits": 0.0})
    rows = summarize(per_seed, ("none", "occlusion", "head_limits"), SEEDS)
    text = "\n".join(findings(rows, 0.05))
    assert "**occlusion** changed (p < 0.05)" in text and "towards the paper's" in text
    assert "**head_limits** changed (p < 0.05)" in text  # 0.05 s per seed: a real trend
    flat = _per_seed({"head_limits": 0.0})
    for key in flat:
        if key[0] == "head_limits":
            flat[key] = dict(flat[("none", key[1])])
    rows = summarize(flat, ("none", "head_limits"), SEEDS)
    assert "**head_limits** changed no measure significantly" in "\n".join(findings(rows, 0.05))
    meta = {"command": "nao-pointing realism", "wall_s": 1.0, "n_jobs": 1, "seeds": list(SEEDS),
            "protocol": {"train_minutes": 3, "test_minutes": 1, "n_iterations": 10},
            "preset": "default"}
    page = render(rows, [{"name": s.name, "field": s.field, "on": s.on, "what": s.what}
                         for s in SWITCHES], meta, 0.05)
    assert "| measure | paper | none | head_limits |" in page


@pytest.mark.parametrize("argv, match", [
    (["--seeds", "3"], "at least 2 seeds"),
    (["--only", "occlusion,rain"], "unknown condition(s) 'rain'"),
    (["--jobs", "0"], "--jobs"),
])
def test_bad_input_is_one_line_and_exit_2(argv, match, capsys, tmp_path):
    from eval.cli import main

    out = tmp_path / "r"
    try:  # the parser exits; a check of the run returns the code
        code = main(["realism", "--out", str(out), "--quick", "--quiet", *argv])
    except SystemExit as exit_:
        code = exit_.code
    assert code == 2
    err = capsys.readouterr().err
    assert match in err and err.startswith("nao-pointing: error:") and err.count("\n") == 1
    assert not out.exists()


def test_a_quick_run_writes_every_file(tmp_path, capsys):
    import csv
    import json

    from eval.cli import main

    out = tmp_path / "r"
    assert main(["realism", "--out", str(out), "--quick", "--quiet", "--only", "arm_motion",
                 "--seeds", "0-1", "--jobs", "1"]) == 0
    assert "README.md" in capsys.readouterr().out
    rows = list(csv.DictReader((out / "realism.csv").open(encoding="utf-8")))
    assert {r["condition"] for r in rows} == {"none", "arm_motion"}
    data = json.loads((out / "realism.json").read_text(encoding="utf-8"))
    assert data["seeds"] == [0, 1] and data["conditions"] == ["none", "arm_motion"]
    # the moving arm changes the pointing experiment only: the sessions are the same
    by = {(r["condition"], r["measure"]): r for r in rows}
    assert by[("arm_motion", "detection_rate")]["change"] == "0"
    assert float(by[("arm_motion", "pointing ik reach_mm")]["change"]) > 0
    page = (out / "README.md").read_text(encoding="utf-8")
    assert "## Findings" in page and "| measure | paper | none | arm_motion |" in page
