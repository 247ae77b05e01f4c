"""look_at: the closed-form gaze puts points on the optical axis."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_kin import PinholeCamera, invert_pose, transform_points


def points_on_axis(nao, q_head, depth_m):
    T = nao.camera_pose(q_head)
    return T[..., :3, 3] + depth_m[..., None] * T[..., :3, 2]


def test_look_at_recovers_head_angles_and_centres(nao):
    rng = np.random.default_rng(0)
    q_head = rng.uniform(nao.head_lower, nao.head_upper, (5000, 2))
    depth = rng.uniform(0.1, 2.0, 5000)
    p = points_on_axis(nao, q_head, depth)
    q, clipped = nao.look_at(p)
    assert not clipped.any()
    np.testing.assert_allclose(q, q_head, atol=1e-9)
    cam = PinholeCamera.nao_bottom()
    uv, z = cam.project(transform_points(invert_pose(nao.camera_pose(q)), p))
    assert np.abs(uv - [cam.cx, cam.cy]).max() < 0.5
    assert (z > 0).all()


@settings(max_examples=100, deadline=None)
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.08, 3.0))
def test_look_at_property(nao, a, b, depth):
    q_head = nao.head_lower + np.array([a, b]) * (nao.head_upper - nao.head_lower)
    p = points_on_axis(nao, q_head, np.array(depth))
    q, clipped = nao.look_at(p)
    assert not clipped
    cam = PinholeCamera.nao_bottom()
    uv, _ = cam.project(transform_points(invert_pose(nao.camera_pose(q)), p))
    assert np.abs(uv - [cam.cx, cam.cy]).max() < 0.5


def test_look_at_hand_points(nao):
    # hand points in front of the robot that the head can centre
    rng = np.random.default_rng(1)
    q_arm = rng.uniform(nao.arm_lower, nao.arm_upper, (5000, 4))
    p = nao.hand_position(q_arm)
    q, clipped = nao.look_at(p)
    assert (q >= nao.head_lower).all() and (q <= nao.head_upper).all()
    ok = ~clipped
    assert ok.mean() > 0.3
    cam = PinholeCamera.nao_bottom()
    uv, z = cam.project(transform_points(invert_pose(nao.camera_pose(q[ok])), p[ok]))
    assert np.abs(uv - [cam.cx, cam.cy]).max() < 0.5
    assert (z > 0).all()


def test_unreachable_gaze_is_clipped_and_flagged(nao):
    behind = np.array([-1.0, 0.0, 0.2])   # behind the head: yaw beyond its limits
    above = np.array([0.1, 0.0, 1.5])      # straight up: pitch beyond its limits
    at_neck = np.array([0.0, 0.0, 0.1265])  # on the pitch axis: cannot be centred
    q, clipped = nao.look_at(np.stack([behind, above, at_neck]))
    assert clipped.all()
    assert np.isfinite(q).all()
    assert (q >= nao.head_lower).all() and (q <= nao.head_upper).all()
