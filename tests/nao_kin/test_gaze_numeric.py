"""The numerical gaze kernel: agreement with the Nao's closed form, centring on odd heads."""

import dataclasses

import numpy as np
import pytest

from nao_kin import InputError, available_bodies, get_body, invert_pose, transform_points
from nao_kin.gaze import head_pose_chain, look_at_chain, look_at_numeric
from nao_kin.gaze.numeric import gaze_work


def off_axis_rad(T_base_cam, p_base):
    p_cam = transform_points(invert_pose(T_base_cam), p_base)
    return np.arctan2(np.hypot(p_cam[..., 0], p_cam[..., 1]), p_cam[..., 2])


def points_in_front(chain, lower, upper, rng, n):
    """Points on the optical axis 0.1-2 m ahead of random in-limit head poses."""
    q_head = rng.uniform(lower, upper, (n, 2))
    T = chain.poses(q_head)
    return q_head, T[:, :3, 3] + rng.uniform(0.1, 2.0, (n, 1)) * T[:, :3, 2]


#: The skewed head's limits (rad).
SKEWED_LOWER, SKEWED_UPPER = np.array([-1.5, -0.6]), np.array([1.5, 0.6])


def skewed_head(nao):
    """The Nao's head with the axes 3 cm apart and tilted, the camera off both axes."""
    chain = nao.chain(nao.camera_frame)
    c, s = np.cos(0.2), np.sin(0.2)
    tilt = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return dataclasses.replace(
        chain,
        fixed_R=np.ascontiguousarray(np.stack([chain.fixed_R[0], tilt])),
        fixed_t=chain.fixed_t + np.array([[0.0, 0.0, 0.0], [0.03, 0.02, 0.01]]),
        end_t=chain.end_t + np.array([0.0, 0.04, 0.0]),
    )


def test_numeric_agrees_with_closed_form_on_the_nao(nao):
    rng = np.random.default_rng(0)
    chain = nao.chain(nao.camera_frame)
    q_head, p = points_in_front(chain, nao.head_lower, nao.head_upper, rng, 5000)
    q_num, clipped = look_at_numeric(chain, nao.head_lower, nao.head_upper, p)
    q_cf, clipped_cf = nao.look_at(p)
    assert not clipped.any() and not clipped_cf.any()
    assert np.abs(q_num - q_cf).max() < 1e-8
    assert np.abs(q_num - q_head).max() < 1e-8


def test_numeric_flags_points_the_limits_keep_off_axis(nao):
    chain = nao.chain(nao.camera_frame)
    behind = np.array([[-1.0, 0.0, 0.1], [0.0, 0.0, 5.0]])  # behind the head, straight up
    q, clipped = look_at_numeric(chain, nao.head_lower, nao.head_upper, behind)
    assert clipped.all()
    assert ((q >= nao.head_lower) & (q <= nao.head_upper)).all()


def test_numeric_centres_on_a_head_whose_axes_do_not_meet(nao):
    chain = skewed_head(nao)
    _, p = points_in_front(chain, SKEWED_LOWER, SKEWED_UPPER, np.random.default_rng(1), 3000)
    q, clipped = look_at_numeric(chain, SKEWED_LOWER, SKEWED_UPPER, p)
    assert not clipped.any()
    assert off_axis_rad(chain.poses(q), p).max() < 1e-6
    assert ((q >= SKEWED_LOWER) & (q <= SKEWED_UPPER)).all()


def test_start_from_the_last_angles_gives_the_same_answer(nao):
    chain = skewed_head(nao)
    q_head, p = points_in_front(chain, SKEWED_LOWER, SKEWED_UPPER, np.random.default_rng(2),
                                500)
    q_from_zero, _ = look_at_numeric(chain, SKEWED_LOWER, SKEWED_UPPER, p)
    q_from_near, _ = look_at_numeric(chain, SKEWED_LOWER, SKEWED_UPPER, p,
                                     q_start=q_head + 0.05)
    np.testing.assert_allclose(q_from_near, q_from_zero, atol=1e-8)


def test_scalar_kernels_match_the_chain(nao):
    chain = skewed_head(nao)
    R, t = np.empty((3, 3)), np.empty(3)
    for yaw, pitch in [(0.0, 0.0), (0.7, -0.3), (-1.2, 0.5)]:
        head_pose_chain(yaw, pitch, chain.fixed_R, chain.fixed_t, chain.axes, chain.end_R,
                        chain.end_t, R, t, gaze_work())
        T = chain.poses(np.array([yaw, pitch]))
        np.testing.assert_allclose(R, T[:3, :3], atol=1e-14)
        np.testing.assert_allclose(t, T[:3, 3], atol=1e-14)
    p = T[:3, 3] + 0.8 * T[:3, 2]
    yaw, pitch, clipped = look_at_chain(*p, chain.fixed_R, chain.fixed_t, chain.axes,
                                        chain.end_R, chain.end_t, SKEWED_LOWER, SKEWED_UPPER,
                                        0.0, 0.0, gaze_work())
    assert not clipped
    np.testing.assert_allclose([yaw, pitch], [-1.2, 0.5], atol=1e-8)


def test_look_at_numeric_rejects_bad_input(nao):
    chain = nao.chain(nao.camera_frame)
    with pytest.raises(InputError, match="two-joint"):
        look_at_numeric(nao.chain(nao.hand_frame), nao.head_lower, nao.head_upper, [1, 0, 0])
    with pytest.raises(InputError, match="p_base"):
        look_at_numeric(chain, nao.head_lower, nao.head_upper, [1.0, np.nan, 0.0])
    with pytest.raises(InputError, match="q_start"):
        look_at_numeric(chain, nao.head_lower, nao.head_upper, np.ones((4, 3)),
                        q_start=np.zeros((3, 2)))


@pytest.mark.parametrize("name", available_bodies())
def test_numeric_gaze_on_every_registered_body(name):
    body = get_body(name)
    chain = body.chain(body.camera_frame)
    rng = np.random.default_rng(3)
    _, p = points_in_front(chain, body.head_lower, body.head_upper, rng, 2000)
    q, clipped = look_at_numeric(chain, body.head_lower, body.head_upper, p)
    assert clipped.mean() < 0.01
    assert off_axis_rad(chain.poses(q), p)[~clipped].max() < 1e-6
    R, t = np.empty((3, 3)), np.empty(3)
    for yaw, pitch in rng.uniform(body.head_lower, body.head_upper, (20, 2)):
        head_pose_chain(yaw, pitch, chain.fixed_R, chain.fixed_t, chain.axes, chain.end_R,
                        chain.end_t, R, t, gaze_work())
        T = chain.poses(np.array([yaw, pitch]))
        np.testing.assert_allclose(R, T[:3, :3], atol=1e-14)
        np.testing.assert_allclose(t, T[:3, 3], atol=1e-14)
