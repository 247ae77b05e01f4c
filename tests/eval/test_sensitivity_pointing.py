"""The pointing axis of ``sensitivity``: the person's distance range, on a tiny setting."""

import csv
import json
import math

import numpy as np
import pytest

from babbling.person import PersonConfig, person_trajectory
from eval.cli import main
from eval.errors import EvalInputError
from eval.experiments.pointing import arm_reach_m
from eval.experiments.sensitivity import AXES, Protocol
from eval.experiments.sensitivity_pointing import (
    PERSON_AXES,
    POINTING_MEASURES,
    QUICK_DETECTED,
    run_pointing_sensitivity,
    seed_rows,
    select_all,
)
from eval.report.sensitivity_page import pointing_effects
from nao_kin.bodies import get_body

#: Short sessions and training: the code path of a full run, not its numbers.
TINY = Protocol(train_minutes=1.0, test_minutes=0.5, n_iterations=300)
RADIUS = PERSON_AXES[0]
TIMES = ("train_s", "pointing_s")


@pytest.fixture(scope="module")
def quick():
    return run_pointing_sensitivity(seeds="0-1", protocol=TINY, quick=True, progress=False)


def _numbers(rows):
    return [{k: v for k, v in r.items() if k not in TIMES} for r in rows]


def test_axis_range_holds_the_default_and_is_ordered():
    for axis in PERSON_AXES:
        assert 1.0 in axis.values and list(axis.values) == sorted(set(axis.values))
        assert axis.why and axis.field in PersonConfig.__dataclass_fields__
    assert RADIUS.person(2.0, PersonConfig()).radius_m == (0.28, 0.80)


def test_select_all_splits_table1_and_pointing_axes():
    assert select_all(None) == (AXES, PERSON_AXES)
    assert select_all("person_radius") == ((), (RADIUS,))
    axes, person = select_all("person_radius,noise")
    assert [a.name for a in axes] == ["noise"] and person == (RADIUS,)
    with pytest.raises(EvalInputError, match="unknown axis.*person_radius"):
        select_all("radius")


def test_quick_rows_carry_both_readings_and_the_shares(quick):
    assert quick.values == {RADIUS.name: RADIUS.quick_values()}
    assert len(quick.seed_rows) == 2 * 2
    for r in quick.seed_rows:
        assert r["n_detected"] == QUICK_DETECTED and r["n_frames"] >= QUICK_DETECTED
        for m in POINTING_MEASURES:
            assert math.isfinite(r[m]), m
        for reading in ("winner", "posture"):
            assert r[f"{reading}_5x5_mm"] > 0 and r[f"{reading}_15x15_mm"] > 0
    by_measure = {(r["value"], r["measure"]): r for r in quick.rows}
    assert {m for _, m in by_measure} == set(POINTING_MEASURES)
    for (_, m), r in by_measure.items():
        assert r["n_seeds"] == 2 and r["ci_low"] <= r["mean"] <= r["ci_high"], m


def test_within_reach_share_falls_as_the_distances_grow(quick):
    lo, hi = RADIUS.quick_values()
    for seed in (0, 1):
        rows = {r["value"]: r for r in quick.seed_rows if r["seed"] == seed}
        for share in ("within_reach_share", "within_arm_reach_share"):
            assert rows[hi][share] < rows[lo][share], (seed, share)


@pytest.mark.parametrize("seed", [0, 7])
def test_scaling_scales_every_distance_so_the_share_within_reach_cannot_grow(seed):
    body = get_body("nao")
    reach = arm_reach_m(body)
    t_s = np.arange(600) / 10.0
    d = {v: np.linalg.norm(person_trajectory(RADIUS.person(v, PersonConfig()), seed, body,
                                             t_s=t_s).p_torso_m - body.shoulder_position,
                           axis=-1) for v in RADIUS.values}
    shares = [float((d[v] <= reach).mean()) for v in RADIUS.values]
    for v in RADIUS.values:
        np.testing.assert_allclose(d[v], v * d[1.0], rtol=1e-12)
    assert shares == sorted(shares, reverse=True) and shares[0] > shares[-1]


def test_a_seed_gives_the_same_rows_and_another_seed_others():
    person = PersonConfig(n_detected=60)
    args = (RADIUS, (1.0,), TINY, person)
    from eval.experiments.presets import DEFAULT

    a, b = (_numbers(seed_rows(DEFAULT, 3, *args)) for _ in range(2))
    assert a == b
    assert _numbers(seed_rows(DEFAULT, 4, *args)) != a


def test_effects_say_how_far_the_means_move_and_whether_the_ends_overlap():
    rows = [{"axis": "x", "value": v, "measure": "within_reach_share", "mean": m,
             "ci_low": m - h, "ci_high": m + h} for v, m, h in ((1, 0.5, 0.1), (2, 0.3, 0.05),
                                                                  (3, 0.1, 0.1))]
    (e,) = pointing_effects(rows, "x")
    assert e["change"] == pytest.approx(-0.4) and e["spread"] == pytest.approx(0.4)
    assert e["ends_overlap"] is False
    rows[-1]["ci_high"] = 0.45
    assert pointing_effects(rows, "x")[0]["ends_overlap"] is True


def test_cli_only_person_radius_writes_the_csv_figure_and_page(tmp_path, capsys):
    assert main(["sensitivity", "--out", str(tmp_path), "--quick", "--quiet", "--only",
                 "person_radius", "--seeds", "0-1", "--jobs", "1"]) == 0
    assert "README.md" in capsys.readouterr().out
    text = (tmp_path / "README.md").read_text(encoding="utf-8")
    assert "`person_radius`" in text and "share of detected frames within reach" in text
    assert (tmp_path / "fig_sensitivity_person_radius.png").stat().st_size > 0
    with open(tmp_path / "sensitivity_pointing.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert {r["measure"] for r in rows} == set(POINTING_MEASURES)
    assert not (tmp_path / "sensitivity.csv").exists()
    effects = json.loads((tmp_path / "sensitivity_pointing.json").read_text())["effects"]
    assert {e["measure"] for e in effects["person_radius"]} == set(POINTING_MEASURES)


def test_cli_with_a_table1_axis_appends_the_pointing_section(tmp_path, capsys):
    assert main(["sensitivity", "--out", str(tmp_path), "--quick", "--quiet", "--only",
                 "noise,person_radius", "--seeds", "0-1", "--jobs", "1"]) == 0
    capsys.readouterr()
    text = (tmp_path / "README.md").read_text(encoding="utf-8")
    assert "| noise |" in text and "## The pointing experiment: `person_radius`" in text
    assert (tmp_path / "sensitivity.csv").exists()
    assert (tmp_path / "sensitivity_pointing.csv").exists()


def test_parallel_equals_sequential(quick):
    two = run_pointing_sensitivity(seeds="0-1", protocol=TINY, quick=True, progress=False,
                                   n_jobs=2)
    assert _numbers(two.seed_rows) == _numbers(quick.seed_rows) and two.rows == quick.rows
