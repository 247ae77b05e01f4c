"""Pointing answers are on the shoulder->target ray, for many random far targets.

Regression: a search along the ray used to return a stale posture (never
kept as an answer, then clamped) as on the ray, e.g. 76 deg off for the
bench's target 52 (seed 0, 1.5 times a random hand point's distance) and
137 deg off for target 1979 of seed 1.
"""

import numpy as np
import pytest

from nao_kin import pointing_angle_deg, solve_ik
from nao_kin.ik import NEAREST, POINTING, analytic, reachable
from nao_kin.ik.geometry import arm_geometry

#: On the ray: the angle at the shoulder between the hand and the target (deg).
ON_RAY_DEG = 1e-6


def far_targets(nao, seed, n=3000, n_any=500):
    """Random hand points pushed out 1.05 to 3 times their distance from the shoulder.

    Then ``n_any`` targets 0.25 to 0.6 m away in random directions (some
    rays of which hold no reachable point).
    """
    rng = np.random.default_rng(seed)
    q = rng.uniform(nao.arm_lower, nao.arm_upper, (n, 4))
    s = nao.shoulder_position
    pushed = s + rng.uniform(1.05, 3.0, (n, 1)) * (nao.hand_position(q) - s)
    d = rng.normal(size=(n_any, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.concatenate([pushed, s + d * rng.uniform(0.25, 0.6, (n_any, 1))])


@pytest.fixture(scope="module", params=[0, 1])
def solved(nao, request):
    p = far_targets(nao, request.param)
    return p, solve_ik(nao, p)


def test_every_pointing_answer_is_on_the_ray(nao, solved):
    p, result = solved
    pointing = result.status == POINTING
    assert pointing.sum() > 3000
    angle = pointing_angle_deg(nao, result.q[pointing], p[pointing])
    assert angle.max() < ON_RAY_DEG, np.flatnonzero(pointing)[angle >= ON_RAY_DEG]


def test_nearest_only_where_no_point_of_the_ray_is_reached(nao, solved):
    p, result = solved
    nearest = np.flatnonzero(result.status == NEAREST)
    assert nearest.size > 10
    r_in, r_out = arm_geometry(nao).radius_range_m
    s = nao.shoulder_position
    d = (p[nearest] - s) / np.linalg.norm(p[nearest] - s, axis=1, keepdims=True)
    radii = np.linspace(r_out, r_in, 97)  # not the search's own 48 radii
    on_ray = s + radii[None, :, None] * d[:, None, :]
    assert not reachable(nao, on_ray).any()


def test_outer_sphere_closed_form_agrees_with_the_exact_ray_search(nao):
    """Where the closed form on the outer sphere answers, it is the exact search's answer."""
    p = far_targets(nao, 2, n_any=0)
    fast, exact = solve_ik(nao, p), analytic.solve_ik(nao, p, exact_ray=True)
    assert np.array_equal(fast.status, exact.status)
    pointing = fast.status == POINTING
    radius = np.linalg.norm(fast.p_hand_torso - nao.shoulder_position, axis=1)
    outer = pointing & (np.abs(radius - arm_geometry(nao).radius_range_m[1]) < 1e-12)
    assert outer.sum() > 0.6 * len(p)  # most answers come from the closed form
    np.testing.assert_allclose(fast.q[outer], exact.q[outer], rtol=0, atol=1e-6)
    angle = pointing_angle_deg(nao, fast.q[pointing], p[pointing])
    assert angle.max() < ON_RAY_DEG
