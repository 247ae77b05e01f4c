"""The rendered observer in a babbling session: detections from pictures drive the head."""

import dataclasses

import numpy as np
import pytest

pytest.importorskip("cv2")

from babbling import BabblingConfig, ObservationConfig, TrackingConfig, babble  # noqa: E402
from babbling.observation import FrameStatus, Observer  # noqa: E402
from babbling.render.observer import RenderedObserver, RenderedSettings  # noqa: E402
from nao_kin.bodies import get_body  # noqa: E402
from nao_kin.occlusion import marker_occluded  # noqa: E402

MINUTES = 0.05  # 90 frames


def _config(**observation):
    return BabblingConfig(observation=ObservationConfig(observer="rendered", **observation))


@pytest.fixture(scope="module")
def session():
    return babble(MINUTES, seed=5, config=_config())


def _diagonals_cross(c):
    """Where the diagonals 0-2 and 1-3 of a quadrilateral (4, 2) cross."""
    d1, d2 = c[2] - c[0], c[3] - c[1]
    t = np.linalg.solve(np.array([d1, -d2]).T, c[1] - c[0])[0]
    return c[0] + t * d1


def test_same_seed_same_bytes_other_seed_other_pixels(session):
    again = babble(MINUTES, seed=5, config=_config())
    assert again.fingerprint() == session.fingerprint()
    other = babble(MINUTES, seed=6, config=_config())
    assert not np.array_equal(np.nan_to_num(other.detector.corners_px),
                              np.nan_to_num(session.detector.corners_px))


def test_detections_carry_the_detectors_fields_and_misses_none(session):
    f, det = session.frames, session.detector
    found = f.detected
    assert 0.5 < found.mean() <= 1.0  # the head keeps the marker in view: the test can fail
    assert np.isfinite(det.corners_px[found]).all()
    assert np.isfinite(det.reprojection_px[found]).all()
    assert np.isnan(det.corners_px[~found]).all()
    # the square's centre projects to where its diagonals cross: the detector's
    # corners put it at the marker centre's true projection
    centre = np.array([_diagonals_cross(c) for c in det.corners_px[found]])
    assert np.median(np.linalg.norm(centre - f.uv_px[found], axis=1)) < 1.0
    err_mm = 1e3 * np.linalg.norm(f.marker_est_m[found] - f.marker_true_m[found], axis=1)
    assert np.median(err_mm) < 10.0


def test_the_head_follows_the_detector():
    # the estimate the head aims at is the detector's: with the statistical model's
    # noise and dropout changed, the rendered session does not change at all
    base = babble(MINUTES, seed=2, config=_config())
    other = babble(MINUTES, seed=2, config=_config(corner_noise_px=3.0, dropout_base=0.5))
    np.testing.assert_array_equal(base.frames.head_true_rad, other.frames.head_true_rad)
    np.testing.assert_array_equal(base.frames.status, other.frames.status)
    # and the head did move to follow the marker
    assert np.ptp(base.frames.head_true_rad, axis=0).max() > 0.05


def test_a_forearm_across_the_line_of_sight_is_drawn_and_hides_the_marker():
    nao = get_body("nao")
    axes = [np.linspace(lo, hi, 9) for lo, hi in zip(nao.arm_lower, nao.arm_upper, strict=True)]
    q = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, nao.n_arm)
    q_head = nao.look_at(nao.marker_position(q))[0]
    cam = nao.camera_pose(q_head)
    marker, normal = nao.marker_points(q)
    p_cam = np.einsum("nji,nj->ni", cam[:, :3, :3], marker - cam[:, :3, 3])
    n_cam = np.einsum("nji,nj->ni", cam[:, :3, :3], normal)
    facing = -(n_cam * p_cam).sum(axis=1) / np.linalg.norm(p_cam, axis=1)
    config = _config(occlusion=True).observation  # the other gates pass: only the arm hides it
    hidden = marker_occluded(nao, q, q_head) & (p_cam[:, 2] > 0.15) & (
        facing > np.cos(config.max_view_angle_rad) + 0.05)
    assert hidden.any()
    k = int(np.flatnonzero(hidden)[0])
    observer = Observer(config, TrackingConfig(), 30.0, nao)
    marker, normal = marker[k:k + 1], normal[k:k + 1]
    noise = observer.draw_noise(1, np.random.default_rng(0))
    for occlusion, want in ((True, FrameStatus.OCCLUDED), (False, None)):
        obs = observer if occlusion else Observer(
            dataclasses.replace(config, occlusion=False), TrackingConfig(), 30.0, nao)
        out, _ = RenderedObserver(obs).observe(marker, normal, nao.marker_pose(q[k:k + 1]),
                                               q[k:k + 1], noise, seed=0)
        if want is not None:
            assert out.status[0] == want
        else:  # the arm not drawn: no reason left to miss it
            assert out.status[0] != FrameStatus.OCCLUDED


def test_region_of_interest_and_full_frame_sessions_agree():
    roi = babble(0.02, seed=1, config=_config())
    nao = get_body("nao")
    config = BabblingConfig(observation=ObservationConfig(observer="rendered")).bind(nao)
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, nao)
    full = RenderedObserver(observer, RenderedSettings(roi=False))
    q = roi.frames.arm_cmd_rad[np.maximum(np.arange(roi.n_frames) - config.arm_lag_frames, 0)]
    marker, normal = nao.marker_points(q)
    from babbling.session import draw_session
    from babbling.strategies import get_strategy

    draws = draw_session(roi.n_frames, 1, get_strategy("random_targets").bind(nao), config,
                         observer, nao)
    out, _ = full.observe(marker, normal, nao.marker_pose(q), q, draws.observation, seed=1)
    # the two render the same pixels up to a few levels on a few of them (test_render.py),
    # so a frame at the edge of detection may go either way, and the head after it with it
    agree = out.status == roi.frames.status
    assert agree.mean() >= 0.9
    first = int(np.argmin(agree)) if not agree.all() else len(agree)
    found = roi.frames.detected[:first]
    np.testing.assert_allclose(out.p_est_torso_m[:first][found],
                               roi.frames.marker_est_m[:first][found], atol=5e-4)


def _pose(p, normal):
    """A marker frame at ``p`` (base frame) whose +z is ``normal``."""
    z = np.asarray(normal, float) / np.linalg.norm(normal)
    x = np.cross([0.0, 0.0, 1.0], z) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.stack([x, np.cross(z, x), z], axis=1)
    T[:3, 3] = p
    return T


def test_misses_keep_the_geometric_reason():
    # frames 0-1 face the camera (found); 2 turns its back (GRAZING); 3 jumps out of the
    # image faster than the head can follow (OUT_OF_IMAGE); 4 lies beyond the depth range
    nao = get_body("nao")
    config = _config().observation
    observer = Observer(config, TrackingConfig(), 30.0, nao)
    cam = nao.camera_pose(nao.look_at(np.array([0.25, 0.1, 0.0]))[0])
    toward = cam[:3, 3] - np.array([0.25, 0.1, 0.0])
    p = np.array([[0.25, 0.1, 0.0], [0.25, 0.1, 0.0], [0.25, 0.1, 0.0], [0.25, -0.3, 0.0],
                  [1.6, 0.4, 0.0]])
    normals = np.array([toward, toward, -toward, toward, [-1.0, 0.0, 0.0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    T = np.stack([_pose(pi, ni) for pi, ni in zip(p, normals, strict=True)])
    q = np.tile(nao.rest_posture_rad, (5, 1))
    noise = observer.draw_noise(5, np.random.default_rng(0))
    out, det = RenderedObserver(observer).observe(p, normals, T, q, noise, seed=0,
                                                   continuous=False)
    assert list(out.status[:2]) == [FrameStatus.DETECTED] * 2
    assert out.status[2] == FrameStatus.GRAZING
    assert out.status[3] == FrameStatus.OUT_OF_IMAGE
    assert out.status[4] == FrameStatus.DEPTH
    assert np.isnan(det.corners_px[2:]).all()
