"""``reproduce`` over seeds: seed lists, parallel = sequential, Table 1 over seeds, the control."""

import csv
import json
import math

import numpy as np
import pytest

from babbling import babble
from babbling.person import PersonConfig
from eval.cli import build_parser, main
from eval.errors import EvalInputError
from eval.experiments.claims import VERDICTS
from eval.experiments.over_seeds import CSV_COLUMNS, SEEDS_CSV_COLUMNS
from eval.experiments.reproduce import ReproduceConfig, reproduce, resolve_jobs
from eval.experiments.seed_run import parse_seeds, seeds_text
from eval.experiments.table1 import _control_sample

SMALL = dict(train_minutes=2.0, test_minutes=1.0, maps="3x3,4x4", n_iterations=1500,
             person=PersonConfig(n_frames=200))
FILES = ("table1.csv", "table1_seeds.csv", "table1.md", "pointing.csv", "summary.json",
         "README.md")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Seeds 0-2 with one job and with two; seed 1 alone."""
    out = {}
    for name, seeds, jobs in (("seq", "0-2", 1), ("par", "0-2", 2), ("one", "1", 1)):
        folder = tmp_path_factory.mktemp(f"seeds-{name}")
        out[name] = reproduce(ReproduceConfig(seeds=seeds, **SMALL), folder, progress=False,
                              jobs=jobs)
    return out


def _csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize(("text", "seeds"), [("0-9", tuple(range(10))), ("0,3,5", (0, 3, 5)),
                                             ("7", (7,)), (" 5, 0-2 ", (0, 1, 2, 5)),
                                             (4, (4,)), ([2, 1], (1, 2))])
def test_seed_lists(text, seeds):
    assert parse_seeds(text) == seeds
    assert parse_seeds(seeds_text(seeds)) == seeds


@pytest.mark.parametrize("bad", ["", "a", "-1", "3-1", "0,0", "1-3,2", "1.5", 1.5, -2, True,
                                 [0, "x"], None])
def test_bad_seed_lists(bad):
    with pytest.raises(EvalInputError, match="seed"):
        parse_seeds(bad)


def test_seeds_on_the_command_line(tmp_path, capsys):
    assert ReproduceConfig().seeds == tuple(range(10))
    args = build_parser().parse_args(["reproduce", "--seed", "3"])
    assert args.seeds == (3,) and "--seed is deprecated" in capsys.readouterr().err
    assert build_parser().parse_args(["reproduce"]).seeds == tuple(range(10))
    for flags, what in ((["--seeds", "2-1"], "ends below its start"),
                        (["--seeds", "x"], "not a seed"), (["--jobs", "0"], "--jobs")):
        with pytest.raises(SystemExit) as exit_:  # the parser refuses it
            main(["reproduce", "--out", str(tmp_path), *flags])
        assert exit_.value.code == 2
        err = capsys.readouterr().err.strip()
        assert what in err and "\n" not in err


def test_jobs():
    assert resolve_jobs(None, 10) >= 1 and resolve_jobs(8, 3) == 3
    for bad in (0, -1, 1.5, True):
        with pytest.raises(EvalInputError, match="jobs"):
            resolve_jobs(bad, 3)


def test_parallel_is_sequential(runs):
    """jobs=2 (loky processes) writes byte-identical files to jobs=1."""
    for name in FILES:
        assert (runs["par"].out_dir / name).read_bytes() == (
            runs["seq"].out_dir / name).read_bytes(), name


def test_a_seed_is_the_same_in_any_run(runs):
    """Seed 1's rows of a run over 0-2 are those of a run on seed 1 alone."""
    many = [{k: v for k, v in r.items() if k != "seed"}
            for r in _csv(runs["seq"].out_dir / "table1_seeds.csv") if r["seed"] == "1"]
    alone = [{k: v for k, v in r.items() if k != "seed"}
             for r in _csv(runs["one"].out_dir / "table1_seeds.csv")]
    assert many == alone and alone
    assert runs["seq"].seeds[1].child_seeds == runs["one"].seeds[0].child_seeds


def test_table1_over_seeds(runs):
    cells = _csv(runs["seq"].out_dir / "table1.csv")
    rows = _csv(runs["seq"].out_dir / "table1_seeds.csv")
    assert list(cells[0]) == CSV_COLUMNS and list(rows[0]) == SEEDS_CSV_COLUMNS
    assert len(rows) == 3 * len(cells)
    for cell in cells:
        mine = [r for r in rows if (r["map"], r["sample"], r["fraction"]) == (
            cell["map"], cell["sample"], cell["fraction"])]
        assert len(mine) == 3 and cell["n_seeds"] == "3"
        assert cell["ci95_method"] == "t over 3 seeds"
        per_seed = np.array([float(r["reach_mm_mean"]) for r in mine])
        mean = float(cell["reach_mm_seed_mean"])
        assert mean == pytest.approx(per_seed.mean(), rel=1e-5)
        assert float(cell["reach_mm_seed_sd"]) == pytest.approx(per_seed.std(ddof=1), rel=1e-4)
        assert float(cell["reach_mm_seed_ci95_low"]) < mean < float(
            cell["reach_mm_seed_ci95_high"])
        assert int(cell["n_test_pooled"]) == sum(int(r["n_test"]) for r in mine)
        pooled = float(cell["reach_mm_pooled_mean"])  # the n-weighted mean of the seeds' means
        weights = np.array([int(r["n_test"]) for r in mine])
        assert pooled == pytest.approx(np.average(per_seed, weights=weights), rel=1e-5)
    ik = cells[-1]
    assert (ik["map"], ik["sample"], ik["fraction"], ik["n_train_per_seed_mean"]) == (
        "ik", "none", "", "0")
    assert ik["quantization_mm_seed_mean"] == ik["quantization_mm_pooled_mean"] == ""


def test_claims_in_the_summary(runs):
    s = json.loads((runs["seq"].out_dir / "summary.json").read_text())
    claims = s["claims"]
    assert len({c["id"] for c in claims}) == len(claims) == 3 * (2 * 2 + 3) + 3
    assert {c["measure"] for c in claims} == {"quantization_mm", "reach_mm", "pointing_deg"}
    assert sum(s["claim_counts"].values()) == len(claims)
    readme = (runs["seq"].out_dir / "README.md").read_text()
    for c in claims:
        assert c["verdict"] in VERDICTS and c["n_seeds"] == 3 and c["df"] == 2
        assert math.isfinite(c["effect"]) and (c["t"] is None or math.isfinite(c["t"]))
        assert f"| {c['claim']} |" in readme and f"**{c['verdict']}** |" in readme
    assert s["rules"]["alpha"] == 0.05 and s["rules"]["min_seeds"] == 3
    assert "nao-pointing sensitivity" in readme and "babbling joint speed limit" in readme


def test_the_random_control():
    train = babble(2.0, seed=11)
    first = train.first_fraction(0.01).n_detections
    idx, model_seeds = _control_sample(train, 0.01, 5, 2)
    assert len(idx) == first and len(set(idx.tolist())) == first and len(model_seeds) == 2
    assert (np.diff(idx) > 0).all() and idx.max() >= first  # drawn from the whole session
    again, _ = _control_sample(train, 0.01, 5, 2)
    other, _ = _control_sample(train, 0.01, 6, 2)
    np.testing.assert_array_equal(idx, again)
    assert not np.array_equal(idx, other)


def test_one_bar_over_seeds_on_stderr(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("eval.progress.is_terminal", lambda stream: True)  # as on a terminal
    assert main(["reproduce", "--seeds", "0,1", "--jobs", "1", "--out", str(tmp_path),
                 "--train-minutes", "1", "--test-minutes", "0.5", "--map", "3x3,4x4",
                 "--iterations", "500", "--pointing-frames", "100"]) == 0
    captured = capsys.readouterr()
    assert "seed 1: training 4x4 on 100%" in captured.err and "writing the report" in captured.err
    assert "seed 0: babbling" in captured.err.split("\r")[1]  # the bar opens on the first stage
    assert "seed 0:" not in captured.out and "%|" not in captured.out
    assert "Table 1, robot nao, 2 seed(s) (0,1" in captured.out
    s = json.loads((tmp_path / "summary.json").read_text())
    assert {c["verdict"] for c in s["claims"]} == {"not testable"}
