"""``reproduce --preset``: the preset's sessions and training, recorded; "Two presets"."""

import json

import pytest

from babbling import babble
from babbling.person import PersonConfig
from eval.cli import main
from eval.errors import EvalInputError
from eval.experiments import presets
from eval.experiments.presets import PAPER_FIT_FILE, fitted_preset, get_preset
from eval.experiments.reproduce import ReproduceConfig, presets_compared, reproduce
from eval.experiments.training import child_seeds
from eval.report.presets_text import presets_section
from nao_kin.bodies import get_body
from som import TrainingConfig

SMALL = dict(seeds="0,1", train_minutes=2.0, test_minutes=1.0, n_iterations=300,
             person=PersonConfig(n_frames=100))


@pytest.fixture(scope="module")
def fit_run(tmp_path_factory):
    """Two seeds of the paper's map sizes, at small settings, on the paper-fit preset."""
    out = tmp_path_factory.mktemp("paper-fit")
    return reproduce(ReproduceConfig(preset="paper-fit", **SMALL), out, progress=False, jobs=1)


def test_config_records_the_preset():
    cfg = ReproduceConfig(preset="paper-fit", **SMALL)
    d = cfg.to_dict()
    assert d["preset"] == "paper-fit"
    assert ReproduceConfig(preset=d["preset"], **SMALL) == cfg
    assert "--preset paper-fit" in cfg.command()
    assert "--preset" not in ReproduceConfig(**SMALL).command()
    assert cfg.training == get_preset("paper-fit").training(cfg.n_iterations)
    assert ReproduceConfig().training == TrainingConfig(n_iterations=ReproduceConfig().n_iterations)


@pytest.mark.parametrize("bad", ["nope", "", None, ["default"]])
def test_bad_preset(bad):
    with pytest.raises(EvalInputError, match="preset"):
        ReproduceConfig(preset=bad)


def test_cli_unknown_preset_one_line_exit_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:  # the parser refuses it
        main(["reproduce", "--out", str(tmp_path), "--preset", "nope"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "invalid choice: 'nope'" in err and "paper-fit" in err


def test_summary_records_the_preset(fit_run):
    summary = json.loads((fit_run.out_dir / "summary.json").read_text())
    expected = json.loads(json.dumps(get_preset("paper-fit").to_dict()))
    assert summary["preset"] == expected
    assert summary["preset"]["values"]["max_speed_rad_s"] == fitted_preset().max_speed_rad_s
    assert summary["config"]["preset"] == "paper-fit"
    assert "--preset paper-fit" in (fit_run.out_dir / "README.md").read_text()


def test_sessions_are_the_presets(fit_run):
    """Each seed's sessions are babble(...) with the preset's strategy and config."""
    body, p = get_body("nao"), get_preset("paper-fit")
    for result in fit_run.seeds:
        train_seed = child_seeds(result.seed, 5)[0]
        assert result.child_seeds["train"] == train_seed
        data = babble(2.0, seed=train_seed, body=body, strategy=p.strategy(body),
                      config=p.babbling_config())
        default = babble(2.0, seed=train_seed, body=body)
        assert result.sessions["train"]["n_detections"] == data.n_detections
        assert data.n_detections != default.n_detections or not (data.X == default.X).all()


def test_two_presets_section_numbers_from_the_fit_file(fit_run):
    page = (fit_run.out_dir / "README.md").read_text()
    assert "## Two presets" in page
    section = page.split("## Two presets", 1)[1].split("\n## ", 1)[0]
    data = json.loads(PAPER_FIT_FILE.read_text())
    judged = data["provenance"]["judged"]
    for cell in judged["cells"]:
        assert f"{cell['mean']:.1f} [{cell['ci_low']:.1f}, {cell['ci_high']:.1f}]" in section
        assert f"{100 * cell['relative_error']:+.1f}%" in section
    assert f"{100 * judged['max_abs_relative_error']:.1f}%" in section
    assert "stored nowhere" in section  # this run is paper-fit: no default numbers to show
    for name, value in data["values"].items():
        assert f"{value:g}" in section, name
    speed = data["values"]["max_speed_rad_s"]
    ratio = presets.DEFAULT.max_speed_rad_s / speed
    assert f"{ratio:.3g} times slower" in section and "what the fit implies" in section


def test_section_on_a_default_run_and_without_the_fit(fit_run, monkeypatch, tmp_path):
    meta = {"preset": get_preset("default").to_dict(), "body": fit_run.summary["body"],
            "presets": presets_compared()}
    text = presets_section(fit_run.table1, meta)
    assert "default: this run, 2 seed(s)" in text and "stored nowhere" not in text
    missing = tmp_path / "missing.json"
    monkeypatch.setitem(presets._PRESETS, "paper-fit", lambda: fitted_preset(missing))
    gone = presets_compared()
    assert "error" in gone["paper-fit"]
    text = presets_section(fit_run.table1, {**meta, "presets": gone})
    assert "not available" in text and "sensitivity --fit" in text
