"""The ray's farthest reachable point where the shoulder's limits keep it off the outer sphere.

The default pointing IK (:mod:`nao_kin.ik.farthest` after the outer
sphere's closed form) is checked against what it must be: on the ray, in
limits, no farther point of the ray reachable (by the exact reachability
test at radii of its own), and against the exact ray search (48 radii, then
bisections): never nearer the shoulder, and where both reach the same radius,
no farther from the preferred posture.
"""

import numpy as np
import pytest

from nao_kin import pointing_angle_deg, solve_ik
from nao_kin.ik import NEAREST, POINTING, analytic, reachable
from nao_kin.ik.geometry import arm_geometry

ON_RAY_DEG = 1e-6
#: Radii equal to this (m): the exact search bisects to ~1e-12 m.
SAME_RADIUS_M = 1e-10
#: Where the farthest point is a flat maximum, postures this far apart (rad) reach radii
#: equal to ~1e-13 m; the two searches may stop anywhere on such a ridge.
RIDGE_RAD = 1e-4


def inner_targets(nao, seed, frame, n=4000):
    """Far targets in random directions whose farthest ray point is not on the outer sphere."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    p = nao.shoulder_position + d * rng.uniform(0.25, 0.6, (n, 1))
    q_pref = rng.uniform(nao.arm_lower, nao.arm_upper, (n, 4))
    result = solve_ik(nao, p, q_pref, frame=frame)
    radius = np.linalg.norm(result.p_hand_torso - nao.shoulder_position, axis=1)
    r_out = arm_geometry(nao, frame).radius_range_m[1]
    keep = (result.status == POINTING) & (radius < r_out - 1e-9)
    return p[keep], q_pref[keep]


@pytest.fixture(scope="module", params=[("LHand", 3), ("LMarker", 4)])
def solved(nao, request):
    frame, seed = request.param
    p, q_pref = inner_targets(nao, seed, frame)
    return frame, p, q_pref, solve_ik(nao, p, q_pref, frame=frame)


def test_answers_are_on_the_ray_within_the_limits(nao, solved):
    frame, p, _, result = solved
    assert len(p) > 300
    assert (result.status == POINTING).all()
    assert (result.q >= nao.arm_lower).all() and (result.q <= nao.arm_upper).all()
    chain_hand = nao.chain(frame).positions(result.q)
    np.testing.assert_allclose(chain_hand, result.p_hand_torso, rtol=0, atol=1e-15)
    hand_ray = pointing_angle_deg(nao, result.q, p, frame=frame)
    assert hand_ray.max() < ON_RAY_DEG


def test_no_farther_point_of_the_ray_is_reachable(nao, solved):
    frame, p, _, result = solved
    s = nao.shoulder_position
    d = (p - s) / np.linalg.norm(p - s, axis=1, keepdims=True)
    r = np.linalg.norm(result.p_hand_torso - s, axis=1)
    r_out = arm_geometry(nao, frame).radius_range_m[1]
    # 1 um beyond the answer, then 40 radii out to the outer sphere (not the search's radii)
    steps = np.linspace(0.01, 1.0, 40)[None, :] * (r_out - r)[:, None]
    beyond = np.concatenate([r[:, None] + 1e-6, r[:, None] + steps], axis=1)
    points = s + beyond[:, :, None] * d[:, None, :]
    hit = reachable(nao, points, frame=frame)
    assert not hit.any(), np.flatnonzero(hit.any(axis=1))


def test_never_nearer_the_shoulder_than_the_exact_ray_search(nao, solved):
    frame, p, q_pref, result = solved
    exact = analytic.solve_ik(nao, p, q_pref, frame=frame, exact_ray=True)
    s = nao.shoulder_position
    r = np.linalg.norm(result.p_hand_torso - s, axis=1)
    # where the exact search finds no point of the ray (it samples 48 radii), the nearest
    assert set(exact.status) <= {POINTING, NEAREST}
    on = exact.status == POINTING
    r_exact = np.linalg.norm(exact.p_hand_torso - s, axis=1)
    assert (r[on] >= r_exact[on] - SAME_RADIUS_M).all()
    same = on & (np.abs(r - r_exact) <= SAME_RADIUS_M)
    assert same.mean() > 0.95
    to_pref = np.linalg.norm(result.q - q_pref, axis=1)
    to_pref_exact = np.linalg.norm(exact.q - q_pref, axis=1)
    assert (to_pref[same] <= to_pref_exact[same] + RIDGE_RAD).all()
    identical = np.abs(result.q - exact.q).max(axis=1) < RIDGE_RAD
    assert identical[same].mean() > 0.9


def test_mirror_yaw_keeps_the_radius(nao):
    import numba

    from nao_kin.ik.farthest import hand_vector, mirror_yaw

    @numba.njit
    def pair(g, q3, q4):
        m = mirror_yaw(g, q3, q4)
        u, w = hand_vector(g, q3, q4), hand_vector(g, m, q4)
        return m, (u[0] ** 2 + u[1] ** 2 + u[2] ** 2) ** 0.5, (w[0] ** 2 + w[1] ** 2
                                                               + w[2] ** 2) ** 0.5

    g = arm_geometry(nao).kernel_array
    rng = np.random.default_rng(5)
    for q3, q4 in rng.uniform([-np.pi, nao.arm_lower[3]], [np.pi, nao.arm_upper[3]], (50, 2)):
        m, r, r_m = pair(g, q3, q4)
        assert abs(r - r_m) < 1e-15
        assert -np.pi < m <= np.pi


def test_hand_vector_is_the_forward_kinematics(nao):
    import numba

    from nao_kin.ik.farthest import hand_vector

    @numba.njit
    def u_of(g, q3, q4):
        u = hand_vector(g, q3, q4)
        return np.array([u[0], u[1], u[2]])

    geometry = arm_geometry(nao)
    R1 = geometry.rotations[0]
    rng = np.random.default_rng(6)
    for q3, q4 in rng.uniform(nao.arm_lower[2:], nao.arm_upper[2:], (20, 2)):
        hand = nao.hand_position(np.array([0.0, 0.0, q3, q4]))
        np.testing.assert_allclose(u_of(geometry.kernel_array, q3, q4),
                                   R1.T @ (hand - nao.shoulder_position), rtol=0, atol=1e-15)


def test_the_elbow_table_is_sorted_farthest_first(nao):
    table = arm_geometry(nao).elbow_table
    assert (np.diff(table[:, 5]) <= 0.0).all()
    np.testing.assert_allclose(np.linalg.norm(table[:, 2:5], axis=1), table[:, 5], rtol=0,
                               atol=1e-15)
