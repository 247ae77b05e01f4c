"""The observation model: head kinematics and gaze, gating, noise, dropout, tracking."""

import math

import numpy as np
import pytest

from babbling import _head
from babbling.config import ObservationConfig, TrackingConfig
from babbling.errors import ConfigError, DataError
from babbling.observation import FrameStatus, Observer
from babbling.strategies import RandomWalk
from nao_kin import PinholeCamera, invert_pose, transform_points

STILL = TrackingConfig(enabled=False)


def test_loop_head_pose_matches_the_model(nao):
    obs = Observer(body=nao)
    h = obs.head
    assert h.kind == _head.CLOSED_FORM  # the Nao's head: the closed form
    rng = np.random.default_rng(0)
    q = rng.uniform(nao.head_lower, nao.head_upper, (300, 2))
    T = nao.camera_pose(q)
    R, t = np.empty((3, 3)), np.empty(3)
    for k in range(len(q)):
        _head.head_pose(q[k, 0], q[k, 1], h.fixed_t[0], h.end_R, h.end_t, R, t)
        np.testing.assert_allclose(R, T[k, :3, :3], atol=1e-14)
        np.testing.assert_allclose(t, T[k, :3, 3], atol=1e-14)


def test_loop_look_at_matches_the_model(nao):
    obs = Observer(body=nao)
    h = obs.head
    rng = np.random.default_rng(1)
    hands = nao.marker_pose(rng.uniform(nao.arm_lower, nao.arm_upper, (2000, 4)))[:, :3, 3]
    points = np.concatenate([hands, rng.uniform(-1, 1, (2000, 3))])
    want, _ = nao.look_at(points)
    got = np.array([_head.look_at(*p, h.fixed_t[0], h.center, h.axis, h.lower, h.upper)
                    for p in points])
    np.testing.assert_allclose(got, want, atol=1e-12)


def gates(nao, obs, p_torso, n_torso, head):
    """The detector's geometric gates, recomputed with the batched nao_kin camera model."""
    cfg = obs.config
    T_cam_torso = invert_pose(nao.camera_pose(head))
    p_cam = transform_points(T_cam_torso, p_torso)
    n_cam = np.einsum("nij,nj->ni", T_cam_torso[:, :3, :3], n_torso)
    z = p_cam[:, 2]
    depth_ok = (z >= cfg.depth_min_m) & (z <= cfg.depth_max_m)
    uv, _ = obs.camera.project(p_cam)
    margin = cfg.marker_side_m * math.sqrt(0.5) * obs.focal_px / np.where(z > 0, z, 1.0)
    u, v = uv[:, 0], uv[:, 1]
    m = margin + cfg.margin_px
    with np.errstate(invalid="ignore"):
        in_image = (u >= m) & (u < obs.camera.width - m) & (v >= m) & (v < obs.camera.height - m)
    facing = -np.sum(n_cam * p_cam, axis=1) / np.linalg.norm(p_cam, axis=1)
    return depth_ok, in_image, facing >= math.cos(cfg.max_view_angle_rad)


@pytest.mark.parametrize("tracking", [STILL, TrackingConfig()])
def test_gating_removes_every_frame_that_fails_a_gate(nao, tracking):
    rng = np.random.default_rng(2)
    wide = tuple(zip(nao.arm_lower + 0.01, nao.arm_upper - 0.01, strict=True))
    walk = RandomWalk(ranges_rad=wide, speed_sd_rad_s=0.6, max_speed_rad_s=1.0)
    q = walk.trajectory(6000, 30.0, rng, nao)
    T = nao.marker_pose(q)
    obs = Observer(tracking=tracking, body=nao)
    out = obs.observe(T[:, :3, 3], T[:, :3, 2], rng=rng)
    depth_ok, in_image, facing = gates(nao, obs, T[:, :3, 3], T[:, :3, 2], out.head_true_rad)
    expected = np.select(
        [~depth_ok, ~in_image, ~facing],
        [FrameStatus.DEPTH, FrameStatus.OUT_OF_IMAGE, FrameStatus.GRAZING],
        FrameStatus.DETECTED,
    )
    missed = out.status == FrameStatus.DROPOUT
    assert np.array_equal(out.status[~missed], expected[~missed])
    assert (expected[missed] == FrameStatus.DETECTED).all()
    # the test data exercise every gate, and detections never fail one
    for code in (FrameStatus.DEPTH, FrameStatus.OUT_OF_IMAGE, FrameStatus.GRAZING):
        assert (out.status == code).sum() > 10
    det = out.detected
    assert (depth_ok & in_image & facing)[det].all()
    assert np.isnan(out.p_est_torso_m[~det]).all() and np.isfinite(out.p_est_torso_m[det]).all()


def test_a_fixed_head_sees_the_hand_rarely(nao):
    """NAO_FACTS: with the head still at (0, 0), about 5% of random postures are in the image."""
    rng = np.random.default_rng(3)
    q = rng.uniform(nao.arm_lower, nao.arm_upper, (20000, 4))
    T = nao.marker_pose(q)
    obs = Observer(tracking=TrackingConfig(enabled=False, initial_posture_rad=(0.0, 0.0)))
    out = obs.observe(T[:, :3, 3], T[:, :3, 2], rng=rng, continuous=False)
    assert (out.head_true_rad == 0.0).all()
    in_image = obs.camera.in_image(out.uv_px) & (out.depth_m > 0)
    assert 0.02 < in_image.mean() < 0.08
    assert out.detected.mean() < in_image.mean()
    assert not (out.detected & ~in_image).any()


def static_errors(nao, depth_m, n=6000, **obs_kw):
    """Estimate errors of a still marker on the optical axis at ``depth_m``, in the camera frame."""
    cfg = ObservationConfig(head_encoder_noise_rad=0.0, dropout_base=0.0, **obs_kw)
    head = np.array([0.3, 0.1])
    T = nao.camera_pose(head)
    p = np.tile(T[:3, 3] + depth_m * T[:3, 2], (n, 1))
    normal = np.tile(-T[:3, 2], (n, 1))  # facing the camera
    obs = Observer(cfg, TrackingConfig(enabled=False, initial_posture_rad=tuple(head)))
    out = obs.observe(p, normal, rng=np.random.default_rng(4), continuous=False)
    assert out.detected.all()
    err_cam = (out.p_est_torso_m - p) @ T[:3, :3]
    return obs, err_cam


@pytest.mark.parametrize("depth_m", [0.15, 0.3, 0.6])
def test_noise_matches_the_fiducial_accuracy_model(nao, depth_m):
    obs, err = static_errors(nao, depth_m)
    sd = err.std(axis=0)
    np.testing.assert_allclose(sd[2], obs.depth_sigma_m(depth_m), rtol=0.05)
    np.testing.assert_allclose(sd[:2], obs.lateral_sigma_m(depth_m), rtol=0.05)
    assert np.abs(err.mean(axis=0)).max() < 4 * sd.max() / math.sqrt(len(err))


def test_noise_grows_with_depth(nao):
    sds = [static_errors(nao, z)[1].std(axis=0) for z in (0.15, 0.3, 0.6)]
    depth_sd = [s[2] for s in sds]
    lateral_sd = [s[0] for s in sds]
    assert depth_sd[0] < depth_sd[1] < depth_sd[2]
    assert lateral_sd[0] < lateral_sd[1] < lateral_sd[2]
    assert depth_sd[2] / depth_sd[0] == pytest.approx(16, rel=0.1)  # quadratic
    assert lateral_sd[2] / lateral_sd[0] == pytest.approx(4, rel=0.1)  # linear


def test_nao_facts_depth_figures():
    obs = Observer()  # 30 mm marker, 0.3 px, f = 543.5 px at 640x480
    got_mm = 1000 * obs.depth_sigma_m(np.array([0.2, 0.3, 0.5]))
    np.testing.assert_allclose(got_mm, [0.71, 1.66, 4.5], rtol=0.05)


def test_motion_blur_drops_fast_markers(nao):
    """A marker sweeping across the image is missed more often than a still one."""
    n = 4000
    head = np.array([0.2, 0.2])
    T = nao.camera_pose(head)
    t = np.arange(n) / 30.0
    lateral = 0.05 * np.sin(2 * np.pi * t / 0.8)  # up to ~0.4 m/s at 0.3 m
    p = T[:3, 3] + 0.3 * T[:3, 2] + lateral[:, None] * T[:3, 0]
    obs = Observer(tracking=TrackingConfig(enabled=False, initial_posture_rad=tuple(head)))
    fast = obs.observe(p, rng=np.random.default_rng(5))
    still = obs.observe(p, rng=np.random.default_rng(5), continuous=False)
    assert (fast.status == FrameStatus.DROPOUT).mean() > 3 * (
        still.status == FrameStatus.DROPOUT).mean()
    assert (still.status == FrameStatus.DROPOUT).mean() == pytest.approx(
        obs.config.dropout_base, abs=0.01)


def test_the_head_keeps_a_moving_object_centred(nao):
    """Issue 6's use: an object moved by a person, watched through the same camera model."""
    n = 3000
    t = np.arange(n) / 30.0
    p = np.stack([0.35 + 0.1 * np.sin(t / 2), 0.15 * np.sin(t / 3), 0.1 + 0.1 * np.cos(t / 4)],
                 axis=1)
    obs = Observer()
    out = obs.observe(p, rng=np.random.default_rng(6))
    assert out.detected.mean() > 0.9
    assert not (out.status == FrameStatus.GRAZING).any()  # no normal, no angle gate
    centre = np.array([obs.camera.cx, obs.camera.cy])
    offset = np.linalg.norm(out.uv_px[out.detected] - centre, axis=1)
    assert np.median(offset) < 10.0


@pytest.mark.parametrize("on_lost", ["hold", "search"])
def test_lost_marker_hold_or_search(nao, on_lost):
    n = 200
    head0 = (0.0, 0.0)
    T = nao.camera_pose(np.array(head0))
    p = np.tile(T[:3, 3] + 0.3 * T[:3, 2], (n, 1))
    p[50:] = [-1.0, 0.0, 0.0]  # gone behind the robot after 50 frames
    tracking = TrackingConfig(on_lost=on_lost, search_delay_s=0.5, initial_posture_rad=head0,
                              search_posture_rad=(0.6, 0.3))
    out = Observer(tracking=tracking).observe(p, rng=np.random.default_rng(7))
    assert not out.detected[52:].any()
    if on_lost == "hold":
        assert np.ptp(out.head_true_rad[52:], axis=0).max() < 1e-9
    else:
        np.testing.assert_allclose(out.head_true_rad[-1], (0.6, 0.3), atol=1e-12)
        assert np.ptp(out.head_true_rad[52:60], axis=0).max() < 1e-9  # waits before searching


def test_observe_checks_its_input():
    obs = Observer()
    with pytest.raises(DataError, match=r"shape \(n, 3\)"):
        obs.observe(np.zeros((5, 2)), rng=np.random.default_rng(0))
    with pytest.raises(DataError, match="NaN"):
        obs.observe(np.full((5, 3), np.nan), rng=np.random.default_rng(0))
    with pytest.raises(DataError, match="rng"):
        obs.observe(np.zeros((5, 3)))
    noise = obs.draw_noise(4, np.random.default_rng(0))
    with pytest.raises(DataError, match="noise holds 4"):
        obs.observe(np.zeros((5, 3)), noise=noise)
    with pytest.raises(DataError, match="normal_torso"):
        obs.observe(np.zeros((5, 3)), np.zeros((4, 3)), rng=np.random.default_rng(0))


def test_observer_checks_its_configuration():
    with pytest.raises(ConfigError, match="frame_rate_hz"):
        Observer(frame_rate_hz=0.0)
    with pytest.raises(ConfigError, match="TrackingConfig"):
        Observer(tracking={"enabled": False})


def test_model_is_a_deprecated_alias_of_body(nao):
    with pytest.warns(DeprecationWarning, match="body="):
        obs = Observer(model=nao)
    assert obs.body is nao
    with pytest.warns(DeprecationWarning), pytest.raises(ConfigError, match="body= only"):
        Observer(body=nao, model=nao)
    with pytest.raises(ConfigError, match="nao_kin Body"):
        Observer(body="nao")


def test_other_resolutions_scale_the_camera():
    small = Observer(ObservationConfig(resolution_px=(320, 240)))
    assert small.camera == PinholeCamera.nao_bottom(320, 240)
    assert small.focal_px == pytest.approx(Observer().focal_px / 2)
