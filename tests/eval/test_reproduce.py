"""The reproduction on a shortened configuration, one seed: the files, the rows, the prose."""

import csv
import json
import math
import re

import numpy as np
import pytest

from babbling.person import PersonConfig
from eval.cli import main
from eval.errors import EvalInputError
from eval.experiments.reproduce import ReproduceConfig, reproduce

SHORT = ReproduceConfig(
    seeds=0, train_minutes=10.0, test_minutes=4.0, n_iterations=8000,
    person=PersonConfig(duration_s=40.0, n_frames=400),
)
FILES = ("table1.csv", "table1_seeds.csv", "table1.md", "pointing.csv", "summary.json",
         "README.md", "fig_lattice_5x5.png", "fig_lattice_15x15.png",
         "fig_pointing_trajectory.png", "fig_errors.png", "fig_table1_seeds.png")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    return reproduce(SHORT, out, progress=False)


def row(result, label, fraction, sample="first"):
    """The first seed's Table 1 row of ``label`` on ``fraction`` (``sample`` as taken)."""
    return next(r for r in result.seeds[0].rows
                if r.map == label and r.fraction == fraction and r.sample == sample)


def test_every_report_file_exists(run):
    for name in FILES:
        path = run.out_dir / name
        assert path.is_file() and path.stat().st_size > 0, name
    assert not list(run.out_dir.glob(".*.tmp"))


def test_table_cells_present_and_finite(run):
    with open(run.out_dir / "table1_seeds.csv") as f:
        records = list(csv.DictReader(f))
    assert [(r["map"], r["sample"]) for r in records] == (
        [("5x5", "first"), ("5x5", "random"), ("5x5", "first"), ("5x5", "first"),
         ("15x15", "first"), ("15x15", "random"), ("15x15", "first"), ("15x15", "first"),
         ("ik", "none")])
    for r in records:
        for key, value in r.items():
            if key in ("map", "sample"):
                continue
            if r["map"] == "ik" and key.startswith(("quantization", "paper", "fraction")):
                assert value == ""  # not defined for the IK: no map, no data, no paper figure
                continue
            if r["sample"] == "random" and key.startswith("paper"):
                assert value == ""  # the control is not in the paper
                continue
            assert value != "" and math.isfinite(float(value)), (r["map"], key)
    ik = records[-1]
    assert ik["n_train"] == "0" and ik["fraction"] == ""
    assert "n/a (no map)" in (run.out_dir / "table1.md").read_text()


def test_one_seed_has_no_interval_and_says_so(run):
    """With one seed the CI is not applicable: empty cells, a stated reason, no NaN."""
    with open(run.out_dir / "table1.csv") as f:
        records = list(csv.DictReader(f))
    assert len(records) == 9 and all(r["n_seeds"] == "1" for r in records)
    for r in records:
        assert r["ci95_method"] == "not applicable: 1 seed"
        assert r["reach_mm_seed_ci95_low"] == r["reach_mm_seed_ci95_high"] == ""
        assert r["reach_mm_seed_mean"] == r["reach_mm_pooled_mean"]  # one seed: the same
    text = "".join((run.out_dir / n).read_text() for n in ("table1.csv", "summary.json",
                                                              "table1.md", "README.md"))
    assert not re.search(r"\bnan\b", text.lower())  # a NaN value (not "provenance")
    s = json.loads((run.out_dir / "summary.json").read_text())
    assert {c["verdict"] for c in s["claims"]} == {"not testable"}
    assert all(c["p"] is None and c["t"] is None for c in s["claims"])
    readme = (run.out_dir / "README.md").read_text()
    assert "is reproduced for" not in readme and "not testable" in readme


def test_errors_fall_with_data(run):
    for label in ("5x5", "15x15"):
        for metric in ("quantization_mm", "reach_mm"):
            few = row(run, label, 0.01).metrics[metric].mean
            all_ = row(run, label, 1.0).metrics[metric].mean
            assert all_ < few, (label, metric)


def test_larger_map_wins_with_all_data(run):
    for metric in ("quantization_mm", "reach_mm"):
        assert row(run, "15x15", 1.0).metrics[metric].mean < row(run, "5x5", 1.0).metrics[
            metric].mean


def test_ik_reaches_reachable_points(run):
    ik = row(run, "ik", None, "none")
    assert ik.metrics["quantization_mm"] is None
    assert np.median(ik.errors.reach_mm) < 1.0
    reached = ik.errors.reach_mm < 1.0
    assert reached.mean() > 0.5  # most noisy observations remain within reach


def test_pointing_summary(run):
    s = json.loads((run.out_dir / "summary.json").read_text())
    t = s["pointing"]["ttest"]
    assert math.isfinite(t["t"]) and math.isfinite(t["p"])
    assert t["df"] == s["pointing"]["n_detected"] - 1
    for tag in ("15x15", "5x5", "ik"):
        assert math.isfinite(s["pointing"]["models"][tag]["all"]["error_mm"]["mean"])
    assert s["pointing"]["n_frames"] == 400
    assert s["seeds"] == [0] and s["pointing"]["seed"] == 0 and "nao-pointing" in s["versions"]
    with open(run.out_dir / "pointing.csv") as f:
        frames = list(csv.DictReader(f))
    assert len(frames) == 400
    assert {"t_s", "target_x_m", "reachable", "15x15_q0", "ik_error_mm"} <= set(frames[0])


def test_report_states_the_numbers(run):
    text = (run.out_dir / "README.md").read_text()
    q15 = row(run, "15x15", 1.0).metrics["quantization_mm"].mean
    assert f"{q15:.2f}" in text
    assert "t(" in text and "![lattice 5x5]" in text


def test_same_seed_same_numbers(run, tmp_path):
    again = reproduce(SHORT, tmp_path, progress=False)
    for name in ("table1.csv", "table1_seeds.csv", "pointing.csv"):
        assert (tmp_path / name).read_bytes() == (run.out_dir / name).read_bytes()
    assert again.summary["pointing"] == run.summary["pointing"]


@pytest.mark.parametrize(
    "kwargs", [dict(seeds=-1), dict(seeds="2-1"), dict(seeds=""), dict(seeds=(1, 1)),
               dict(seeds=1.5), dict(train_minutes=0), dict(maps=("5x5",)), dict(maps="5x"),
               dict(fractions=(0.0,)), dict(maps=("5x5", "axb")), dict(n_iterations=0)]
)
def test_bad_config(kwargs):
    with pytest.raises(EvalInputError):
        ReproduceConfig(**kwargs)


def test_cli_bad_input_exit_2(tmp_path, capsys):
    out = tmp_path / "report"
    with pytest.raises(SystemExit) as exit_:  # the parser refuses it, before any folder
        main(["reproduce", "--out", str(out), "--train-minutes", "-1"])
    assert exit_.value.code == 2
    assert "argument --train-minutes" in capsys.readouterr().err
    assert not out.exists()


def test_other_map_sizes_are_labelled_from_their_size(tmp_path, capsys):
    """``reproduce --map 7x7,12x12``: every label, column and figure names the sizes run."""
    out = tmp_path / "report"
    assert main(["reproduce", "--seeds", "0", "--map", "12x12,7", "--train-minutes", "2",
                 "--test-minutes", "1", "--iterations", "800", "--out", str(out),
                 "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "paired t-test 7x7 vs 12x12" in printed
    with open(out / "table1.csv") as f:
        records = list(csv.DictReader(f))
    assert [r["map"] for r in records] == ["7x7"] * 4 + ["12x12"] * 4 + ["ik"]
    assert all(r["paper_mm_mean"] == "" for r in records)  # not in the paper
    with open(out / "pointing.csv") as f:
        header = next(csv.reader(f))
    assert [c[:-3] for c in header if c.endswith("_q0")] == ["12x12", "7x7", "ik"]
    s = json.loads((out / "summary.json").read_text())
    assert s["config"]["maps"] == ["7x7", "12x12"]
    assert list(s["pointing"]["models"]) == ["12x12", "7x7", "ik"]
    assert (s["pointing"]["ttest"]["a"], s["pointing"]["ttest"]["b"]) == ("7x7", "12x12")
    assert s["figures"]["lattice_7x7"] == "fig_lattice_7x7.png"
    assert s["figures"]["lattice_12x12"] == "fig_lattice_12x12.png"
    for name in s["figures"].values():
        assert (out / name).stat().st_size > 0, name
    from eval.report.pointing_page import WHICH_READING  # quotes the paper's own 5x5 model

    text = ((out / "README.md").read_text().replace(WHICH_READING, "")
            + (out / "table1.md").read_text() + printed)
    for paper_label in ("5x5", "15x15", "som5", "som15"):  # the old labels
        assert paper_label not in text
    readme = (out / "README.md").read_text()
    assert "reproduce --seeds 0 --map 7x7,12x12" in readme
    assert "7x7 and 12x12: not in the paper" in readme
    assert "![lattice 7x7](fig_lattice_7x7.png) ![lattice 12x12](fig_lattice_12x12.png)" in readme


def test_map_sizes_must_differ():
    with pytest.raises(EvalInputError, match="two different sizes"):
        ReproduceConfig(maps=("15x15", "15"))
    assert ReproduceConfig(maps="15x15,5").maps == ReproduceConfig().maps
