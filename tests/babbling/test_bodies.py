"""One pipeline for every body: the registry's robots babble, track, save and load like the Nao."""

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from babbling import _head
from babbling.config import BabblingConfig, ObservationConfig, TrackingConfig
from babbling.dataset import BabblingDataset
from babbling.errors import ConfigError
from babbling.observation import Observer
from babbling.reference import babble_frames_per_frame
from babbling.session import babble, draw_session
from babbling.strategies import RandomTargets, get_strategy, strategy_names
from nao_kin.bodies import available_bodies, get_body
from nao_kin.chain import SerialChain

REPO = Path(__file__).resolve().parents[2]
OTHERS = ("pr2", "romeo", "talos", "tiago")
STRATEGIES = ("goal", "random_targets", "random_walk", "uniform")


def config_for(name):
    """The default configuration, except PR2's detector reaches 2 m.

    PR2's hand babbles up to about a metre from its head camera (its ranges
    were chosen with nao_kin's visibility measure, which counts depths to
    2 m), beyond the detector's default 1 m.
    """
    if name == "pr2":
        return BabblingConfig(observation=ObservationConfig(depth_max_m=2.0))
    return None


@pytest.fixture(scope="module")
def sessions():
    """A minute of every strategy on every other body, seed 0."""
    return {(name, s): babble(1.0, 0, s, body=get_body(name), config=config_for(name))
            for name in OTHERS for s in STRATEGIES}


def test_the_registry_is_what_is_tested():
    assert set(available_bodies()) == {"nao", *OTHERS}
    assert set(STRATEGIES) <= set(strategy_names())


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("name", OTHERS)
def test_every_strategy_babbles_saves_and_loads(sessions, name, strategy, tmp_path):
    body = get_body(name)
    ds = sessions[name, strategy]
    assert (ds.body_name, ds.arm_joints, ds.head_joints) == (name, body.arm_joints,
                                                              body.head_joints)
    assert ds.X.shape == (ds.n_detections, 3) and ds.Y.shape == (ds.n_detections, body.n_arm)
    assert ds.strategy.ranges_rad == tuple(map(tuple, body.babbling_ranges_rad.tolist()))
    # the smooth strategies keep the marker in view; independent postures jump farther
    # than the speed-limited head follows (the Nao: 37%)
    assert ds.detection_rate > (0.5 if ds.strategy.continuous else 0.1)
    back = BabblingDataset.load(ds.save(tmp_path / f"{name}.parquet"))
    assert back.fingerprint() == ds.fingerprint()
    assert np.array_equal(back.X, ds.X) and np.array_equal(back.Y, ds.Y)
    assert (back.body_name, back.arm_joints, back.head_joints) == (
        ds.body_name, ds.arm_joints, ds.head_joints)
    assert back.config == ds.config and back.strategy == ds.strategy
    assert {f"meas_{j}_rad" for j in body.arm_joints + body.head_joints} <= set(back.columns())


@pytest.mark.parametrize("name", ("nao", *OTHERS))
def test_same_seed_same_bytes_for_every_body(name):
    body = get_body(name)
    a = babble(0.5, 7, body=body, config=config_for(name))
    assert babble(0.5, 7, body=body, config=config_for(name)).fingerprint() == a.fingerprint()
    assert babble(0.5, 8, body=body, config=config_for(name)).fingerprint() != a.fingerprint()


def test_same_bytes_in_another_process_with_the_generic_head():
    code = ("from babbling.session import babble\nfrom nao_kin.bodies import get_body\n"
            "print(babble(0.5, 7, 'random_walk', body=get_body('talos')).fingerprint())")
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                         check=True, timeout=120).stdout.strip()
    assert out == babble(0.5, 7, "random_walk", body=get_body("talos")).fingerprint()


def test_bodies_have_distinct_fingerprints():
    prints = {babble(0.2, 1, body=get_body(name)).fingerprint() for name in available_bodies()}
    assert len(prints) == len(available_bodies())


def test_romeo_s_neck_tracks_its_marker(sessions):
    romeo = get_body("romeo")
    assert romeo.head_joints == ("NeckYaw", "NeckPitch")
    ds = sessions["romeo", "random_targets"]
    f = ds.frames
    assert (np.std(f.head_true_rad, axis=0) > 0.1).all()  # both joints move with the hand
    centre = np.array([romeo.camera.cx, romeo.camera.cy])
    offset = np.linalg.norm(f.uv_px[f.detected] - centre, axis=1)
    assert np.median(offset) < 10.0  # px: the head keeps the marker centred
    still = babble(1.0, 0, body=romeo, config=BabblingConfig(tracking=TrackingConfig(
        enabled=False)))
    assert (np.ptp(still.frames.head_true_rad, axis=0) == 0).all()
    assert np.median(np.linalg.norm(still.frames.uv_px[still.frames.detected] - centre,
                                    axis=1)) > 5 * np.median(offset)


def test_configurations_are_checked_against_the_body():
    romeo = get_body("romeo")
    nao_corner = tuple(get_body("nao").babbling_ranges_rad[:, 0])  # a valid Nao start
    with pytest.raises(ConfigError, match="start_rad for body 'romeo': LShoulderYaw"):
        RandomTargets(start_rad=nao_corner).check_body(romeo)
    with pytest.raises(ConfigError, match="start_rad for body 'romeo'"):
        babble(0.1, 0, RandomTargets(start_rad=nao_corner), body=romeo)
    with pytest.raises(ConfigError, match="5 angles.*'romeo' has 4 joints"):
        RandomTargets(start_rad=(0.0,) * 5).check_body(romeo)
    ranges = romeo.babbling_ranges_rad.tolist()
    ranges[3] = [-0.5, 0.3]  # LElbowYaw's upper limit is 0
    with pytest.raises(ConfigError, match="LElbowYaw of body 'romeo'.*outside the joint limits"):
        RandomTargets(ranges_rad=ranges).check_body(romeo)
    with pytest.raises(ConfigError, match="body 'romeo': NeckYaw"):
        TrackingConfig(search_posture_rad=(2.0, 0.0)).check_body(romeo)
    search = TrackingConfig().bind(romeo).search_posture_rad
    assert (romeo.head_lower <= search).all() and (search <= romeo.head_upper).all()


def test_the_generic_head_kernel_agrees_with_the_closed_form_on_the_nao(nao):
    """The Nao's head run through nao_kin.gaze.numeric gives the closed form's frames."""
    rng = np.random.default_rng(3)
    q = RandomTargets().trajectory(3000, 30.0, rng, nao)
    p, normal = nao.marker_points(q)
    closed = Observer(body=nao)
    generic = Observer(body=nao)
    generic.head = generic.head._replace(kind=_head.CHAIN)
    noise = closed.draw_noise(len(p), np.random.default_rng(4))
    a = closed.observe(p, normal, noise=noise)
    b = generic.observe(p, normal, noise=noise)
    assert closed.head.kind == _head.CLOSED_FORM
    assert np.mean(a.status == b.status) > 0.99
    np.testing.assert_allclose(b.head_true_rad, a.head_true_rad, atol=1e-6)
    det = a.detected & b.detected
    np.testing.assert_allclose(b.p_est_torso_m[det], a.p_est_torso_m[det], atol=1e-6)


@pytest.mark.parametrize("name", OTHERS)
def test_the_fast_pipeline_equals_the_per_frame_pinocchio_pipeline(name):
    """The numba loop with the generic head, against Pinocchio frame by frame and body.look_at."""
    body = get_body(name)
    config = BabblingConfig().bind(body)
    strategy = get_strategy("random_targets").bind(body)
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, body)
    n = 400
    draws = draw_session(n, 9, strategy, config, observer, body)
    ref = babble_frames_per_frame(draws, config, strategy.continuous, body)
    fast = babble(n / 1800, seed=9, strategy=strategy, body=body, config=config).frames
    assert np.array_equal(fast.status, ref.status)
    for field in ("head_true_rad", "head_meas_rad", "hand_true_m", "marker_true_m",
                  "marker_est_m", "uv_px", "depth_m"):
        np.testing.assert_allclose(getattr(fast, field), getattr(ref, field), atol=1e-6,
                                   err_msg=field)


def fixed_camera(nao):
    """The Nao with its head welded at 0: a body with a fixed camera (no head joints)."""
    camera = SerialChain.from_model(nao.model, (), nao.camera_frame)
    return dataclasses.replace(nao, name="nao_fixed_head", head_joints=(),
                               head_lower=np.empty(0), head_upper=np.empty(0),
                               _chains={**nao._chains, nao.camera_frame: camera})


def test_a_fixed_camera_babbles_with_tracking_off(nao, tmp_path):
    body = fixed_camera(nao)
    ds = babble(1.0, 0, body=body)
    assert ds.config.tracking.enabled is False
    assert ds.head_joints == () and ds.frames.head_true_rad.shape == (ds.n_frames, 0)
    # the camera stays where the Nao's is at head angles (0, 0)
    T = nao.camera_pose(np.zeros(2))
    det = ds.frames.detected
    p_cam = (ds.frames.marker_true_m[det] - T[:3, 3]) @ T[:3, :3]
    np.testing.assert_allclose(p_cam[:, 2], ds.frames.depth_m[det], atol=1e-12)
    assert 0 < ds.n_detections < 0.5 * ds.n_frames  # an untracked hand is seen rarely
    back = BabblingDataset.load(ds.save(tmp_path / "fixed.parquet"))
    assert back.fingerprint() == ds.fingerprint() and back.head_joints == ()
    with pytest.raises(ConfigError, match="fixed camera"):
        TrackingConfig(initial_posture_rad=(0.0, 0.0)).check_body(body)
