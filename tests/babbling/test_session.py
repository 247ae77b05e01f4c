"""Whole sessions: determinism, X and Y, the per-frame reference, fractions, defaults."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from babbling.config import BabblingConfig, ObservationConfig, TrackingConfig
from babbling.errors import ConfigError, DataError
from babbling.observation import FrameStatus, Observer
from babbling.reference import babble_frames_per_frame
from babbling.session import STAGES, babble, draw_session, n_frames_for
from babbling.strategies import get_strategy

REPO = Path(__file__).resolve().parents[2]


def test_same_seed_same_bytes(session10):
    again = babble(10.0, seed=1)
    assert again.fingerprint() == session10.fingerprint()
    assert np.array_equal(again.X, session10.X) and np.array_equal(again.Y, session10.Y)
    assert babble(10.0, seed=2).fingerprint() != session10.fingerprint()


def test_same_seed_same_bytes_in_another_process():
    strategies = ("random_targets", "random_walk", "uniform")
    code = (
        "from babbling.session import babble\n"
        f"for s in {strategies!r}: print(babble(3.0, seed=5, strategy=s).fingerprint())"
    )
    outs = [
        subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                       check=True, timeout=120).stdout.split()
        for _ in range(2)
    ]
    here = [babble(3.0, seed=5, strategy=s).fingerprint() for s in strategies]
    assert outs[0] == outs[1] == here
    assert len(set(here)) == 3


@pytest.mark.parametrize("strategy", ["random_targets", "uniform", "random_walk"])
@pytest.mark.parametrize("seed", [0, 11])
def test_x_and_y_are_finite_and_aligned(strategy, seed):
    ds = babble(2.0, seed=seed, strategy=strategy)
    f = ds.frames
    det = f.status == FrameStatus.DETECTED
    assert ds.X.shape == (det.sum(), 3) and ds.Y.shape == (det.sum(), 4)
    assert np.isfinite(ds.X).all() and np.isfinite(ds.Y).all()
    # X: the camera's estimates; Y: the measured joints of the same frames
    assert np.array_equal(ds.X, f.marker_est_m[det])
    assert np.array_equal(ds.Y, f.arm_meas_rad[det])
    assert np.array_equal(ds.t_s, f.t_s[det])
    # undetected frames are flagged, not filled
    assert np.isnan(f.marker_est_m[~det]).all()
    assert 0 < ds.detection_rate <= 1


def test_estimates_are_near_the_truth(session10):
    f = session10.frames
    det = f.detected
    err = np.linalg.norm(f.marker_est_m[det] - f.marker_true_m[det], axis=1)
    assert np.median(err) < 1e-3
    assert err.max() < 0.02


def test_measured_joints_lag_the_command_and_carry_encoder_noise(session10):
    f = session10.frames
    cfg = session10.config
    lag = cfg.arm_lag_frames
    noise = f.arm_meas_rad[lag:] - f.arm_cmd_rad[:-lag]
    inside = (np.abs(f.arm_cmd_rad[:-lag] - session10.strategy.low) > 0.01).all(axis=1)
    assert noise[inside].std() == pytest.approx(cfg.arm_encoder_noise_rad, rel=0.05)
    assert np.abs(noise.mean()) < 1e-4
    # the unlagged command differs more from what the arm does
    assert np.abs(f.arm_meas_rad - f.arm_cmd_rad).mean() > np.abs(noise).mean()


@pytest.mark.parametrize(
    ("strategy", "config"),
    [
        ("random_targets", BabblingConfig()),
        ("uniform", BabblingConfig(arm_lag_frames=0)),
        ("random_walk", BabblingConfig(tracking=TrackingConfig(on_lost="search"),
                                       observation=ObservationConfig(dropout_base=0.2))),
    ],
)
def test_fast_pipeline_equals_the_per_frame_pinocchio_pipeline(nao, strategy, config):
    n = 400
    s = get_strategy(strategy)
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, nao)
    draws = draw_session(n, 9, s, config, observer, nao)
    ref = babble_frames_per_frame(draws, config, s.continuous, nao)
    fast = babble(n / 1800, seed=9, strategy=s, config=config).frames
    assert np.array_equal(fast.status, ref.status)
    for name in ("arm_cmd_rad", "arm_meas_rad", "head_true_rad", "head_meas_rad", "hand_true_m",
                 "marker_true_m", "marker_est_m", "uv_px", "depth_m", "t_s"):
        np.testing.assert_allclose(getattr(fast, name), getattr(ref, name), atol=1e-9,
                                   err_msg=name)


def test_defaults_keep_the_hand_in_view(session10):
    """The default ranges and tracking give the paper's near-continuous detections."""
    s = session10.summary()
    assert s.detection_rate > 0.85
    assert s.n_frames == n_frames_for(10.0, 30.0) == 18_000
    assert s.n_voxels_1cm > 1000
    assert set(s.status_counts) <= {st.name for st in FrameStatus}


def test_detections_scale_with_duration(session10):
    short = babble(5.0, seed=1)
    assert short.n_frames == session10.n_frames // 2
    assert abs(short.n_detections / session10.n_detections - 0.5) < 0.05


def test_first_fraction_is_in_time_order(session10):
    for f in (0.01, 0.1, 1.0):
        part = session10.first_fraction(f)
        n = max(1, round(f * session10.n_detections))
        assert part.n_detections == n
        assert np.array_equal(part.X, session10.X[:n])
        assert np.array_equal(part.Y, session10.Y[:n])
        assert part.frames.detected[-1]
        assert part.seed == session10.seed and part.config == session10.config
    with pytest.raises(DataError, match="fraction"):
        session10.first_fraction(0.0)
    with pytest.raises(DataError, match="fraction"):
        session10.first_fraction(1.5)


def test_progress_reports_each_stage():
    seen = []
    babble(0.2, seed=0, progress=seen.append)
    assert tuple(seen) == STAGES


def test_tracking_is_what_makes_the_hand_visible():
    still = babble(2.0, seed=3, config=BabblingConfig(tracking=TrackingConfig(enabled=False)))
    assert still.detection_rate < 0.7 * babble(2.0, seed=3).detection_rate


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"minutes": -1.0}, "minutes"),
        ({"minutes": 0}, "minutes"),
        ({"minutes": float("inf")}, "minutes"),
        ({"seed": -3}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"strategy": "nope"}, "unknown strategy"),
        ({"config": {"frame_rate_hz": 30}}, "BabblingConfig"),
        ({"body": BabblingConfig()}, "pass a configuration as config="),
        ({"body": "nao"}, "nao_kin Body"),
    ],
)
def test_invalid_arguments(kwargs, words):
    with pytest.raises(ConfigError, match=words):
        babble(**{"minutes": 0.1, **kwargs})


def test_model_is_a_deprecated_alias_of_body(nao):
    with pytest.warns(DeprecationWarning, match="body="):
        old = babble(0.2, seed=0, model=nao)
    assert old.fingerprint() == babble(0.2, seed=0, body=nao).fingerprint()


def test_the_nao_s_fingerprint_is_unchanged():
    """The old code's fingerprint of babble(2, 0) (recorded before the one-pipeline change)."""
    want = "7f3797feba04fec25c5de1f665097075a0690552755ceff5d69312a003f8270b"
    assert babble(2.0, 0).fingerprint() == want


def test_the_package_does_not_import_eval():
    code = "import sys, babbling; babbling.babble(0.05); print('eval' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                         check=True, timeout=120).stdout.strip()
    assert out == "False"
