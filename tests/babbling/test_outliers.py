"""Gross detection outliers: off by default, at the asked rate, far from the marker, by seed."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from babbling.config import BabblingConfig, ObservationConfig
from babbling.dataset import BabblingDataset
from babbling.errors import ConfigError, DataError
from babbling.observation import FrameStatus, Observer
from babbling.reference import babble_frames_per_frame
from babbling.session import babble, draw_session
from babbling.strategies import get_strategy
from nao_kin.model import NaoModel


def config_with(rate: float, scale_m: float = 0.22) -> BabblingConfig:
    return BabblingConfig(observation=ObservationConfig(outlier_rate=rate,
                                                        outlier_scale_m=scale_m))


@pytest.fixture(scope="module")
def clean():
    return babble(2.0, seed=3)


@pytest.fixture(scope="module")
def dirty():
    return babble(2.0, seed=3, config=config_with(0.1))


def test_the_default_rate_is_zero_and_adds_no_outliers(clean):
    assert ObservationConfig().outlier_rate == 0.0
    assert not clean.outliers.any()
    assert "OUTLIER" not in clean.summary().status_counts


def test_later_fields_are_listed_with_their_defaults():
    defaults = {f.name: f.default for f in dataclasses.fields(ObservationConfig)}
    for name, value in ObservationConfig.LATER_FIELDS.items():
        assert defaults[name] == value


def test_rate_zero_keeps_the_fingerprint_of_a_dataset_made_without_the_field(clean):
    # a dataset whose stored configuration predates the outlier fields
    legacy = clean.config.to_dict()
    for key in ObservationConfig.LATER_FIELDS:
        del legacy["observation"][key]
    old = dataclasses.replace(clean, config=BabblingConfig.from_dict(legacy))
    assert old.fingerprint() == clean.fingerprint()
    changed = dataclasses.replace(clean, config=config_with(0.0, 0.5).bind(NaoModel.load()))
    assert changed.fingerprint() != clean.fingerprint()


def test_outliers_change_only_the_outlier_frames(clean, dirty):
    a, b = clean.frames, dirty.frames
    assert np.array_equal(a.detected, b.detected)
    same = ~b.outlier
    assert np.array_equal(a.status[same], b.status[same])
    assert np.array_equal(a.marker_est_m[same], b.marker_est_m[same], equal_nan=True)
    assert np.array_equal(a.arm_meas_rad, b.arm_meas_rad)
    assert np.array_equal(a.head_true_rad, b.head_true_rad)
    assert np.array_equal(clean.Y, dirty.Y) and dirty.X.shape == clean.X.shape


def test_the_share_of_outliers_is_the_rate(dirty):
    n = dirty.n_detections
    k = int(dirty.outliers.sum())
    sd = np.sqrt(n * 0.1 * 0.9)
    assert abs(k - 0.1 * n) < 4 * sd, (k, n)
    assert dirty.summary().status_counts["OUTLIER"] == k


def test_outliers_are_far_from_the_true_marker(dirty):
    f = dirty.frames
    d = np.linalg.norm(f.marker_est_m[f.outlier] - f.marker_true_m[f.outlier], axis=1)
    assert d.max() <= 0.22 + 1e-12
    # uniform in a ball: mean distance 3/4 of the radius, 1 in 1000 within a tenth of it
    assert d.mean() == pytest.approx(0.75 * 0.22, rel=0.05)
    assert np.mean(d < 0.022) < 0.01
    good = f.detected & ~f.outlier
    e = np.linalg.norm(f.marker_est_m[good] - f.marker_true_m[good], axis=1)
    assert np.median(d) > 20 * np.median(e)


def test_outliers_are_deterministic_by_seed_and_nested_in_the_rate(dirty):
    again = babble(2.0, seed=3, config=config_with(0.1))
    assert again.fingerprint() == dirty.fingerprint()
    assert babble(2.0, seed=4, config=config_with(0.1)).fingerprint() != dirty.fingerprint()
    fewer = babble(2.0, seed=3, config=config_with(0.03)).frames.outlier
    assert fewer.sum() < dirty.frames.outlier.sum()
    assert np.all(dirty.frames.outlier[fewer])


def test_outliers_survive_the_file(dirty, tmp_path):
    back = BabblingDataset.load(dirty.save(tmp_path / "d.parquet"))
    assert back.fingerprint() == dirty.fingerprint()
    assert np.array_equal(back.outliers, dirty.outliers) and back.outliers.any()
    assert back.config.observation.outlier_rate == 0.1


def test_the_frame_by_frame_reference_makes_the_same_outliers():
    nao = NaoModel.load()
    config = config_with(0.2).bind(nao)
    s = get_strategy("random_targets").bind(nao)
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, nao)
    draws = draw_session(300, 9, s, config, observer, nao)
    ref = babble_frames_per_frame(draws, config, s.continuous, nao)
    fast = babble(300 / 1800, seed=9, strategy=s, config=config).frames
    assert np.array_equal(fast.status, ref.status) and fast.outlier.any()
    np.testing.assert_allclose(fast.marker_est_m, ref.marker_est_m, atol=1e-9)


def test_outliers_need_their_draws():
    observer = Observer(config_with(0.1).observation)
    p = np.tile([0.15, 0.1, 0.05], (5, 1))
    bare = Observer().draw_noise(5, np.random.default_rng(0))
    with pytest.raises(DataError, match="outlier_rate > 0 needs noise"):
        observer.observe(p, noise=bare)
    assert FrameStatus.OUTLIER == 6


@pytest.mark.parametrize("changes, match", [
    ({"outlier_rate": 1.0}, "outlier_rate"),
    ({"outlier_rate": -0.1}, "outlier_rate"),
    ({"outlier_scale_m": 0.0}, "outlier_scale_m"),
])
def test_bad_outlier_settings_raise(changes, match):
    with pytest.raises(ConfigError, match=match):
        ObservationConfig(**changes)
