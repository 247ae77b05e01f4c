"""Presets: the default is the configs' defaults; paper-fit loads from its fit file, validated."""

import dataclasses
import json

import numpy as np
import pytest

from babbling import BabblingConfig
from babbling.strategies import RandomTargets
from eval.errors import EvalInputError
from eval.experiments.paper_fit import FIT_GRID
from eval.experiments.presets import (
    BOUNDS,
    DEFAULT,
    FIELDS,
    PAPER_FIT_FILE,
    PAPER_FIT_VERSION,
    Preset,
    fitted_preset,
    get_preset,
    preset_names,
)
from nao_kin.bodies import get_body
from som import PAPER_TRAINING


def test_default_preset_is_the_configs_defaults():
    body = get_body("nao")
    assert DEFAULT.strategy(body) == RandomTargets()
    assert DEFAULT.babbling_config() == BabblingConfig()
    assert DEFAULT.training() == PAPER_TRAINING
    assert DEFAULT.training(500) == dataclasses.replace(PAPER_TRAINING, n_iterations=500)
    assert set(DEFAULT.rationale) == set(FIELDS)
    assert all(DEFAULT.rationale.values())


def test_names_and_unknown_name():
    assert preset_names()[0] == "default" and "paper-fit" in preset_names()
    assert get_preset("default") is DEFAULT
    with pytest.raises(EvalInputError, match="unknown preset 'paper'.*default"):
        get_preset("paper")


@pytest.mark.parametrize("change", [{"max_speed_rad_s": 0.0}, {"workspace_scale": -1},
                                    {"sigma_end": 2 * PAPER_TRAINING.sigma},
                                    {"corner_noise_px": float("nan")}, {"standardize": 1},
                                    {"max_accel_rad_s2": True}, {"schedule": "fast"},
                                    {"activation": None}, {"outlier_rate": 0.9}])
def test_bad_values_raise(change):
    with pytest.raises(EvalInputError, match=next(iter(change))):
        DEFAULT.replace(**change)


def test_unknown_field_raises():
    with pytest.raises(EvalInputError, match="unknown preset field"):
        DEFAULT.replace(speed=1.0)


@pytest.mark.parametrize("scale", [0.5, 1.3, 2.0])
def test_workspace_scale_about_the_centres_within_the_limits(scale):
    body = get_body("nao")
    r = np.asarray(body.babbling_ranges_rad)
    got = np.asarray(DEFAULT.replace(workspace_scale=scale).ranges_rad(body))
    assert np.all(got[:, 0] >= body.arm_lower) and np.all(got[:, 1] <= body.arm_upper)
    centre, width = r.mean(axis=1), r[:, 1] - r[:, 0]
    inside = (centre - scale * width / 2 >= body.arm_lower) & (
        centre + scale * width / 2 <= body.arm_upper)
    np.testing.assert_allclose(got[inside].mean(axis=1), centre[inside])
    np.testing.assert_allclose(got[inside, 1] - got[inside, 0], scale * width[inside])
    assert np.all(got[~inside, 1] - got[~inside, 0] < scale * width[~inside])
    assert DEFAULT.ranges_rad(body) is None


def test_paper_fit_loads_from_its_file_and_is_valid():
    data = json.loads(PAPER_FIT_FILE.read_text(encoding="utf-8"))
    preset = get_preset("paper-fit")
    assert isinstance(preset, Preset) and preset.name == "paper-fit"
    assert set(data["values"]) <= set(FIT_GRID) | set(BOUNDS)
    for name, value in data["values"].items():
        assert getattr(preset, name) == value
        assert name in preset.rationale and "fit" in preset.rationale[name]
    for name in set(FIELDS) - set(data["values"]):
        assert getattr(preset, name) == getattr(DEFAULT, name)
    prov = preset.provenance
    assert not set(prov["fit_seeds"]) & set(prov["judge_seeds"])
    assert prov["judge_seeds"] == list(range(10))
    assert len(prov["judged"]["cells"]) == 6


def test_fit_file_errors(tmp_path):
    with pytest.raises(EvalInputError, match="sensitivity --fit"):
        fitted_preset(tmp_path / "none.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{not json", encoding="utf-8")
    with pytest.raises(EvalInputError, match="cannot read"):
        fitted_preset(bad)
    bad.write_text(json.dumps({"version": PAPER_FIT_VERSION + 1, "values": {}}),
                   encoding="utf-8")
    with pytest.raises(EvalInputError, match="version"):
        fitted_preset(bad)
    bad.write_text(json.dumps({"version": PAPER_FIT_VERSION, "values": {"speed": 1}}),
                   encoding="utf-8")
    with pytest.raises(EvalInputError, match="unknown preset field"):
        fitted_preset(bad)
    bad.write_text(json.dumps({"version": PAPER_FIT_VERSION,
                               "values": {"max_speed_rad_s": 1e3}}), encoding="utf-8")
    with pytest.raises(EvalInputError, match="max_speed_rad_s"):
        fitted_preset(bad)
