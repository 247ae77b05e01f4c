"""Tracking a sequence of targets in one compiled loop: the answers of one solve_ik per target."""

import numpy as np
import pytest

from nao_kin import InputError, solve_ik
from nao_kin.ik import NEAREST, POINTING, REACHED, REST_POSTURE
from nao_kin.ik.analytic import solve_ik_tracking


@pytest.fixture(scope="module")
def path(nao):
    """A target moving in and out of reach: 60 waypoints around the shoulder, and two far right."""
    rng = np.random.default_rng(5)
    t = np.linspace(0.0, 2.0 * np.pi, 60)
    radius = 0.19 + 0.06 * np.sin(3.0 * t)  # 0.13 to 0.25 m: inside and beyond reach
    d = np.stack([np.cos(t), 0.6 + 0.3 * np.sin(t), 0.3 * np.cos(2.0 * t)], axis=-1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    p = nao.shoulder_position + radius[:, None] * d + rng.normal(0.0, 2e-3, (60, 3))
    far_right = nao.shoulder_position + np.array([[0.0, -0.4, 0.1], [0.05, -0.4, 0.0]])
    return np.concatenate([p[:30], far_right, p[30:]])


def per_target(nao, p, q0, frame=None):
    q, status, prev = [], [], q0
    for x in p:
        res = solve_ik(nao, x, q_preferred=prev, frame=frame)
        q.append(res.q)
        status.append(str(res.status))
        prev = res.q
    return np.array(q), np.array(status)


def test_tracking_equals_a_loop_of_single_solves_bit_for_bit(nao, path):
    q_loop, status_loop = per_target(nao, path, REST_POSTURE)
    res = solve_ik_tracking(nao, path)
    assert np.array_equal(res.q, q_loop)
    assert (res.status == status_loop).all()
    # every kind of target, the nearest ones in the middle of the sequence (a restart)
    for status in (REACHED, POINTING, NEAREST):
        assert res.count(status) > 0, status
    assert (res.status[30:32] == NEAREST).all()
    np.testing.assert_allclose(nao.hand_position(res.q), res.p_hand_torso, rtol=0, atol=1e-15)


def test_tracking_the_marker_from_a_given_start(nao, path):
    q0 = np.array([0.5, 0.2, -1.0, -0.5])
    q_loop, _ = per_target(nao, path[:20], q0, frame="LMarker")
    res = solve_ik_tracking(nao, path[:20], q0, frame="LMarker")
    assert np.array_equal(res.q, q_loop)


def test_batch_without_tracking_is_unchanged_by_the_order(nao, path):
    res = solve_ik(nao, path)
    flipped = solve_ik(nao, path[::-1])
    assert np.array_equal(res.q, flipped.q[::-1])


@pytest.mark.parametrize("p, q0, match", [
    (np.zeros(3), None, "shape \\(n, 3\\)"),
    (np.zeros((2, 2, 3)), None, "shape \\(n, 3\\)"),
    (np.full((2, 3), 0.1), np.zeros((2, 4)), "q_start must be one posture"),
])
def test_tracking_bad_input(nao, p, q0, match):
    with pytest.raises(InputError, match=match):
        solve_ik_tracking(nao, p, q0)
