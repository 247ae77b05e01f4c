"""calibrate-observer: the sample, the fit, the held-out check, the preset, the command."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("cv2")

from babbling import ObservationConfig  # noqa: E402
from eval.cli import main  # noqa: E402
from eval.errors import EvalInputError  # noqa: E402
from eval.experiments import calibration as cal  # noqa: E402
from eval.experiments.calibration_sample import run_sample  # noqa: E402
from eval.experiments.presets import CALIBRATED_FILE, DEFAULT, calibrated_preset, get_preset  # noqa: E402
from tests.eval.test_cli_conventions import cli  # noqa: E402


@pytest.fixture(scope="module")
def result():
    return cal.calibrate(600, seed=3, n_jobs=1)


def test_sample_is_deterministic_by_seed_and_independent_of_jobs():
    a = run_sample(60, seed=5, n_jobs=1)
    b = run_sample(60, seed=5, n_jobs=2)
    c = run_sample(60, seed=6, n_jobs=1)
    for key in ("found", "p_cam_m", "corners_px", "T", "speed_px_s"):
        np.testing.assert_array_equal(a[key], b[key])
    assert not np.array_equal(a["T"], c["T"])


def test_sample_covers_the_stated_ranges(result):
    d = result["data"]
    assert d["distance_m"].min() >= 0.12 and d["distance_m"].max() <= 0.60
    assert np.degrees(d["angle_rad"]).max() <= 85.0 and np.degrees(d["angle_rad"]).max() > 80
    assert d["speed_px_s"].max() > 550
    # the viewing angle sampled is the one the marker's pose has
    np.testing.assert_allclose(np.arccos(np.clip(d["cos_view"], -1, 1)), d["angle_rad"],
                               atol=1e-9)
    found = d["found"]
    assert 0.05 < found.mean() < 0.9
    assert np.all(np.isnan(d["error_m"][~found])) and np.all(np.isfinite(d["error_m"][found]))


def test_fitted_model_matches_the_detector_on_held_out_frames(result):
    chk = result["check"]
    assert chk["n"] == 300
    assert chk["overall_tol"] == cal.overall_tolerance(300, chk["observed_rate"])
    assert abs(chk["observed_rate"] - chk["predicted_rate"]) <= chk["overall_tol"]
    assert chk["overall_ok"]


def test_fit_gives_a_valid_observation_config(result):
    obs = result["observation"]
    assert isinstance(obs, ObservationConfig)
    assert obs.replace() == obs  # validates
    assert 0.05 < obs.corner_noise_px < 5.0
    assert np.radians(40) < obs.max_view_angle_rad < np.radians(89.9)
    assert 0.0 <= obs.outlier_rate < 0.5


def test_preset_file_round_trips_into_the_preset(result, tmp_path):
    path = tmp_path / "p.json"
    path.write_text(json.dumps(cal.preset_file(result, "test")), encoding="utf-8")
    preset = calibrated_preset(path)
    cfg = preset.babbling_config().observation
    for name, value in result["fitted"].items():
        assert getattr(cfg, name) == pytest.approx(value)
    assert preset.provenance["n_frames"] == 600 and preset.provenance["seed"] == 3
    assert "check" in preset.provenance


def test_shipped_preset_loads_and_differs_from_the_default():
    assert CALIBRATED_FILE.exists()
    preset = get_preset("detector-calibrated")
    cfg = preset.babbling_config().observation
    assert isinstance(cfg, ObservationConfig)
    assert cfg != DEFAULT.babbling_config().observation
    assert preset.provenance["n_frames"] >= cal.DEFAULT_FRAMES
    assert preset.provenance["check"]["overall_ok"]


def test_preset_refuses_bad_observation_fields(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"version": 1, "values": {}, "observation":
                                {"dropout_base": 7.0}}), encoding="utf-8")
    with pytest.raises(EvalInputError, match="observation"):
        calibrated_preset(path)
    with pytest.raises(EvalInputError, match="calibrate-observer"):
        calibrated_preset(tmp_path / "missing.json")


def test_cli_default_frames_agree_with_the_library():
    from eval.cli import calibrate_observer

    assert calibrate_observer.DEFAULT_FRAMES == cal.DEFAULT_FRAMES


def test_cli_writes_its_folder_and_refuses_bad_input(tmp_path):
    ok = cli("calibrate-observer", "--frames", "40", "--jobs", "1", "--out", "cal", "--quiet",
             cwd=tmp_path)
    assert ok.returncode == 0, ok.stderr
    out = tmp_path / "cal"
    manifest = json.loads((out / "MANIFEST.json").read_text())
    names = set(manifest["files"]) if isinstance(manifest["files"], dict) else {
        f["path"] if isinstance(f, dict) else f for f in manifest["files"]}
    assert {"results.json", "detector_calibrated.json", "README.md", "detection.png",
            "error.png"} <= {str(n) for n in names}
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert calibrated_preset(out / "detector_calibrated.json").name == "detector-calibrated"
    # a non-empty folder that is no result of ours is refused, and left as it was
    other = tmp_path / "other"
    other.mkdir()
    (other / "mine.txt").write_text("x")
    bad = cli("calibrate-observer", "--frames", "40", "--out", "other", cwd=tmp_path)
    assert bad.returncode == 2 and "--force" in bad.stderr
    assert [p.name for p in other.iterdir()] == ["mine.txt"]
    for flag, value in (("--frames", "1"), ("--frames", "x"), ("--jobs", "0")):
        r = cli("calibrate-observer", flag, value, "--out", "z", cwd=tmp_path)
        assert r.returncode == 2
        assert r.stderr.startswith(f"nao-pointing: error: argument {flag}:")
        assert len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "z").exists()


def test_cli_refuses_a_missing_opencv(tmp_path, monkeypatch, capsys):
    from babbling.errors import ConfigError
    from babbling.render import _cv

    def missing():
        raise ConfigError("no cv2")

    monkeypatch.setattr(_cv, "cv2", missing)
    assert main(["calibrate-observer", "--out", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err
    assert 'pip install "nao-pointing[render]"' in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "c").exists()


def test_cli_refuses_a_sample_past_the_memory_bound(tmp_path, capsys):
    assert main(["calibrate-observer", "--frames", "1000000", "--out", str(tmp_path / "c")]) == 2
    err = capsys.readouterr().err
    assert "--frames 1000000" in err and "memory" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "c").exists()
